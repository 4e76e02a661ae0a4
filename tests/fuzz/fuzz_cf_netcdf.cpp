// fuzz_cf_netcdf.cpp — the CF NetCDF readers of `scarp run` (host/native/cf_inputs.cpp): any bytes as the grid file
// and as an initial field of a fixed case give a grid and a field, or a scarp::Error.
#include "fuzz_support.hpp"
#include "host/native/case_file.hpp"
#include "host/native/cf_inputs.hpp"

namespace {
// A case whose grid and surface deformation are both the fuzzed file.
const scarp::native::Case& the_case() {
  static const scarp::native::Case c = [] {
    const std::string text = "[run]\nsteps = 1\n[physics]\nmin_flow_depth_m = 0.01\n[[grid]]\nfile = \"input.nc\"\n"
                             "time_step_s = 0.1\n[initial]\nsurface_deformation = { file = \"input.nc\" }\n";
    const std::string path = scarp_fuzz::write_input("case.toml", reinterpret_cast<const uint8_t*>(text.data()),
                                                     text.size());
    return scarp::native::read_case(path);
  }();
  return c;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace scarp::native;
  const Case& c = the_case();
  scarp_fuzz::write_input("input.nc", data, size);
  GridReport report;
  // The field is read onto the grid of the same file when that parses (its own lattice: every node's source box),
  // else onto a fixed 3 x 3 grid (whatever lattice the field has, inside or outside it).
  scarp::Grid grid;
  grid.nx = grid.ny = 3;
  grid.x = {0, 1, 2};
  grid.y = {0, 1, 2};
  grid.dep.assign(9, 1.0);
  scarp_fuzz::expect_only_scarp_errors([&] { grid = read_grid_file(c.grids.front(), c, report); });
  const std::vector<const scarp::Grid*> grids = {&grid};
  scarp_fuzz::expect_only_scarp_errors(
      [&] { read_initial_source(*c.surface_deformation, c, std::nullopt, false, grids); });
  scarp_fuzz::expect_only_scarp_errors([&] { read_initial_source(*c.surface_deformation, c, 5.0, true, grids); });
  return 0;
}
