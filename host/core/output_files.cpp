// output_files.cpp — temporary names, rename on success, removal on failure.
#include "output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "../../backends/error.hpp"
#include "input_checks.hpp"

namespace scarp::native {

namespace fs = std::filesystem;

namespace {
std::string temporary(const fs::path& final_path) { return final_path.string() + ".part"; }
}  // namespace

OutputFiles::OutputFiles(const std::string& directory, bool writes) : directory_(directory), writes_(writes) {
  if (!writes_) return;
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
  if (committed_ || keep_ || !writes_) return;
  std::error_code ec;
  for (const auto& n : names_) fs::remove(temporary(fs::path(directory_) / n), ec);
  if (created_directory_ && fs::is_empty(directory_, ec)) fs::remove(directory_, ec);
}

std::string OutputFiles::add(const std::string& name) {
  names_.push_back(name);
  if (writes_) require_replaceable_output((fs::path(directory_) / name).string());
  return temporary(fs::path(directory_) / name);
}

void OutputFiles::commit() {
  committed_ = true;
  if (!writes_) return;
  for (const auto& n : names_) {
    const fs::path final_path = fs::path(directory_) / n;
    std::error_code ec;
    fs::rename(temporary(final_path), final_path, ec);
    if (ec) throw Error(final_path.string() + ": cannot rename the finished output into place: " + ec.message());
  }
  committed_ = true;
}

void OutputFiles::sync_to_storage() const {
  if (!writes_) return;
  for (const auto& n : names_) {
    const std::string path = temporary(fs::path(directory_) / n);
    if (fs::exists(path)) native::sync_to_storage(path);
  }
}

std::vector<std::string> OutputFiles::final_paths() const {
  std::vector<std::string> p;
  for (const auto& n : names_) p.push_back((fs::path(directory_) / n).string());
  return p;
}

namespace {
void fsync_path(const std::string& path, int flags, const char* what) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw Error(path + ": cannot open " + what + " to sync it: " + std::strerror(errno));
  const int status = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (status != 0) throw Error(path + ": cannot sync " + what + " to storage: " + std::strerror(error));
}
}  // namespace

void sync_to_storage(const std::string& path) { fsync_path(path, O_RDONLY, "the file"); }

void sync_directory_to_storage(const std::string& directory) {
  fsync_path(directory.empty() ? "." : directory, O_RDONLY | O_DIRECTORY, "the directory");
}

}  // namespace scarp::native
