// output_files.cpp — temporary names, rename on success, removal on failure.
#include "output_files.hpp"

#include <filesystem>

#include "../../backends/error.hpp"
#include "input_checks.hpp"

namespace scarp::native {

namespace fs = std::filesystem;

namespace {
std::string temporary(const fs::path& final_path) { return final_path.string() + ".part"; }
}  // namespace

OutputFiles::OutputFiles(const std::string& directory) : directory_(directory) {
  std::error_code ec;
  if (!fs::exists(directory_, ec)) {
    fs::create_directories(directory_, ec);
    if (ec) throw Error(directory_ + ": cannot create the output directory: " + ec.message());
    created_directory_ = true;
  } else if (!fs::is_directory(directory_, ec)) {
    throw Error(directory_ + ": the output directory is a file");
  }
  require_writable_directory(directory_, directory_ + ": the output directory");
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& n : names_) fs::remove(temporary(fs::path(directory_) / n), ec);
  if (created_directory_ && fs::is_empty(directory_, ec)) fs::remove(directory_, ec);
}

std::string OutputFiles::add(const std::string& name) {
  require_replaceable_output((fs::path(directory_) / name).string());
  names_.push_back(name);
  return temporary(fs::path(directory_) / name);
}

void OutputFiles::commit() {
  for (const auto& n : names_) {
    const fs::path final_path = fs::path(directory_) / n;
    std::error_code ec;
    fs::rename(temporary(final_path), final_path, ec);
    if (ec) throw Error(final_path.string() + ": cannot rename the finished output into place: " + ec.message());
  }
  committed_ = true;
}

std::vector<std::string> OutputFiles::final_paths() const {
  std::vector<std::string> p;
  for (const auto& n : names_) p.push_back((fs::path(directory_) / n).string());
  return p;
}

}  // namespace scarp::native
