// runtime.cpp — the process-wide start-up of the backends of this build.
#include "runtime.hpp"

#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef SCARP_HAVE_KOKKOS
#include "kokkos/kokkos_backend.hpp"
#endif
#ifdef SCARP_HAVE_OPENCL
#include "opencl/opencl_backend.hpp"
#endif

namespace scarp {

struct BackendRuntime::Impl {
#ifdef SCARP_HAVE_KOKKOS
  std::vector<char*> kokkos_args;  // kept for the whole run, as Kokkos may keep pointers into them
  std::unique_ptr<KokkosRuntime> kokkos;
#endif
};

BackendRuntime::BackendRuntime(int& argc, char** argv) : impl_(std::make_unique<Impl>()) {
#ifdef SCARP_HAVE_KOKKOS
  // Kokkos sees only its own --kokkos-* options (it would print its banner on the program's --help), and the
  // program's parser does not see them.
  impl_->kokkos_args = {argv[0]};
  int kept = 1;
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]).rfind("--kokkos-", 0) == 0)
      impl_->kokkos_args.push_back(argv[k]);
    else
      argv[kept++] = argv[k];
  }
  argc = kept;
  argv[argc] = nullptr;
  int kokkos_argc = static_cast<int>(impl_->kokkos_args.size());
  impl_->kokkos = std::make_unique<KokkosRuntime>(kokkos_argc, impl_->kokkos_args.data());
#else
  (void)argc;
  (void)argv;
#endif
}

BackendRuntime::~BackendRuntime() = default;

std::vector<std::string> BackendRuntime::opencl_devices() {
#ifdef SCARP_HAVE_OPENCL
  return opencl_device_list();
#else
  return {};
#endif
}

std::string BackendRuntime::kokkos_description() {
#ifdef SCARP_HAVE_KOKKOS
  return KokkosRuntime::initialized() ? KokkosRuntime::description() : "not initialised";
#else
  return "";
#endif
}

std::vector<std::string> BackendRuntime::description_lines() {
  std::vector<std::string> lines;
#ifdef _OPENMP
  lines.push_back("openmp: " + std::to_string(omp_get_max_threads()) + " threads available (OMP_NUM_THREADS sets it)");
#endif
#ifdef SCARP_HAVE_KOKKOS
  lines.push_back("kokkos: " + kokkos_description());
#endif
#ifdef SCARP_HAVE_OPENCL
  const auto devices = opencl_devices();
  lines.push_back("opencl: " + std::to_string(devices.size()) + " device(s)" +
                  (devices.empty() ? " (no platform found)" : ""));
  for (const auto& d : devices) lines.push_back("  " + d);
#endif
  return lines;
}

}  // namespace scarp
