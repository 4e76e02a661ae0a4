// input_checks.hpp — the checks every reader makes before it trusts a path, a size or a step count. Each check
// lives here once; its error names the file (and the key, variable or dimension the caller passes in `what`).
#pragma once

#include <cstddef>
#include <string>

namespace scarp {

// The most steps a run may take: counts up to 2^53 are exact in a double (t = t0 + n dt) and fit a long.
constexpr double kMaxSteps = 9007199254740992.0;  // 2^53

// `path` with NUL bytes shown as "\0" and line breaks as blanks: safe to put into a one-line message.
std::string printable(const std::string& path);

// False if nothing is at `path`. Throws Error("<path>: ...") if the path holds a NUL byte (the C library would
// cut it there and open another file) or names something other than a regular file: a FIFO or a device could
// block or never end, a directory holds no data.
bool input_file_exists(const std::string& path);

// Outputs, checked before a run starts. Throws Error("<what>: the directory '<dir>' does not exist" / "is not a
// directory" / "is not writable") unless `dir` ("" = the current directory) is a directory this process may
// create files in.
void require_writable_directory(const std::string& dir, const std::string& what);
// Throws Error("<path>: ... is a directory ...") if something other than a regular file is at `path`, where an
// output file is to be written (a directory there is found only when the file is created or renamed).
void require_replaceable_output(const std::string& path);

// `count` elements of `element_bytes` each, checked before they are allocated: throws Error("<what> needs N bytes
// (X GiB), more than this machine's memory (Y GiB)") if the product overflows or exceeds the physical memory (or
// the environment's SCARP_MEMORY_LIMIT_MB, if smaller).
std::size_t checked_allocation_size(std::size_t count, std::size_t element_bytes, const std::string& what);

// `steps` (a count of time steps computed in double, e.g. duration / dt) as a long; throws Error("<what> ...")
// unless it is finite, >= 0 and at most kMaxSteps.
long checked_step_count(double steps, const std::string& what);

}  // namespace scarp
