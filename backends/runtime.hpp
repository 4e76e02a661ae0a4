// runtime.hpp — the process-wide start-up of the backends, beside backend.hpp: what a program's main (scarp,
// the tests, perf/) needs besides making a backend. One BackendRuntime lives for the whole process: it
// initialises Kokkos (with the --kokkos-* arguments, which it removes from argv) and finalises it at the end;
// the device lists come from here too, so no main includes a particular backend's header.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace scarp {

class BackendRuntime {
 public:
  // Initialises what the backends of this build need once per process. The --kokkos-* arguments are taken out
  // of argc/argv (Kokkos reads them; the program's own parser should not see them).
  BackendRuntime(int& argc, char** argv);
  ~BackendRuntime();
  BackendRuntime(const BackendRuntime&) = delete;
  BackendRuntime& operator=(const BackendRuntime&) = delete;

  // One line per backend of this build for `scarp info` and benchmark headers: "openmp: 16 threads available
  // (...)", "kokkos: ...", "opencl: 2 device(s)", the OpenCL devices indented below their line.
  static std::vector<std::string> description_lines();
  // The OpenCL devices as "P:D name (type)"; empty without OpenCL or without a platform.
  static std::vector<std::string> opencl_devices();
  // Kokkos' execution space and concurrency, "" without Kokkos.
  static std::string kokkos_description();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scarp
