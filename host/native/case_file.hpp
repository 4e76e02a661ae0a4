// case_file.hpp — the TOML case of `scarp run` (docs/case-file.md is its reference, with every key and default):
// read with every key validated, paths resolved against the case file's directory, cadences turned into steps.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "../../backends/error.hpp"
#include "../core/fault_source.hpp"
#include "toml_reader.hpp"

namespace scarp::native {

// An error whose message already names the case file, the line and the key (so it is not prefixed again).
// The relative tolerance of native mode's comparisons of times and coordinates given in a case file: a time that
// is a whole number of steps to within it, a cadence interval reached, a gauge position on the grid's edge.
constexpr double kRelativeTolerance = 1e-9;

struct CaseError : Error {
  using Error::Error;
};

// What is outside one side of the root grid ([boundary] west = ...; docs/case-file.md).
enum class SideKind {
  open,    // still water outside (the edge's incoming invariant from eta = u = v = 0): no forcing
  wall,    // a vertical wall: the side's outermost nodes are walls (depth kWallDepth), as walls_at_depth_m makes them
  forced,  // the boundary file of that side
};

// A field read from a NetCDF file: an initial condition.
struct FieldSource {
  std::string key;            // its case key, e.g. "initial.surface_deformation" (for messages)
  std::string file;           // path, resolved against the case file's directory
  std::string variable;       // data variable; "" = the file's only data variable
  std::string x_variable;     // x / longitude coordinate variable; "" = the one of the variable's last dimension
  std::string y_variable;     // y / latitude coordinate; "" = the one of its second-to-last dimension
  std::string time_variable;  // time coordinate (3-D variables); "" = the one of its first dimension
};

// The physics of one grid: [physics], with the grid's own overrides.
struct GridPhysics {
  double min_flow_depth_m = 0;       // h_min, m (> 0): dry at or below, and the flooding cushion
  double manning_n_squared = 0;      // friction coefficient n^2 of g n^2 u|U| / h^(3/2), s^2 m^(-2/3) (>= 0)
  double still_sea_threshold_m = 0;  // this grid's boundary input starts at its first record with max |eta| >= this, m
};

// One [[grid]] table.
struct GridSpec {
  std::string key;                          // "grid[1]" (its place in the file, for messages)
  std::string name;                         // used in output file names; default: the grid file's stem
  std::string file;                         // NetCDF grid file, resolved
  std::string parent;                       // the parent grid's name; "" for the root grid
  double time_step_s = 0;                   // time step, s (> 0); a nested grid's need not divide its parent's
  // Per-grid overrides of [physics] as given (unset: the [physics] value), and the values that apply.
  std::optional<double> min_flow_depth_m, manning_n_squared, still_sea_threshold_m;
  GridPhysics physics;
  // The nest tree, resolved by read_case: Case::grids is in tree order (the root first, every parent before
  // its children).
  int parent_index = -1;                    // index of the parent in Case::grids; -1 for the root
  double steps_per_parent_step = 1;         // parent time step / time step (1 for the root; not always whole)
  double steps_per_root_step = 1;           // root time step / time step (not always whole)
  std::string coordinates;                  // "cartesian", "spherical", or "" = from the x coordinate's units
  std::string depth_variable;               // "" = found by standard_name, then by name
  std::string depth_positive;               // "down" (depth), "up" (elevation), or "" = from the variable
  std::string x_variable, y_variable;       // "" = the coordinate variables of the depth's dimensions
  std::string zeta_variable;                // optional metric override per row (Cliffs' 4th grid variable)
  std::optional<double> walls_at_depth_m;   // set: no inundation, nodes with depth <= this become walls (§3.3)
};

// One [[gauge]] table: by coordinates (x, y) or by 1-based node indices (i, j).
struct GaugeSpec {
  std::string key;             // "gauge[2]"
  std::string name;            // default: "gauge<N>"
  std::optional<double> x, y;  // m or degrees (as the grid); y may be left out on a grid of one row
  std::optional<long> i, j;    // 1-based node indices; j may be left out on a grid of one row
  std::string grid;            // the name of the grid it records; "" = the root grid
  int grid_index = 0;          // that grid's index in Case::grids (resolved by read_case)
  std::string observations;    // observations.file, resolved ("" = none): an observed series the gauge plots
                               // overlay (scarp plot, python/scarp/observations.py); the run does not read it
};

// [output.runup]: where the summary's maximum runup is looked for (docs/case-file.md).
struct RunupSpec {
  bool at_walls = false;  // at = "walls": the highest water on wet nodes next to a wall (depth kWallDepth)
  // The region, in the grids' coordinates (m, or degrees of longitude and latitude): nodes with x_min <= x <= x_max
  // and y_min <= y <= y_max; an unset bound does not limit.
  std::optional<double> x_min, x_max, y_min, y_max;
  bool has_region() const { return x_min || x_max || y_min || y_max; }
};

// The cadences are in steps of the root grid: N root steps are an interval of N x the root's time step seconds,
// the same for every grid (native_run.cpp, Cadence; docs/case-file.md, [output]).
struct OutputSpec {
  std::string directory;                     // resolved; "" = "<case file stem>-output" in the current directory
  long frames_every_steps = 0;               // sea-state frames: at the start and every N steps
  std::optional<std::vector<std::string>> frame_variables;  // of "eta", "u", "v"; unset = eta + swept velocities
  long subsample_x = 1, subsample_y = 1;     // frames keep every N-th node along x and y
  long maxima_every_steps = 0;               // the maxima file is rewritten every N steps (and at the end)
  double arrival_threshold_m = 0.01;         // first arrival: the first time |eta| > this on a wet node, m
  long arrival_every_steps = 1;              // steps between arrival checks (the time's resolution)
  long gauges_every_steps = 1;               // gauge records: at the start and every N steps
  int deflate_level = 4;                     // NetCDF-4 zlib level, 0 (off) .. 9
  RunupSpec runup;                           // [output.runup]
};

struct Case {
  std::string path;                 // the case file as given
  std::string dir;                  // its directory: relative paths in it are relative to this
  KeyIndex keys;                    // where each key is, for messages
  std::string title;                // free text (NetCDF global attribute, log)
  long steps = 0;                   // time steps of the root grid
  long check_every_steps = 10;      // the stability diagnostics sample every N steps of each grid (state_monitor)
  long checkpoint_every_steps = 0;  // [run]: a checkpoint every N root steps (0: none by steps)
  double checkpoint_every_s = 0;    // [run]: a checkpoint every S seconds of wall time (0: none by time)
  std::string event_start;          // model time 0 as "YYYY-MM-DD hh:mm:ss" (UTC), the "seconds since" of outputs
  double min_flow_depth_m = 0;      // [physics]: the defaults of every grid's GridPhysics
  double manning_n_squared = 0;
  double still_sea_threshold_m = 0;
  std::vector<GridSpec> grids;      // [[grid]] in tree order: grids[0] is the root, parents before children
  // The initial fields apply to every grid (each interpolates them onto its nodes); [boundary] forces the root.
  std::optional<FieldSource> surface_deformation;  // eta0 added to the sea surface, m
  std::optional<FieldSource> bottom_deformation;   // bottom uplift eta0 (the surface moves with it), m
  std::optional<FieldSource> u_velocity;           // initial velocity along x / east, m/s
  std::optional<FieldSource> v_velocity;           // initial velocity along y / north, m/s
  // [source]: an earthquake given by its faults ([[source.fault]] tables and a subfaults CSV file), applied on every
  // grid (each evaluates it at its own nodes). Positions are as given (degrees or m), checked against the grids
  // once they are read.
  std::vector<Subfault> faults;
  std::vector<bool> fault_in_degrees;              // per fault: given as longitude_deg/latitude_deg (else x_m/y_m)
  SourceOptions source;
  std::string subfaults_file;                      // [source] subfaults_file, resolved ("" = none)
  bool has_boundary = false;                       // [boundary] given
  // Per side of the root grid (west, east, south, north): its kind, and its file where it is forced.
  std::array<SideKind, 4> boundary_kinds{SideKind::open, SideKind::open, SideKind::open, SideKind::open};
  std::array<std::string, 4> boundary_files;       // resolved; "" = not forced
  bool has_boundary_file() const {
    return std::any_of(boundary_files.begin(), boundary_files.end(), [](const std::string& f) { return !f.empty(); });
  }
  bool stop_when_input_ends = false;               // end the run when the boundary input ends
  OutputSpec output;
  std::vector<GaugeSpec> gauges;                   // [[gauge]]
  std::optional<double> reference_max_runup_m;     // [reference]: printed beside the computed runup
  std::string reference_description;

  std::string where(const std::string& key) const { return keys.where(key); }
};

// A path given in the case file, relative to the case file's directory `dir` unless absolute.
std::string resolve(const std::string& dir, const std::string& path);

// [source] (case_source.cpp): its options, [[source.fault]] tables and subfaults file, into c.faults.
void read_source(TableReader& top, Case& c);

// Reads and validates a case: the file `path`, or `doc` when given (a case made in memory, e.g. a Python dict:
// `path` then only names it in messages, and its relative paths are relative to path's directory), with the keys of
// `overrides` put over the case's (merge_overrides). Throws Error naming the file, the line and the key; a key
// that came from the overrides has no line.
Case read_case(const std::string& path, const toml::table* doc = nullptr, const toml::table* overrides = nullptr);

// Puts the keys of `overrides` over those of `doc`: a table merges into the table of the same name, any other
// value replaces the case's. A key that has an alternative (steps / duration_s, every_steps / every_s) removes
// it, and the keys of [run] may be given at the top level (steps = 200 is run.steps = 200).
void merge_overrides(toml::table& doc, const toml::table& overrides);

// Side names in the order of Case::boundary_files.
extern const std::array<const char*, 4> kBoundarySides;

}  // namespace scarp::native
