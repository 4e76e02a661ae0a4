// factory.cpp — backend selection by name.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "backend.hpp"
#include "backend_shared.hpp"
#include "error.hpp"
#include "openmp/openmp_backend.hpp"
#ifdef SCARP_HAVE_OPENCL
#include "opencl/opencl_backend.hpp"
#endif
#ifdef SCARP_HAVE_KOKKOS
#include "kokkos/kokkos_backend.hpp"
#endif

namespace scarp {

SweepLines sweep_lines(const SweepGeometry& g, Direction dir) {
  SweepLines L;
  L.along_x = (dir == Direction::x);
  L.first = L.along_x ? g.first_row() : g.first_column();
  L.count = std::max(0, (L.along_x ? g.last_row() : g.last_column()) - L.first + 1);  // last < first: none
  L.n = L.along_x ? g.nx : g.ny;
  L.line_step = L.along_x ? g.nx : 1;
  L.stride = L.along_x ? 1 : g.nx;
  L.ds_line_step = L.along_x ? g.nx - 1 : 0;
  return L;
}

void check_state_size(const State& s, const SweepGeometry& g, const char* backend) {
  const size_t n = static_cast<size_t>(g.nx) * g.ny;
  for (auto* a : {&s.dep, &s.cel, &s.xvel, &s.yvel, &s.hmax, &s.velmax})
    if (a->size() != n)
      throw Error(std::string(backend) + " backend: state array size does not match the grid");
}

void check_rect(const NodeRect& r, const SweepGeometry& g, const char* backend) {
  if (r.i0 < 0 || r.j0 < 0 || r.nx < 0 || r.ny < 0 || r.i0 + r.nx > g.nx || r.j0 + r.ny > g.ny)
    throw Error(std::string(backend) + " backend: rectangle of " + std::to_string(r.nx) + " x " + std::to_string(r.ny) +
                " nodes from node (" + std::to_string(r.i0) + ", " + std::to_string(r.j0) + ") is not inside the " +
                std::to_string(g.nx) + " x " + std::to_string(g.ny) + " grid");
}

void arrival_to_host(const scarp_real* arrival, size_t n, std::vector<double>& out) {
  out.resize(n);
  for (size_t k = 0; k < n; ++k) out[k] = arrival[k] == SCARP_NOT_ARRIVED ? NAN : static_cast<double>(arrival[k]);
}

void arrival_from_host(const std::vector<double>& in, RealVector& out) {
  out.resize(in.size());
  for (size_t k = 0; k < in.size(); ++k)
    out[k] = std::isnan(in[k]) ? static_cast<scarp_real>(SCARP_NOT_ARRIVED) : static_cast<scarp_real>(in[k]);
}

scarp_sweep_params sweep_params(const SweepGeometry& g) {
  scarp_sweep_params sp;
  sp.dt = static_cast<scarp_real>(g.dt);
  sp.celmin = static_cast<scarp_real>(g.celmin());
  sp.min_flow_depth_m = static_cast<scarp_real>(g.min_flow_depth_m);
  sp.manning_n_squared = static_cast<scarp_real>(g.manning_n_squared);
  return sp;
}

void stage_forcing(const SweepForcing& forcing, size_t lines, scarp_real* low, scarp_real* high) {
  for (size_t k = 0; k < 3 * lines; ++k) {
    low[k] = static_cast<scarp_real>(forcing.low[k]);
    high[k] = static_cast<scarp_real>(forcing.high[k]);
  }
}

void report_pass(PassObserver& observer, const SweepGeometry& g, Direction dir, const char* pass,
                 const PassCopies& c) {
  const auto wet = line_flags_by_index(g, dir, c.line_wet_swept.data());
  observer.pass(dir, pass, PassFields{c.cel, c.xvel, c.yvel, c.hmax, c.velmax, c.front_c, c.front_u, c.front_v,
                                      c.front_flags, wet});
}

std::vector<unsigned char> line_flags_by_index(const SweepGeometry& g, Direction dir, const unsigned char* swept) {
  const SweepLines L = sweep_lines(g, dir);
  std::vector<unsigned char> wet(static_cast<size_t>(std::max(g.nx, g.ny)), 0);
  for (int l = 0; l < L.count; ++l) wet[static_cast<size_t>(L.first + l)] = swept[l];
  return wet;
}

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
#ifdef SCARP_HAVE_OPENCL
  if (name == "opencl") return std::make_unique<OpenCLBackend>(geometry, options.device);
#endif
  const bool host_backend = name == "openmp" || name == "kokkos";
  if (host_backend && !options.device.empty())
    throw Error(name + " backend: runs on the host CPU; a device choice ('" + options.device +
                "') is for the opencl backend");
  if (name == "openmp") return std::make_unique<OpenMPBackend>(geometry);
#ifdef SCARP_HAVE_KOKKOS
  if (name == "kokkos") return std::make_unique<KokkosBackend>(geometry);
#endif
  std::string choices;
  for (auto& b : available_backends()) choices += (choices.empty() ? "" : ", ") + b;
  throw Error("unknown backend '" + name + "' (this build has: " + choices + ")");
}

}  // namespace scarp
