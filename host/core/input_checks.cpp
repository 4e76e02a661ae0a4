// input_checks.cpp — paths, sizes and step counts checked before use.
#include "input_checks.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "../../backends/error.hpp"

namespace scarp {

std::string printable(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '\0')
      out += "\\0";
    else
      out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out;
}

bool input_file_exists(const std::string& path) {
  if (path.find('\0') != std::string::npos)
    throw Error(printable(path) + ": the file name holds a NUL byte (\\0)");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) return false;
    return true;  // e.g. no permission: opening it reports why
  }
  if (S_ISREG(st.st_mode)) return true;
  const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                     : S_ISFIFO(st.st_mode) ? "a FIFO"
                     : S_ISCHR(st.st_mode)  ? "a character device"
                     : S_ISBLK(st.st_mode)  ? "a block device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                                            : "a special file";
  throw Error(printable(path) + ": not a regular file (it is " + kind + ")");
}

void require_writable_directory(const std::string& dir, const std::string& what) {
  const std::string d = dir.empty() ? "." : dir;
  struct stat st {};
  if (d.find('\0') != std::string::npos || ::stat(d.c_str(), &st) != 0)
    throw Error(what + ": the directory '" + printable(d) + "' does not exist");
  if (!S_ISDIR(st.st_mode)) throw Error(what + ": '" + printable(d) + "' is not a directory");
  if (::access(d.c_str(), W_OK | X_OK) != 0) throw Error(what + ": the directory '" + d + "' is not writable");
}

void require_replaceable_output(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return;
  throw Error(printable(path) + ": an output file is to be written here, but this is " +
              (S_ISDIR(st.st_mode) ? "a directory" : "not a regular file"));
}

namespace {
// The physical memory, or less where SCARP_MEMORY_LIMIT_MB says so (a batch job's share, the fuzz targets).
double memory_limit_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  double limit = (pages <= 0 || page <= 0) ? 1e15 : static_cast<double>(pages) * static_cast<double>(page);
  if (const char* mb = std::getenv("SCARP_MEMORY_LIMIT_MB")) {
    const double m = std::strtod(mb, nullptr);
    if (m > 0) limit = std::min(limit, m * 1048576.0);
  }
  return limit;
}
}  // namespace

std::size_t checked_allocation_size(std::size_t count, std::size_t element_bytes, const std::string& what) {
  const double bytes = static_cast<double>(count) * static_cast<double>(element_bytes);
  const double memory = memory_limit_bytes();
  const bool overflows = element_bytes != 0 && count > std::numeric_limits<std::size_t>::max() / element_bytes;
  if (overflows || bytes > memory)
    throw Error(fmt::format("{} needs {:.0f} bytes ({:.3g} GiB), more than this machine's memory ({:.3g} GiB)", what,
                            bytes, bytes / 1073741824.0, memory / 1073741824.0));
  return count;
}

long checked_step_count(double steps, const std::string& what) {
  if (!(steps >= 0 && steps <= kMaxSteps))
    throw Error(fmt::format("{} makes {:g} time steps: a run takes at most 2^53 = {:.0f} steps", what, steps,
                            kMaxSteps));
  return static_cast<long>(steps);
}

}  // namespace scarp
