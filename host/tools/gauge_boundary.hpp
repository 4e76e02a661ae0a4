// gauge_boundary.hpp — `scarp boundary-from-gauge`: one side's boundary file (docs/scheme.md §5.1, read by a
// `scarp run` case's [boundary] and by `scarp cliffs`) from a gauge record, a time series of the sea-surface
// elevation eta (CSV or NetCDF), as a wave coming in across that side: eta at every point of the side, the velocity
// across the side pointing inwards, from the record or from the simple-wave relation (docs/case-file.md, A flume
// forced by a gauge record).
#pragma once

#include <string>
#include <vector>

namespace scarp {

struct GaugeBoundaryOptions {
  std::string record;            // the gauge record: .csv (columns time_s, eta_m, optional u_m_s) or .nc
  std::string output;            // the boundary file to write (NetCDF classic)
  std::string side = "west";     // west, east, south or north: which way "inwards" is
  double depth_m = 0;            // the still-water depth d at the side, m (> 0)
  int points = 1;                // nodes along the side (rows of the grid for west/east, columns for south/north)
  std::string velocity = "simple-wave";  // "simple-wave": u = 2 (sqrt(g (d + eta)) - sqrt(g d)); "record": its u
  std::string variable;          // NetCDF: the eta variable ("" = the one named eta, or the only other 1-D one)
  bool quiet = false;
};

// One record of the boundary: time, s; eta, m; the velocity inwards across the side, m/s.
struct GaugeSample {
  double t = 0, eta = 0, u_in = 0;
};

// The simple-wave relation of the shallow-water equations: the velocity of a wave of elevation eta coming into still
// water of depth d, whose outgoing Riemann invariant is that of the still water, u - 2 sqrt(g (d + eta)) =
// -2 sqrt(g d): u = 2 (sqrt(g (d + eta)) - sqrt(g d)), m/s (to first order eta sqrt(g / d)).
double simple_wave_velocity(double eta_m, double depth_m);

// Reads the record (time strictly increasing, 2 records or more, every value finite). Throws Error naming the
// file and the line or variable.
std::vector<GaugeSample> read_gauge_record(const GaugeBoundaryOptions& options);

// Runs the tool: writes options.output (removed again on failure). Throws Error on bad options or input.
std::vector<GaugeSample> run_boundary_from_gauge(const GaugeBoundaryOptions& options);

}  // namespace scarp
