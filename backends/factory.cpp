// factory.cpp — backend selection by name.
#include <stdexcept>

#include "backend.hpp"
#include "openmp/openmp_backend.hpp"

namespace scarp {

std::vector<std::string> available_backends() { return {"openmp"}; }

std::unique_ptr<Backend> make_backend(const std::string& name, const SweepGeometry& geometry) {
  if (name == "openmp") return std::make_unique<OpenMPBackend>(geometry);
  std::string choices;
  for (auto& b : available_backends()) choices += (choices.empty() ? "" : ", ") + b;
  throw std::invalid_argument("unknown backend '" + name + "' (this build has: " + choices + ")");
}

}  // namespace scarp
