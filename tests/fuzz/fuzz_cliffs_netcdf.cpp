// fuzz_cliffs_netcdf.cpp — the NetCDF readers of `scarp cliffs` (host/core/grid.cpp, host/cliffs/cliffs_inputs.cpp,
// host/core/boundary_input.cpp, the classic-header check of host/core/netcdf_classic.cpp): any bytes as a master
// grid, an initial-condition file and a boundary file give their contents or a scarp::Error.
#include "fuzz_support.hpp"
#include "host/cliffs/cliffs_inputs.hpp"
#include "host/core/boundary_input.hpp"
#include "host/core/grid.hpp"
#include "host/core/netcdf_classic.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace scarp;
  const std::string grid = scarp_fuzz::write_input("grid.nc", data, size);
  read_classic_header(data, size, size);
  scarp_fuzz::expect_only_scarp_errors([&] { read_cliffs_grid(grid, false); });
  const std::string ic = scarp_fuzz::write_input("ic_h.nc", data, size);
  scarp_fuzz::expect_only_scarp_errors([&] { read_initial_conditions(scarp_fuzz::scratch() + "/ic", std::nullopt); });
  // The same bytes as the four boundary files of a 5 x 4 grid.
  Grid g;
  g.nx = 5;
  g.ny = 4;
  g.x = {0, 1, 2, 3, 4};
  g.y = {0, 1, 2, 3};
  g.dep.assign(20, 10.0);
  for (const char* side : {"west", "east", "south", "north"})
    scarp_fuzz::write_input(std::string("bnd_grid_") + side + ".nc", data, size);
  scarp_fuzz::expect_only_scarp_errors([&] { BoundaryInput(scarp_fuzz::scratch() + "/bnd", "grid", g, 0.0); });
  return 0;
}
