// cliffs_inputs.hpp — Cliffs' initial-condition files (docs/scheme.md §4.1).
#pragma once

#include <optional>
#include <string>

#include "../core/interpolation.hpp"

namespace scarp {

// Which IC files exist for prefix `base` (= srcdir + aprefix): base_h.nc, base_u.nc, base_v.nc.
// Reads them at the record chosen by §4.1 (boundary start time `t_start`, or the first record if none).
// Returns nullopt when none of the three exists.
std::optional<InitialConditions> read_initial_conditions(const std::string& base, std::optional<double> t_start);

}  // namespace scarp
