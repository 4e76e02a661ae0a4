// factory.cpp — backend selection by name.
#include <stdexcept>

#include "backend.hpp"
#include "openmp/openmp_backend.hpp"
#ifdef SCARP_HAVE_OPENCL
#include "opencl/opencl_backend.hpp"
#endif
#ifdef SCARP_HAVE_KOKKOS
#include "kokkos/kokkos_backend.hpp"
#endif

namespace scarp {

std::vector<std::string> available_backends() {
  std::vector<std::string> b = {"openmp"};
#ifdef SCARP_HAVE_KOKKOS
  b.push_back("kokkos");
#endif
#ifdef SCARP_HAVE_OPENCL
  b.push_back("opencl");
#endif
  return b;
}

std::unique_ptr<Backend> make_backend(const std::string& name, const SweepGeometry& geometry,
                                      const BackendOptions& options) {
  if (name == "openmp") return std::make_unique<OpenMPBackend>(geometry);
#ifdef SCARP_HAVE_KOKKOS
  if (name == "kokkos") return std::make_unique<KokkosBackend>(geometry);
#endif
#ifdef SCARP_HAVE_OPENCL
  if (name == "opencl") return std::make_unique<OpenCLBackend>(geometry, options.opencl_device);
#endif
  (void)options;
  std::string choices;
  for (auto& b : available_backends()) choices += (choices.empty() ? "" : ", ") + b;
  throw std::invalid_argument("unknown backend '" + name + "' (this build has: " + choices + ")");
}

}  // namespace scarp
