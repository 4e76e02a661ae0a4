// cliffs_inputs.hpp — Cliffs' initial-condition files (docs/scheme.md §4.1).
#pragma once

#include <optional>
#include <string>

#include "../core/interpolation.hpp"

namespace scarp {

// Which IC files exist for prefix `base` (= srcdir + aprefix): base_h.nc, base_u.nc, base_v.nc.
// Reads them at the record chosen by §4.1 (boundary start time `t_start`, or the first record if none).
// Returns nullopt when none of the three exists. Without a grid the fields are read whole; with one, only the part
// its held nodes interpolate from (IcField::box), and for a grid held as an MPI rank's block (Grid::block) the
// check of finite values and the log figures are made by the ranks together, each over a band of rows (a
// collective call).
std::optional<InitialConditions> read_initial_conditions(const std::string& base, std::optional<double> t_start,
                                                         const Grid* grid = nullptr);

}  // namespace scarp
