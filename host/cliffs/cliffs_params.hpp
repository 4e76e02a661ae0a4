// cliffs_params.hpp — Cliffs' positional parameter file (docs/scheme.md §2.2), read unchanged.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace scarp {

struct CliffsParams {
  std::string file;                  // the parameter file as given
  std::string indir;                 // its directory part including '/', grid names are relative to it
  int coord_flag = 1;                // 1 = Cartesian metres, anything else = spherical degrees
  std::string master_grid;           // master grid file name as written (relative to indir)
  std::vector<std::string> children; // nested grid file names as written (relative to indir)
  double still_sea_threshold_m = 0;  // Cliffs' cuke: still-sea threshold, m
  double min_flow_depth_m = 0;       // Cliffs' ground: h_min, minimal flow depth, m
  double manning_n_squared = 0;      // Cliffs' crough: friction coefficient n^2
  int itopo = 1;                     // 0 = vertical walls at depth dwall, otherwise inundation
  double dwall = 0;                  // wall depth, m (used when itopo == 0)
  double dt = 0;                     // time step, s
  long steps_total = 0;              // number of time steps
  int quake = 0;                     // 1 = initial deformation applied to the bottom, else to the surface
  int freeze_flag = 1;               // 0 = stop when the boundary input ends (Cliffs' inverted flag)
  long seaout = 1, lonsub = 1, latsub = 1, bndout = 1, maxout = 1;  // cadences (steps) and subsampling
  long gout = 1;                                   // steps between gauge records
  std::vector<std::pair<int, int>> gauges;         // 1-based (I, J) grid indices

  bool spherical() const { return coord_flag != 1; }
  // Stem of the master grid: text after the last '/' and before the first ".nc" (boundary file names, §5).
  std::string master_stem() const;
};

// Reads and checks the parameter file. Throws scarp::Error naming the file, the line number and the field.
CliffsParams read_cliffs_params(const std::string& path);

// Name of a nested grid as Cliffs forms it: the line up to the first ".nc", directory part kept (§2.2).
std::string cliffs_child_name(const std::string& line);

// Cliffs' split of an argument at its last '/': (directory including the '/', or "", and the rest).
std::pair<std::string, std::string> split_at_last_slash(const std::string& s);

}  // namespace scarp
