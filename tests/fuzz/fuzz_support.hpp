// fuzz_support.hpp — what every libFuzzer target of scarp shares (docs/reliability.md): a scratch directory of its
// own, the input written there as a file (the readers open paths, as the program does), and the rule that the
// only exception a reader may throw on bad bytes is scarp::Error; anything else (another exception, a crash, a
// sanitizer report, a leak, a timeout) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "backends/error.hpp"

namespace scarp_fuzz {

// The scratch directory of this process (in TMPDIR), made on first use and removed at exit.
inline const std::string& scratch() {
  static const std::string dir = [] {
    // Reads may ask for at most 256 MiB each: a declared size beyond is refused as too large for memory.
    setenv("SCARP_MEMORY_LIMIT_MB", "256", 1);
    std::string d = (std::filesystem::temp_directory_path() / ("scarp_fuzz_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(d);
    return d;
  }();
  // Removed at exit; registered after `dir` exists, so it runs before `dir` is destroyed.
  static const bool removed_at_exit = std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(scratch(), ec);
  }) == 0;
  (void)removed_at_exit;
  return dir;
}

// Writes the bytes to `name` in the scratch directory and returns its path.
inline std::string write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  return path;
}

// Copies a shipped file from data/ into the scratch directory under `name`.
inline void copy_data_file(const std::string& relative, const std::string& name) {
  std::filesystem::copy_file(std::string(SCARP_FUZZ_DATA_DIR) + "/" + relative, scratch() + "/" + name,
                             std::filesystem::copy_options::overwrite_existing);
}

// Runs `read`: a scarp::Error is the expected answer to bad bytes; other exceptions propagate (a finding).
template <class F>
void expect_only_scarp_errors(F&& read) {
  try {
    read();
  } catch (const scarp::Error&) {
  }
}

}  // namespace scarp_fuzz
