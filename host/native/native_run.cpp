// native_run.cpp — the program flow of `scarp run`: the start-up of docs/scheme.md §6.1 from a TOML case, the time
// loop of §6.2 for a tree of one-way nested grids (NestTree, §10, §15; a single grid is a tree of one), with CF
// outputs per grid on their cadences, the mass balance and the summary.
#include "native_run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "../../kernels/portable.h"
#include "../core/run_log.hpp"
#include "../core/input_checks.hpp"
#include "../core/start_up.hpp"
#include "../core/pass_dump.hpp"
#include "../core/nest_tree.hpp"
#include "../core/parallel.hpp"
#include "../core/profile.hpp"
#include "../core/progress.hpp"
#include "../core/solver.hpp"
#include "../core/state_monitor.hpp"
#include "case_file.hpp"
#include "cf_inputs.hpp"
#include "checkpoint.hpp"
#include "cf_outputs.hpp"
#include "fault_inputs.hpp"
#include "interrupt.hpp"
#include "../core/output_files.hpp"

namespace scarp::native {

namespace {

namespace fs = std::filesystem;

// The boundary input of [boundary] (by dimension and variable names): the forced sides' files; null when no
// side is forced. A side not swept (west/east of a grid of 2 columns or fewer, south/north of 2 rows or fewer)
// may only be "open". Errors name the side's own key.
std::shared_ptr<BoundaryInput> read_boundary(const Case& c, const Grid& grid) {
  if (!c.has_boundary) return nullptr;
  const bool sweeps[4] = {grid.nx > 2, grid.nx > 2, grid.ny > 2, grid.ny > 2};
  for (size_t s = 0; s < 4; ++s) {
    const std::string key = std::string("boundary.") + kBoundarySides[s];
    if (!sweeps[s] && c.boundary_kinds[s] != SideKind::open)
      throw CaseError(fmt::format("{} is given, but the grid ({} x {} nodes) has no sweep across that side: it can "
                                  "only be \"open\"",
                                  c.where(key), grid.nx, grid.ny));
    if (c.boundary_kinds[s] == SideKind::forced && !input_file_exists(c.boundary_files[s]))
      throw CaseError(fmt::format("{} {}: cannot find the file", c.where(key), c.boundary_files[s]));
  }
  if (!c.has_boundary_file()) return nullptr;
  try {
    return std::make_shared<BoundaryInput>(c.boundary_files, grid, c.grids.front().physics.still_sea_threshold_m,
                                           "the [boundary] files", BoundaryLayout::by_name);
  } catch (const BoundarySideError& e) {
    throw CaseError(c.where(std::string("boundary.") + kBoundarySides[static_cast<size_t>(e.side)]) + " " + e.what());
  } catch (const Error& e) {
    throw CaseError(c.where("boundary") + " " + e.what());
  }
}

// The wall sides of [boundary] (west, east, south, north).
std::array<bool, 4> wall_sides(const Case& c) {
  std::array<bool, 4> walls{};
  for (size_t s = 0; s < 4; ++s) walls[s] = c.boundary_kinds[s] == SideKind::wall;
  return walls;
}

// The gauges of [[gauge]] on grid number `grid_index` at their nodes: the nearest node to (x, y), or the node (i, j).
std::vector<GaugeNode> place_gauges(const Case& c, int grid_index, const Grid& grid) {
  auto nearest = [&](const std::string& key, const std::vector<double>& axis, double v, const char* name) {
    const double span = axis.back() - axis.front();
    if (v < axis.front() - kRelativeTolerance * span || v > axis.back() + kRelativeTolerance * span)
      throw CaseError(fmt::format("{} = {} is outside the grid ({} from {} to {})", c.where(key), v, name,
                                  axis.front(), axis.back()));
    const auto hi = std::lower_bound(axis.begin(), axis.end(), v);
    if (hi == axis.begin()) return 0;
    if (hi == axis.end()) return static_cast<int>(axis.size()) - 1;
    const auto lo = hi - 1;
    return static_cast<int>((v - *lo <= *hi - v ? lo : hi) - axis.begin());
  };
  auto index = [&](const std::string& key, long v, int n) {
    if (v < 1 || v > n) throw CaseError(fmt::format("{} = {} is outside the grid (1..{})", c.where(key), v, n));
    return static_cast<int>(v - 1);
  };
  std::vector<GaugeNode> nodes;
  for (const auto& g : c.gauges) {
    if (g.grid_index != grid_index) continue;
    GaugeNode n;
    n.name = g.name;
    if (g.x) {
      if (!g.y && grid.ny > 1)
        throw CaseError(fmt::format("{}: 'y' is missing (the grid has {} rows)", c.keys.location(g.key), grid.ny));
      n.i = nearest(g.key + ".x", grid.x, *g.x, grid.spherical ? "longitude" : "x");
      n.j = g.y ? nearest(g.key + ".y", grid.y, *g.y, grid.spherical ? "latitude" : "y") : 0;
      n.requested_x = *g.x;
      n.requested_y = g.y.value_or(grid.y.front());
    } else {
      if (!g.j && grid.ny > 1)
        throw CaseError(fmt::format("{}: 'j' is missing (the grid has {} rows)", c.keys.location(g.key), grid.ny));
      n.i = index(g.key + ".i", *g.i, grid.nx);
      n.j = g.j ? index(g.key + ".j", *g.j, grid.ny) : 0;
    }
    nodes.push_back(n);
  }
  // The gauges' depths, from a rank that holds each node (an MPI run: every rank gets them; NaN: not held here).
  std::vector<double> mine, all;
  for (const GaugeNode& n : nodes) mine.push_back(grid.holds(n.i, n.j) ? grid.dep[grid.held_at(n.i, n.j)] : NAN);
  if (grid.block) ranks::gather_values(mine, all);
  else all = mine;
  for (size_t g = 0; g < nodes.size(); ++g)
    for (size_t r = 0; r * nodes.size() < all.size(); ++r)
      if (const double d = all[r * nodes.size() + g]; !std::isnan(d)) {
        nodes[g].depth_m = d;
        break;
      }
  return nodes;
}

// One grid of the run as read, checked before any output exists.
struct GridInputs {
  const GridSpec* spec = nullptr;          // in RunInputs::c
  Grid grid;                               // walls applied, and the bottom deformation
  GridReport report;
  State initial;                           // the initial state (§4.2), given to the grid when it starts
  CourantNumber courant;                   // the largest at the start
  std::vector<GaugeNode> gauges;           // the gauges placed in this grid
  std::pair<double, double> depth_range;   // the depths' (min, max) over the whole grid (every rank's), m (the log)
  std::vector<std::string> frame_variables;
  std::optional<GridSource> source;        // the [source] faults on this grid (none without [source])
};

// Everything a run reads, checked before any output exists.
struct RunInputs {
  Case c;
  std::vector<GridInputs> grids;           // as c.grids: the root first, every parent before its children
  std::shared_ptr<BoundaryInput> boundary; // [boundary], forcing the root; null if none
  const FieldSource* eta_spec = nullptr;   // surface or bottom deformation (in c)
  std::optional<InitialSource> eta, u, v;  // the initial fields on their lattices, each grid's part of them
  double t0 = 0;                           // model time at the start, s
  std::string directory;                   // output directory
  std::string case_hash;                   // case_file_hash of the case file (checkpoints)
  std::vector<InputFile> inputs;           // the other files it reads, hashed (with checkpoints or --resume)
};

// The nesting checks (nesting_problem, the engine's) of a grid against its parent, naming the case file and key.
void check_nesting(const Case& c, const GridInputs& child, const GridInputs& parent) {
  const GridSpec& s = *child.spec;
  const Grid& g = child.grid;
  const std::string problem = nesting_problem(s.name, g.x, g.y, g.spherical, parent.grid);
  if (!problem.empty())
    throw CaseError(fmt::format("{} = \"{}\": {}", c.where(s.key + ".parent"), s.parent, problem));
}

// What a grid of the run holds (an MPI run: its rank's block and halo, of the layout its solver will have).
HeldNodes held_nodes(const RunOptions& opt, const GridSpec& spec) {
  return [&opt, &spec](int nx, int ny) -> std::optional<NodeRect> {
    std::optional<BlockLayout> layout;
    try {
      layout = run_layout(nx, ny, opt.backend_options.decomposition, spec.name);
    } catch (const CaseError&) {
      throw;
    } catch (const Error& e) {
      throw CaseError(e.what());  // the layout's own error, not one of the grid file
    }
    if (!layout) return std::nullopt;
    return held_rect(layout, nx, ny);
  };
}

// The smallest and largest depth of the grid (over every rank's held nodes: the whole grid's).
std::pair<double, double> depth_range(const Grid& grid) {
  double lo = INFINITY, hi = -INFINITY;
  for (double d : grid.dep) {
    if (d < lo) lo = d;
    if (d > hi) hi = d;
  }
  return grid.block ? ranks::min_max(lo, hi) : std::make_pair(lo, hi);
}

// Every grid's file, read (an MPI run: each rank reads its block of the depth), with the [source] faults on it.
void read_grids(RunInputs& in, const RunOptions& opt) {
  const Case& c = in.c;
  in.grids.resize(c.grids.size());
  for (size_t n = 0; n < c.grids.size(); ++n) {
    GridInputs& g = in.grids[n];
    g.spec = &c.grids[n];
    g.grid = read_grid_file(*g.spec, c, g.report, held_nodes(opt, *g.spec));
  }
  if (!c.faults.empty()) {
    std::vector<const Grid*> grids;
    for (const GridInputs& g : in.grids) grids.push_back(&g.grid);
    check_fault_positions(c, grids);
  }
  for (GridInputs& g : in.grids) {
    auto read_depth = [&g](const NodeRect& box) { return read_depth_box(g.grid, g.report, box); };
    if (!c.faults.empty()) g.source = source_on_grid(c, g.grid, read_depth);  // before walls: the sea floor's slope
    if (g.spec->walls_at_depth_m) apply_walls(g.grid, *g.spec->walls_at_depth_m);  // §3.3, before the ICs
    if (g.spec->parent_index < 0) apply_wall_sides(g.grid, wall_sides(c));         // [boundary] "wall" sides
    if (g.spec->parent_index >= 0) check_nesting(c, g, in.grids[static_cast<size_t>(g.spec->parent_index)]);
  }
}

// The start-up of grid n (§4.2 and its checks) from the inputs read: its initial state (on its held nodes), the
// Courant check, the gauges and the log's figures.
void start_up_grid(RunInputs& in, size_t n) {
  const Case& c = in.c;
  GridInputs& g = in.grids[n];
  const GridSpec& spec = *g.spec;
  const GridPhysics& ph = spec.physics;
  InitialFields fields;
  auto field = [n](const std::optional<InitialSource>& src) {
    const InitialSource::Part& part = src->parts[n];
    return InitialField{&src->lattice, &part.values, &part.box};
  };
  if (in.eta) fields.eta = field(in.eta);
  if (in.u) fields.u = field(in.u);
  if (in.v) fields.v = field(in.v);
  fields.bottom_deformation = c.bottom_deformation.has_value();
  // §4.2 (may change grid.dep). A nested grid gets the same fields (the same record) when it starts later.
  g.initial = initial_state(g.grid, g.source ? source_initial_fields(fields, *g.source) : fields, ph.min_flow_depth_m);
  // Over the held nodes, the largest of every rank's (an MPI run).
  g.courant = max_courant_number(g.grid, ShortestSpacing(g.grid), spec.time_step_s, g.initial,
                                 std::sqrt(SCARP_G * ph.min_flow_depth_m));
  if (g.grid.block) g.courant = max_courant_over_ranks(g.courant, g.grid.nx);
  require_courant_at_most_one(g.courant, g.grid, spec.time_step_s, c.where(spec.key + ".time_step_s"));
  g.gauges = place_gauges(c, static_cast<int>(n), g.grid);
  g.depth_range = depth_range(g.grid);
  if (c.output.frame_variables) {
    g.frame_variables = *c.output.frame_variables;
  } else {
    g.frame_variables.push_back("eta");
    if (g.grid.nx > 2) g.frame_variables.push_back("u");
    if (g.grid.ny > 2) g.frame_variables.push_back("v");
  }
  // Applied: the grid's part of the fields and the deformation are not needed any more (a kinematic motion is).
  for (auto* src : {&in.eta, &in.u, &in.v})
    if (*src) std::vector<double>().swap((*src)->parts[n].values);
  if (g.source) {
    g.source->deformation = GridDeformation{};
    std::vector<double>().swap(g.source->surface_extra);
  }
}

RunInputs read_inputs(const RunOptions& opt) {
  RunInputs in;
  in.c = read_case(opt.case_path, opt.case_table, opt.overrides);
  const Case& c = in.c;
  read_grids(in, opt);
  const Grid& root = in.grids.front().grid;
  in.boundary = read_boundary(c, root);
  const std::optional<double> t_start =
      in.boundary ? std::optional<double>(in.boundary->start_time()) : std::nullopt;
  in.eta_spec = c.surface_deformation ? &*c.surface_deformation : c.bottom_deformation ? &*c.bottom_deformation : nullptr;
  // Every grid uses the same coordinates (check_nesting): the root's decide what the fields must be in. Each grid
  // gets the part of each field its held nodes interpolate from.
  std::vector<const Grid*> grids;
  for (const GridInputs& g : in.grids) grids.push_back(&g.grid);
  if (in.eta_spec) in.eta = read_initial_source(*in.eta_spec, c, t_start, root.spherical, grids);
  if (c.u_velocity) in.u = read_initial_source(*c.u_velocity, c, t_start, root.spherical, grids);
  if (c.v_velocity) in.v = read_initial_source(*c.v_velocity, c, t_start, root.spherical, grids);
  // Start time (§6.1 step 7): the boundary start, else the first record of the primary field (eta, u, v).
  const InitialSource* primary = in.eta ? &*in.eta : in.u ? &*in.u : in.v ? &*in.v : nullptr;
  if (in.boundary)
    in.t0 = in.boundary->start_time();
  else if (primary && !primary->times.empty())
    in.t0 = primary->times.front();

  for (size_t n = 0; n < in.grids.size(); ++n) start_up_grid(in, n);
  in.directory = !opt.out_dir.empty()            ? opt.out_dir
                 : !c.output.directory.empty() ? c.output.directory
                                               : fs::path(c.path).stem().string() + "-output";
  return in;
}

// A ratio of time steps for the log: "4", or "3.33333" when it is not whole.
std::string ratio_text(double r) {
  const double whole = std::round(r);
  return std::fabs(r - whole) <= kRelativeTolerance * r ? fmt::format("{}", static_cast<long>(whole)) : fmt::format("{:.6g}", r);
}

// The log's account of one grid: what was read, how, and how it runs.
void log_grid(std::ostream& log, const Case& c, const GridInputs& g, const Solver& solver) {
  const GridSpec& spec = *g.spec;
  const Grid& grid = solver.grid();
  const GridReport& r = g.report;
  log << fmt::format("grid '{}': {} ({} x {} nodes, {}; coordinates from {}); depth '{}' (found by {}{}), x '{}', "
                     "y '{}'\n",
                     spec.name, grid.path, grid.nx, grid.ny, grid.spherical ? "spherical" : "Cartesian",
                     r.coordinates_from, r.depth_variable, r.depth_found_by,
                     r.depth_is_elevation ? ", an elevation: negated" : "", r.x_variable, r.y_variable);
  if (spec.parent_index >= 0)
    log << fmt::format("  nested in '{}': {} steps per parent step, {} per root step\n", spec.parent,
                       ratio_text(spec.steps_per_parent_step), ratio_text(spec.steps_per_root_step));
  const auto [s1lo, s1hi] = solver.metric_ranges().s1;
  const auto [s2lo, s2hi] = solver.metric_ranges().s2;
  const auto [dlo, dhi] = g.depth_range;
  log << fmt::format("  x spacing {:.8g} .. {:.8g} m, y spacing {:.8g} .. {:.8g} m, depth {:.8g} .. {:.8g} m{}\n", s1lo,
                     s1hi, s2lo, s2hi, dlo, dhi,
                     spec.walls_at_depth_m ? fmt::format(" (walls at depth <= {} m)", *spec.walls_at_depth_m) : "");
  if (const std::string b = block_summary(solver.blocks()); !b.empty()) log << "  " << b << "\n";
  const GridPhysics& ph = spec.physics;
  log << fmt::format("  dt {} s, h_min {} m, manning_n_squared {}, still-sea threshold {} m; largest Courant number "
                     "at the start {:.4g}\n",
                     spec.time_step_s, ph.min_flow_depth_m, ph.manning_n_squared, ph.still_sea_threshold_m,
                     g.courant.value);
  for (const auto& n : g.gauges)
    log << fmt::format("  gauge '{}' at node ({}, {}): x = {}, y = {}, depth {} m\n", n.name, n.i + 1, n.j + 1,
                       grid.x[static_cast<size_t>(n.i)], grid.y[static_cast<size_t>(n.j)], n.depth_m);
  // The cadences: intervals of simulated time, the same on every grid.
  const OutputSpec& o = c.output;
  const double dt_root = c.grids.front().time_step_s;
  auto every = [&](long root_steps) { return fmt::format("{} s", static_cast<double>(root_steps) * dt_root); };
  log << fmt::format("  frames every {} ({}), maxima every {}, gauges every {}, arrival checked every {}\n",
                     every(o.frames_every_steps), fmt::join(g.frame_variables, ", "), every(o.maxima_every_steps),
                     every(o.gauges_every_steps), every(o.arrival_every_steps));
}

// The log's account of the inputs.
void log_inputs(std::ostream& log, const RunInputs& in, NestTree& tree) {
  const Case& c = in.c;
  log << "scarp " << SCARP_VERSION << " (native mode), started " << local_time_text() << "\n";
  log << "case " << c.path << (c.title.empty() ? "" : ": " + c.title) << "\n";
  log << fmt::format("backend {}, threads {}; {} grid{}, {} steps of the root grid\n", tree.solver(0).backend().name(),
                     omp_get_max_threads(), in.grids.size(), in.grids.size() > 1 ? "s" : "", c.steps);
  for (size_t g = 0; g < in.grids.size(); ++g) log_grid(log, c, in.grids[g], tree.solver(static_cast<int>(g)));
  auto log_source = [&](const char* what, const FieldSource* s, const std::optional<InitialSource>& src) {
    if (!src) return;
    log << fmt::format("{} {} '{}': {} x {} points, min {:.8g}, max {:.8g}", what, s->file, src->variable,
                       src->lattice.xs.size(), src->lattice.ys.size(), src->min, src->max);
    if (!src->times.empty())
      log << fmt::format(", record {} of {} (t = {} s)", src->record + 1, src->times.size(),
                         src->times[static_cast<size_t>(src->record)]);
    log << "\n";
  };
  log_source(c.bottom_deformation ? "bottom deformation" : "surface deformation", in.eta_spec, in.eta);
  log_source("u velocity", c.u_velocity ? &*c.u_velocity : nullptr, in.u);
  log_source("v velocity", c.v_velocity ? &*c.v_velocity : nullptr, in.v);
  if (c.has_boundary) {
    const char* kinds[] = {"open (still water outside)", "wall", "forced"};
    for (size_t s = 0; s < 4; ++s)
      log << fmt::format("boundary {}: {}{}\n", kBoundarySides[s], kinds[static_cast<int>(c.boundary_kinds[s])],
                         c.boundary_files[s].empty() ? "" : " by " + c.boundary_files[s]);
  }
  if (in.boundary) {
    log << fmt::format("boundary threshold reached at record {} of {}: the run starts at t = {} s\n",
                       in.boundary->start_record() + 1, in.boundary->records(), in.boundary->start_time());
  }
  log << fmt::format("start at t = {} s ({} + {} s); arrival threshold {} m\n", in.t0, c.event_start, in.t0,
                     c.output.arrival_threshold_m);
}

// The maximum runup of a grid ([output.runup]): within the region, the highest max elevation on flooded land
// (depth <= 0), else on any node ever wet; with at = "walls", on the ever-wet nodes next to a wall node. Each rank
// searches its own nodes (an MPI run; the one process its grid), and the best of them is taken: the highest, of
// equals the first in memory order, as one search over the whole grid finds.
void find_runup(Solver& solver, const RunupSpec& spec, GridSummary& summary) {
  const Grid& grid = solver.grid();
  const State& s = solver.local_state();
  const double celmin = solver.celmin();
  const NodeRect o = solver.owned();
  auto in_region = [&](int i, int j) {
    const double x = grid.x[static_cast<size_t>(i)], y = grid.y[static_cast<size_t>(j)];
    return !(spec.x_min && x < *spec.x_min) && !(spec.x_max && x > *spec.x_max) && !(spec.y_min && y < *spec.y_min) &&
           !(spec.y_max && y > *spec.y_max);
  };
  // An owned node's neighbours inside the grid are held (the halo, at a cut between blocks).
  auto wall = [&](int i, int j) {
    return i >= 0 && i < grid.nx && j >= 0 && j < grid.ny && grid.dep[grid.held_at(i, j)] == kWallDepth;
  };
  auto next_to_wall = [&](int i, int j) { return wall(i - 1, j) || wall(i + 1, j) || wall(i, j - 1) || wall(i, j + 1); };
  for (int pass = spec.at_walls ? 1 : 0; pass < 2 && !summary.runup_found; ++pass) {  // land first, then any wet node
    double best = -INFINITY;
    long long best_node = -1;  // whole-grid index, -1: none
    for (int j = o.j0; j < o.j0 + o.ny; ++j) {
      for (int i = o.i0; i < o.i0 + o.nx; ++i) {
        const size_t k = grid.held_at(i, j);
        if (!(s.hmax[k] > celmin) || (pass == 0 && s.dep[k] > 0) || !in_region(i, j)) continue;
        if (spec.at_walls && !next_to_wall(i, j)) continue;
        const double e = surface_elevation(s.hmax[k], s.dep[k]);
        if (e > best) {
          best = e;
          best_node = static_cast<long long>(grid.at(i, j));
        }
      }
    }
    if (const BlockExchange* b = solver.blocks()) {  // node indices travel as doubles (exact below 2^53)
      std::vector<double> all;
      b->gather_values({static_cast<double>(best_node), best}, all);
      best_node = -1;
      for (size_t r = 0; 2 * r < all.size(); ++r) {
        const long long node = static_cast<long long>(all[2 * r]);
        if (node >= 0 && (best_node < 0 || all[2 * r + 1] > best || (all[2 * r + 1] == best && node < best_node))) {
          best = all[2 * r + 1];
          best_node = node;
        }
      }
    }
    if (best_node < 0) continue;
    summary.max_runup_m = best;
    summary.runup_x = grid.x[static_cast<size_t>(best_node % grid.nx)];
    summary.runup_y = grid.y[static_cast<size_t>(best_node / grid.nx)];
    summary.land_flooded = pass == 0;
    summary.runup_found = true;
  }
  summary.runup_what = !summary.runup_found ? "no node ever wet there"
                       : spec.at_walls      ? "highest water at a wall"
                       : summary.land_flooded ? "highest water level on flooded land"
                                              : "no land was flooded: highest water level";
  if (spec.has_region()) {
    auto bound = [](const std::optional<double>& v, double none) { return fmt::format("{:g}", v.value_or(none)); };
    summary.runup_what += fmt::format(" in x {} .. {}, y {} .. {}", bound(spec.x_min, -INFINITY),
                                      bound(spec.x_max, INFINITY), bound(spec.y_min, -INFINITY),
                                      bound(spec.y_max, INFINITY));
  }
}

// The error of an unsound node (first_unsound_node) of grid `g`: its grid, node, place and the time. The node's
// depth comes from its owner (collective in an MPI run: every rank has the same node).
std::string unsound_message(const RunInputs& in, int g, Solver& solver, long long node, const char* what, double t) {
  const GridSpec& spec = *in.grids[static_cast<size_t>(g)].spec;
  const Grid& grid = solver.grid();
  const size_t k = static_cast<size_t>(node), nx = grid.x.size();
  const double depth = solver.state_at({static_cast<GlobalIndex>(node)}).dep[0];
  return fmt::format("{}: the solution {} at t = {} s at node ({}, {}) (x = {}, y = {}, depth {} m) of grid '{}': the "
                     "run stopped there, with its outputs so far in {}; a smaller '{}.time_step_s' or a larger "
                     "'physics.min_flow_depth_m', or less friction, may help",
                     in.c.path, what, t, k % nx + 1, k / nx + 1, grid.x[k % nx], grid.y[k / nx], depth, spec.name,
                     in.directory, spec.key);
}

// The nest tree of the inputs. The initial states move into it (each is needed once, when its grid starts).
std::unique_ptr<NestTree> make_tree(RunInputs& in, const RunOptions& opt) {
  std::vector<NestTree::GridSetup> setups;
  for (GridInputs& g : in.grids) {
    const GridSpec& spec = *g.spec;
    NestTree::GridSetup s;
    s.name = spec.name;
    // An MPI run: the grid, its initial state and a moving bottom are this rank's block and halo, as read.
    s.grid = std::move(g.grid);  // the tree's solver keeps the one copy: tree.grid(g) from here on
    s.parent = spec.parent_index;
    s.dt = spec.time_step_s;
    s.min_flow_depth_m = spec.physics.min_flow_depth_m;
    s.manning_n_squared = spec.physics.manning_n_squared;
    s.still_sea_threshold_m = spec.physics.still_sea_threshold_m;
    s.backend = opt.backend;
    s.backend_options = opt.backend_options;
    s.initial_state = [&g](double) { return std::move(g.initial); };
    if (g.source && g.source->motion) {  // a kinematic rupture: the bottom where it is at t, and moving on
      std::shared_ptr<BottomMotion> motion = g.source->motion;
      s.initial_state = [&g, motion](double t) {
        State start = std::move(g.initial);
        motion->move(-INFINITY, t, start);
        return start;
      };
      s.move_bottom = [motion](double t0, double t1, State& state) { return motion->move(t0, t1, state); };
    }
    setups.push_back(std::move(s));
  }
  setups.front().file_input = in.boundary;
  try {
    return std::make_unique<NestTree>(std::move(setups), in.t0);
  } catch (const Error& e) {  // check_nesting and read_case made NestTree's checks already: this is a safety net
    throw CaseError(in.c.path + ": " + e.what());
  }
}

// One output cadence of a grid: an interval of simulated time, N root steps being N x the root's time step
// seconds, the same on every grid whatever its time step (docs/case-file.md, [output]). A record is due at the
// grid's start and after the first of its steps whose time since the run's start reaches each next multiple of
// the interval; a tolerance of kRelativeTolerance (1e-9) intervals makes 59.99999999 s count as 60. With a whole number of steps per
// root step this is every N x (steps per root step) of the grid's steps, counted from the run's start.
class Cadence {
 public:
  explicit Cadence(double interval_s = 1) : interval_s_(interval_s) {}
  // The grid starts `elapsed_s` after the run's start: its start record stands for the multiples reached by then.
  void start(double elapsed_s) { next_ = multiples(elapsed_s) + 1; }
  // The multiple of the interval the next record waits for: what a checkpoint keeps of the cadence.
  long next() const { return next_; }
  void restore(long next) { next_ = next; }
  // After a step that ends `elapsed_s` after the run's start: whether a record is due (and if so, the next one).
  bool due(double elapsed_s) {
    const long reached = multiples(elapsed_s);
    if (reached < next_) return false;
    next_ = reached + 1;
    return true;
  }

 private:
  long multiples(double elapsed_s) const { return static_cast<long>(std::floor(elapsed_s / interval_s_ + kRelativeTolerance)); }
  double interval_s_;
  long next_ = 1;  // the multiple of the interval the next record waits for
};

// The names of a grid's frames and gauges files in the output directory.
std::string frames_file(const std::string& grid) { return grid + "_frames.nc"; }
std::string gauges_file(const std::string& grid) { return grid + "_gauges.nc"; }

// The frames and gauges files of one grid written before a checkpoint, set aside for a resumed run to copy.
struct EarlierOutputs {
  std::string frames, gauges;  // paths; gauges "" without gauges
};

// The outputs of one grid and what they track.
struct GridOutputs {
  std::unique_ptr<CfFramesWriter> frames;
  std::unique_ptr<CfMaximaWriter> maxima;
  std::unique_ptr<CfGaugesWriter> gauges;  // null: no gauge in this grid
  // (gauges is null on the ranks other than 0 of an MPI run: rank 0 writes it)
  bool has_gauges = false;                 // the grid has gauges
  std::vector<GlobalIndex> gauge_nodes;    // their nodes, j*nx + i
  size_t frames_written = 0;               // frame records so far (every rank counts them)
  std::vector<double> arrival_s;  // host copy of the backend's first-arrival times, s (NaN: not arrived)
  Cadence frames_due, maxima_due, gauges_due, arrival_due;
  double dt = 0;  // the grid's time step, s
  // Seconds from the run's start to this grid's start. Counted, as the parent's start plus its steps times its
  // time step, rather than read from the accumulated clock, so that a long run's cadences do not drift.
  double start_s = 0;
  double elapsed_s(long step) const { return start_s + static_cast<double>(step) * dt; }
  double volume_start = 0;
};

// The CF outputs of every grid as a sink of the engine: frames, maxima (with first arrival) and gauges on their
// cadences, the frame lines of the log, the finiteness check at each frame.
class NativeSink final : public NestTree::GridSink {
 public:
  NativeSink(const RunInputs& in, NestTree& tree, OutputFiles& files, std::ostream& log)
      : in_(in), tree_(tree), log_(log), out_(static_cast<size_t>(tree.size())) {
    const Case& c = in.c;
    const CfContext cf = cf_context(c, "run");
    const double dt_root = c.grids.front().time_step_s;
    for (int g = 0; g < tree.size(); ++g) {
      const GridInputs& gi = in.grids[static_cast<size_t>(g)];
      const Grid& grid = tree.grid(g);
      const std::string& name = gi.spec->name;
      GridOutputs& o = out_[static_cast<size_t>(g)];
      o.has_gauges = !gi.gauges.empty();
      for (const GaugeNode& n : gi.gauges) o.gauge_nodes.push_back(global_index(n.i, n.j, grid.nx));
      // An MPI run (docs/mpi.md): frames and maxima are written by every rank together, each its own block; the
      // gauges by rank 0, from the gauges' nodes gathered.
      const BlockExchange* blocks = tree.solver(g).blocks();
      o.frames = std::make_unique<CfFramesWriter>(files.add(frames_file(name)), grid, gi.frame_variables,
                                                c.output.subsample_x, c.output.subsample_y, cf, blocks);
      o.maxima = std::make_unique<CfMaximaWriter>(files.add(name + "_maxima.nc"), grid, c.output.arrival_threshold_m,
                                                  cf, blocks);
      if (o.has_gauges) {
        const std::string path = files.add(gauges_file(name));
        if (ranks::is_root()) o.gauges = std::make_unique<CfGaugesWriter>(path, grid, gi.gauges, cf);
      }
      o.frames_due = Cadence(static_cast<double>(c.output.frames_every_steps) * dt_root);
      o.maxima_due = Cadence(static_cast<double>(c.output.maxima_every_steps) * dt_root);
      o.gauges_due = Cadence(static_cast<double>(c.output.gauges_every_steps) * dt_root);
      o.arrival_due = Cadence(static_cast<double>(c.output.arrival_every_steps) * dt_root);
      o.dt = gi.spec->time_step_s;
    }
  }

  // After grid g starts (step 0) and after each of its steps: the outputs on their cadences.
  void stepped(int g, long step, double t) override {
    const auto io_start = std::chrono::steady_clock::now();
    if (step == 0)
      start_grid(g, t);
    else
      after_step(g, step, t);
    io_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - io_start).count();
  }
  void input_ended(int g, long step) override {
    if (g != 0) return;
    log_ << fmt::format("boundary input ended at step {} (t = {} s)\n", step,
                        in_.t0 + static_cast<double>(step) * in_.c.grids.front().time_step_s);
  }

  // Files are synced (readable even if the program is killed) after each maxima rewrite and at most every 5 s
  // otherwise: an HDF5 flush per record would cost more than the time step of a small grid.
  void sync(bool now) {
    const auto clock = std::chrono::steady_clock::now();
    bool due = now || clock - last_sync_ >= std::chrono::seconds(5);
    if (ranks::size() > 1) due = ranks::any(ranks::is_root() && due);  // a collective sync: rank 0's clock decides
    if (!due) return;
    last_sync_ = clock;
    for (GridOutputs& o : out_) {
      o.frames->sync();
      o.maxima->sync();
      if (o.gauges) o.gauges->sync();
    }
  }
  // What a checkpoint holds of grid g's outputs. The gauges' pending records must be flushed (sync).
  OutputProgress progress(int g) const {
    const GridOutputs& o = out_[static_cast<size_t>(g)];
    OutputProgress p;
    p.cadence_next = {o.frames_due.next(), o.maxima_due.next(), o.gauges_due.next(), o.arrival_due.next()};
    p.start_s = o.start_s;
    p.volume_start = o.volume_start;
    p.frames = static_cast<long>(o.frames_written);
    p.gauge_records = o.gauges ? static_cast<long>(o.gauges->records()) : 0;
    return p;
  }
  // A run resumed from checkpoint c: every grid's cursors, the records written before it (from the earlier
  // frames and gauges files, `earlier` per grid), and the maxima of the restored state.
  void resume(const Checkpoint& c, const std::vector<EarlierOutputs>& earlier) {
    for (int g = 0; g < tree_.size(); ++g) {
      GridOutputs& o = out_[static_cast<size_t>(g)];
      const OutputProgress& p = c.grids[static_cast<size_t>(g)].outputs;
      Cadence* cadences[4] = {&o.frames_due, &o.maxima_due, &o.gauges_due, &o.arrival_due};
      for (size_t k = 0; k < 4; ++k) cadences[k]->restore(p.cadence_next[k]);
      o.start_s = p.start_s;
      o.volume_start = p.volume_start;
      const EarlierOutputs& e = earlier[static_cast<size_t>(g)];
      o.frames->copy_records(e.frames, static_cast<size_t>(p.frames));
      o.frames_written = static_cast<size_t>(p.frames);
      if (tree_.started(g)) write_maxima(g);
    }
    // The gauges (rank 0's alone) after the files every rank writes: an error here leaves no rank waiting.
    for (int g = 0; g < tree_.size(); ++g) {
      GridOutputs& o = out_[static_cast<size_t>(g)];
      if (o.gauges)
        o.gauges->copy_records(earlier[static_cast<size_t>(g)].gauges,
                               static_cast<size_t>(c.grids[static_cast<size_t>(g)].outputs.gauge_records));
    }
  }
  // The last maxima of a started grid; its summary's volumes and frames.
  void finish_grid(int g, GridSummary& s) {
    GridOutputs& o = out_[static_cast<size_t>(g)];
    s.frames = o.frames_written;
    if (!s.started) return;
    write_maxima(g);
    s.volume_start = o.volume_start;
    s.volume_end = water_volume(tree_.solver(g));
  }
  void close() {
    for (GridOutputs& o : out_) {
      o.frames->close();
      o.maxima->close();
      if (o.gauges) o.gauges->close();
    }
  }
  std::string blow_up;     // set when the solution stops being sound (at a frame, or by the StateMonitor)
  double io_seconds = 0;   // wall time in the outputs, s

 private:
  void start_grid(int g, double t) {
    GridOutputs& o = out_[static_cast<size_t>(g)];
    if (const int p = tree_.parent(g); p >= 0) {
      // A nested grid starts at a step of its parent (its boundary input's start record), whose number the clocks
      // give to within far less than a step.
      const GridOutputs& po = out_[static_cast<size_t>(p)];
      o.start_s = po.elapsed_s(std::lround((t - tree_.start_time(p)) / po.dt));
      log_ << fmt::format("grid '{}' starts at t = {} s: the wave reached it\n", tree_.name(g), t);
    }
    for (Cadence* k : {&o.frames_due, &o.maxima_due, &o.gauges_due, &o.arrival_due}) k->start(o.start_s);
    o.volume_start = water_volume(tree_.solver(g));
    write_frame(g, t);
    write_gauges(g, t);
    tree_.solver(g).update_arrival(t, in_.c.output.arrival_threshold_m);
  }
  void after_step(int g, long step, double t) {
    GridOutputs& o = out_[static_cast<size_t>(g)];
    Solver& solver = tree_.solver(g);
    // The arrival check runs on the backend; the state is fetched only when an output is due (and in an MPI run
    // never gathered whole: each rank writes its block).
    const double elapsed = o.elapsed_s(step);
    if (o.arrival_due.due(elapsed)) solver.update_arrival(t, in_.c.output.arrival_threshold_m);
    const bool frame = o.frames_due.due(elapsed), maxima = o.maxima_due.due(elapsed);
    const bool gauges = o.gauges_due.due(elapsed) && o.has_gauges;
    if (frame) write_frame(g, t);
    if (gauges) write_gauges(g, t);
    if (maxima) write_maxima(g);
  }
  // The gauges' record: only their nodes are fetched (Solver::state_at; in an MPI run from their owners).
  void write_gauges(int g, double t) {
    GridOutputs& o = out_[static_cast<size_t>(g)];
    if (!o.has_gauges) return;
    Solver& solver = tree_.solver(g);
    const State at = solver.state_at(o.gauge_nodes);
    std::vector<GaugeSample> samples;
    for (size_t n = 0; n < o.gauge_nodes.size(); ++n) samples.push_back(gauge_sample(at, n, solver.celmin()));
    if (o.gauges) o.gauges->write(t, samples);
  }
  // The maxima file rewritten: in an MPI run every rank writes its block, from its own state and arrival times.
  void write_maxima(int g) {
    GridOutputs& o = out_[static_cast<size_t>(g)];
    Solver& solver = tree_.solver(g);
    solver.local_arrival(o.arrival_s);
    o.maxima->write(solver.local_state(), solver.celmin(), o.arrival_s);
  }
  // A frame, its mass balance in the file and the log, a finiteness check.
  void write_frame(int g, double t) {
    GridOutputs& o = out_[static_cast<size_t>(g)];
    Solver& solver = tree_.solver(g);
    const GridSpec& spec = *in_.grids[static_cast<size_t>(g)].spec;
    if (const UnsoundNode bad = first_unsound_node(solver); blow_up.empty() && bad.node >= 0)
      blow_up = unsound_message(in_, g, solver, bad.node, bad.what, t);
    const double volume = water_volume(solver);
    // An MPI run: every rank writes its block of the frame from its own state.
    o.frames->write(t, solver.local_state(), solver.celmin(), volume);
    ++o.frames_written;
    log_ << fmt::format("{}frame {} at t = {} s: water volume {:.10g} (relative change since its start {:.3e})\n",
                        tree_.size() > 1 ? "grid '" + spec.name + "' " : "", o.frames_written, t, volume,
                        relative_change(o.volume_start, volume));
  }

  const RunInputs& in_;
  NestTree& tree_;
  std::ostream& log_;
  std::vector<GridOutputs> out_;
  std::chrono::steady_clock::time_point last_sync_ = std::chrono::steady_clock::now();
};

// When a checkpoint is due ([run] checkpoint_every_steps, checkpoint_every_s): after every N-th root step (counted
// from the run's start, resumed or not), and after the first root step that ends S seconds of wall time after the
// last checkpoint (or the start of the time loop).
class CheckpointCadence {
 public:
  explicit CheckpointCadence(const Case& c) : every_steps_(c.checkpoint_every_steps), every_s_(c.checkpoint_every_s) {}
  bool enabled() const { return every_steps_ > 0 || every_s_ > 0; }
  bool due(long root_step) {
    const auto now = std::chrono::steady_clock::now();
    const bool by_steps = every_steps_ > 0 && root_step % every_steps_ == 0;
    bool by_time = every_s_ > 0 && std::chrono::duration<double>(now - last_).count() >= every_s_;
    // An MPI run: rank 0's clock decides, so that every rank writes the checkpoint after the same step.
    if (every_s_ > 0 && ranks::size() > 1) by_time = ranks::any(ranks::is_root() && by_time);
    if (by_steps || by_time) last_ = now;
    return by_steps || by_time;
  }

 private:
  long every_steps_;
  double every_s_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// The time loop: the root's steps (and every nested grid's as far as their parents' records reach) until the
// case's steps are done, the boundary input ends (stop_when_input_ends), Ctrl-C or a blow-up. `checkpoint` (null
// without checkpoints) is called with the loop's wall time so far, s, when one is due.
double run_loop(const RunInputs& in, const RunOptions& opt, NestTree& tree, NativeSink& sink, RunSummary& summary,
                const std::function<void(double loop_seconds)>& checkpoint) {
  const Case& c = in.c;
  const double dt_root = c.grids.front().time_step_s;
  Progress progress(opt.quiet, c.steps, in.t0, dt_root, tree.steps(0));
  CheckpointCadence checkpoints(c);
  const auto loop_start = std::chrono::steady_clock::now();
  NestTree::Loop loop;
  loop.steps = c.steps;
  loop.stop_when_input_ends = c.stop_when_input_ends;
  loop.stop_requested = [&] {
    if (!sink.blow_up.empty()) return true;
    // Every rank of an MPI run stops at the same step: when any of them got the signal.
    if (ranks::any(InterruptGuard::requested())) {
      summary.interrupted = true;
      // The signal of any rank (a rank that has none yet says 0): SIGTERM if any rank got it, as mpiexec sends it.
      summary.interrupt_signal = static_cast<int>(ranks::max(InterruptGuard::signal_number()));
    }
    return summary.interrupted;
  };
  loop.after_root_step = [&](long istep) {
    sink.sync(istep % c.output.maxima_every_steps == 0);
    if (checkpoint && checkpoints.due(istep))
      checkpoint(std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count());
    double nodes = 0;  // node-steps per root step
    for (int g = 0; g < tree.size(); ++g)
      if (tree.started(g))
        nodes += static_cast<double>(tree.grid(g).size()) * in.grids[static_cast<size_t>(g)].spec->steps_per_root_step;
    progress.update(istep, tree.time(0), nodes);
    if (opt.on_root_step) opt.on_root_step(istep, c.steps, tree.time(0));
  };
  tree.run(loop);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  progress.finish();
  return wall;
}

// The summary of every grid (with the last maxima), and the case's runup: the highest on flooded land of all
// grids, else the highest water level.
void summarize(const RunInputs& in, NestTree& tree, NativeSink& sink, double wall, RunSummary& summary) {
  summary.steps = tree.steps(0);
  summary.t_end = tree.time(0);
  summary.wall_seconds = wall;
  double node_steps = 0;
  bool have_runup = false;
  for (int g = 0; g < tree.size(); ++g) {
    const Grid& grid = tree.grid(g);
    GridSummary s;
    s.name = tree.name(g);
    s.parent = tree.parent(g) >= 0 ? tree.name(tree.parent(g)) : "";
    s.nx = grid.nx;
    s.ny = grid.ny;
    s.spherical = grid.spherical;
    s.dt = in.grids[static_cast<size_t>(g)].spec->time_step_s;
    s.started = tree.started(g);
    s.steps = tree.steps(g);
    s.step_seconds = tree.step_seconds(g);
    s.node_steps_per_second = s.step_seconds > 0 ? static_cast<double>(grid.size()) * s.steps / s.step_seconds : 0;
    node_steps += static_cast<double>(grid.size()) * s.steps;
    sink.finish_grid(g, s);
    if (s.started) {
      s.t_end = tree.time(g);
      s.t_start = tree.start_time(g);
      find_runup(tree.solver(g), in.c.output.runup, s);
      const bool better = !have_runup || (s.land_flooded && !summary.land_flooded) ||
                          (s.land_flooded == summary.land_flooded && s.max_runup_m > summary.max_runup_m);
      if (s.runup_found && better) {
        summary.max_runup_m = s.max_runup_m;
        summary.land_flooded = s.land_flooded;
        have_runup = true;
      }
    }
    summary.grids.push_back(s);
  }
  summary.node_steps_per_second = wall > 0 ? node_steps / wall : 0;
}

// "peak Courant number 0.57 at t = 12 s at node (3, 1) (x = 1, y = 0)", the log's and the summary's line.
std::string peak_courant_text(const GridSummary& g) {
  if (g.peak_courant_i < 0) return "peak Courant number: no wet node sampled";
  return fmt::format("peak Courant number {:.3g} at t = {:.6g} s at node ({}, {}) (x = {:.6g}, y = {:.6g})",
                     g.peak_courant, g.peak_courant_t, g.peak_courant_i, g.peak_courant_j, g.peak_courant_x,
                     g.peak_courant_y);
}

// The end of the log: how the run ended, and each grid's steps, runup and mass balance.
// An MPI run: rank 0's halo traffic per grid (every rank's is alike but for the blocks at the grid's edges).
void log_exchanges(std::ostream& log, NestTree& tree) {
  for (int g = 0; g < tree.size(); ++g) {
    const BlockExchange* b = tree.solver(g).blocks();
    if (!b || tree.steps(g) == 0) continue;
    log << "MPI: grid '" << tree.name(g) << "', " << exchange_summary(*b, tree.steps(g), tree.step_seconds(g)) << "\n";
  }
}

void log_end(std::ostream& log, const RunSummary& summary, const std::string& blow_up) {
  const bool nest = summary.grids.size() > 1;
  if (!blow_up.empty()) log << "error: " << blow_up << "\n";
  if (summary.interrupted)
    log << fmt::format("interrupted ({}) at t = {} s after {} steps\n",
                       InterruptGuard::signal_name(summary.interrupt_signal), summary.t_end, summary.steps);
  log << fmt::format("end at t = {} s after {} steps; {:.3f} s in the time loop, {:.4g} node-steps/s\n", summary.t_end,
                     summary.steps, summary.wall_seconds, summary.node_steps_per_second);
  for (const GridSummary& s : summary.grids) {
    const std::string grid = nest ? "grid '" + s.name + "': " : "";
    if (!s.started) {
      log << grid << "not started: the wave did not reach it\n";
      continue;
    }
    if (nest)
      log << fmt::format("{}{} steps from t = {} to {} s, {:.3f} s in its steps, {:.4g} node-steps/s\n", grid, s.steps,
                         s.t_start, s.t_end, s.step_seconds, s.node_steps_per_second);
    log << grid << peak_courant_text(s) << "\n";
    if (s.runup_found)
      log << fmt::format("{}max runup {:.6g} m at x = {}, y = {} ({})\n", grid, s.max_runup_m, s.runup_x, s.runup_y,
                         s.runup_what);
    else
      log << grid << "max runup: " << s.runup_what << "\n";
    log << fmt::format("{}water volume {:.10g} at start, {:.10g} at end (relative change {:.3e})\n", grid,
                       s.volume_start, s.volume_end, relative_change(s.volume_start, s.volume_end));
  }
  log << "finished " << local_time_text() << "\n";
}

// The stability diagnostics ([run] check_every_steps): a Courant number above 1 is a warning at once (stderr and the
// log), an unsound node stops the run as a blow-up found at a frame does.
std::unique_ptr<StateMonitor> attach_monitor(const RunInputs& in, NestTree& tree, NativeSink& sink, std::ostream& log) {
  auto warn = [&log](const std::string& message) {
    if (ranks::is_root()) fmt::print(stderr, "scarp: warning: {}\n", message);
    log << "warning: " << message << "\n";
  };
  auto fail = [&in, &tree, &sink](int g, long long node, const char* what, double t) {
    if (sink.blow_up.empty()) sink.blow_up = unsound_message(in, g, tree.solver(g), node, what, t);
  };
  auto monitor = std::make_unique<StateMonitor>(tree, in.c.check_every_steps, warn, fail);
  tree.add_sink(monitor.get());
  return monitor;
}

// Each grid's peak Courant number of the monitor's samples, with where and when, into the summary.
void record_peak_courant(const StateMonitor& monitor, NestTree& tree, RunSummary& summary) {
  for (int g = 0; g < tree.size(); ++g) {
    const StateMonitor::Peak& p = monitor.peak(g);
    GridSummary& s = summary.grids[static_cast<size_t>(g)];
    if (p.courant.i < 0) continue;  // never sampled wet
    s.peak_courant = p.courant.value;
    s.peak_courant_t = p.t;
    s.peak_courant_i = p.courant.i + 1;
    s.peak_courant_j = p.courant.j + 1;
    s.peak_courant_x = tree.grid(g).x[static_cast<size_t>(p.courant.i)];
    s.peak_courant_y = tree.grid(g).y[static_cast<size_t>(p.courant.j)];
  }
}

// --dump-dir: the passes of every grid, in DIR itself for a run of one grid, else in DIR/<grid name>.
std::vector<std::unique_ptr<PassDumper>> attach_dumpers(const RunOptions& opt, NestTree& tree) {
  std::vector<std::unique_ptr<PassDumper>> dumpers;
  if (opt.dump_dir.empty()) return dumpers;
  for (int g = 0; g < tree.size(); ++g) {
    const std::string dir = tree.size() > 1 ? opt.dump_dir + "/" + tree.name(g) : opt.dump_dir;
    dumpers.push_back(attach_pass_dumper(tree.solver(g).backend(), dir, opt.dump_steps, tree.grid(g).nx,
                                         tree.grid(g).ny));
  }
  return dumpers;
}

// ---- Checkpoints and resume (checkpoint.hpp) --------------------------------------------------------------

// Writes the checkpoint of the run so far. The outputs and the log go to storage first: the records the checkpoint
// counts are then in them, whatever happens next. An MPI run: every rank calls it; the outputs are synced together,
// rank 0 copies the frames and gauges files and measures the log, every rank writes its blocks of the state.
void save_checkpoint(const RunInputs& in, NestTree& tree, NativeSink& sink, OutputFiles& files, std::ofstream& log,
                     const std::string& log_path, double loop_seconds) {
  sink.sync(true);
  Checkpoint c;
  collective([&] {
    if (!ranks::is_root()) return;
    log.flush();
    files.sync_to_storage();
    // copies of the frames and gauges files as synced now: the open files may not survive a kill (HDF5)
    for (const GridInputs& g : in.grids)
      for (const std::string& name : {frames_file(g.spec->name), gauges_file(g.spec->name)}) {
        const std::string part = (fs::path(in.directory) / name).string() + ".part";
        if (fs::exists(part)) take_snapshot(part, in.directory, name);
      }
    sync_directory_to_storage(in.directory);
    c.log_bytes = static_cast<long>(fs::file_size(log_path));
  });
  c.scarp_version = SCARP_VERSION;
  c.precision = precision_name();
  c.case_path = fs::absolute(in.c.path).string();
  c.case_hash = in.case_hash;
  c.inputs = in.inputs;
  c.loop_seconds = loop_seconds;
  capture_tree(tree, c);
  for (int g = 0; g < tree.size(); ++g) c.grids[static_cast<size_t>(g)].outputs = sink.progress(g);
  write_checkpoint(in.directory, c);
  files.keep_on_failure();  // from now on the run can be resumed: a failure keeps its files
}

// The checkpoint and the output copies taken with it.
void remove_checkpoint(const RunInputs& in) {
  std::error_code ec;
  fs::remove(checkpoint_path(in.directory), ec);
  fs::remove(checkpoint_path(in.directory) + ".tmp", ec);
  for (const GridInputs& g : in.grids)
    for (const std::string& name : {frames_file(g.spec->name), gauges_file(g.spec->name)}) {
      fs::remove(snapshot_path(in.directory, name), ec);
      fs::remove(snapshot_path(in.directory, name) + ".tmp", ec);
    }
}

// A new run in a directory: an earlier run's checkpoint and set-aside files (a resume that failed) would be taken
// for this run's by a later --resume.
void remove_earlier_run(const RunInputs& in) {
  remove_checkpoint(in);
  std::error_code ec;
  for (const GridInputs& g : in.grids)
    for (const std::string& name : {frames_file(g.spec->name), gauges_file(g.spec->name)})
      fs::remove((fs::path(in.directory) / name).string() + ".resume", ec);
}

// Checks the checkpoint against the case (its file's bytes, its other input files' bytes; grid names, shapes and
// depths) and restores the tree.
void restore_run(const RunInputs& in, const Checkpoint& ck, NestTree& tree) {
  if (ck.case_hash != in.case_hash)
    throw Error(fmt::format("{}: differs from the case file {} was written for ({}): resume with that case, unchanged",
                            in.c.path, ck.path, ck.case_path));
  require_same_inputs(ck, in.inputs);
  restore_tree(ck, tree);
}

// The frames and gauges files a resumed run copies its first records from, renamed to <name>.resume (its new files
// are written as <name>.part). Every one is found before any is renamed.
// An MPI run: rank 0 finds and renames them, and every rank gets the paths (the frames are copied by every rank).
std::vector<EarlierOutputs> set_aside_outputs(const RunInputs& in) {
  std::vector<EarlierOutputs> earlier(in.grids.size());
  collective([&] {
    if (!ranks::is_root()) return;
    for (size_t g = 0; g < in.grids.size(); ++g) {
      const std::string& name = in.grids[g].spec->name;
      earlier[g].frames = earlier_output(in.directory, frames_file(name));
      if (!in.grids[g].gauges.empty()) earlier[g].gauges = earlier_output(in.directory, gauges_file(name));
    }
    for (size_t g = 0; g < in.grids.size(); ++g) {
      const std::string& name = in.grids[g].spec->name;
      earlier[g].frames = set_aside(earlier[g].frames, in.directory, frames_file(name));
      if (!earlier[g].gauges.empty()) earlier[g].gauges = set_aside(earlier[g].gauges, in.directory, gauges_file(name));
    }
  });
  for (EarlierOutputs& e : earlier) {
    ranks::broadcast(e.frames);
    ranks::broadcast(e.gauges);
  }
  return earlier;
}

// --resume OUTDIR: the checkpoint, with the options it sets (the case it names unless one is given; OUTDIR).
std::optional<Checkpoint> read_resume(RunOptions& options) {
  if (options.resume_dir.empty()) return std::nullopt;
  Checkpoint c = read_checkpoint(options.resume_dir);
  if (options.case_path.empty()) options.case_path = c.case_path;
  options.out_dir = options.resume_dir;
  return c;
}

// A resumed run's outputs: the records before the checkpoint copied from the files set aside, synced to storage
// before those are removed (a kill in between finds them again).
// An MPI run: every rank copies its part of the frames, rank 0 the gauges and the removals.
void continue_outputs(const Checkpoint& c, const std::vector<EarlierOutputs>& earlier, NativeSink& sink,
                      OutputFiles& files) {
  collective([&] { sink.resume(c, earlier); });
  sink.sync(true);
  collective([&] {
    if (!ranks::is_root()) return;
    files.sync_to_storage();
    for (const EarlierOutputs& e : earlier)
      for (const std::string& path : {e.frames, e.gauges})  // the checkpoint's copies stay until the next one
        if (!path.empty() && !is_snapshot(path)) fs::remove(path);
  });
}

// The log: a new one, or for a resumed run the earlier log cut back to its length at the checkpoint (what followed
// it is written again).
std::ofstream open_log(const std::string& directory, const std::string& log_path, const Checkpoint* resume) {
  if (!resume) return std::ofstream(log_path);
  const std::string stopped = (fs::path(directory) / "log.txt").string();  // a run stopped by a signal
  std::error_code ec;
  if (!fs::exists(log_path, ec) && fs::exists(stopped, ec)) fs::rename(stopped, log_path, ec);
  const auto bytes = static_cast<std::uintmax_t>(resume->log_bytes);
  if (fs::exists(log_path, ec) && fs::file_size(log_path, ec) > bytes) fs::resize_file(log_path, bytes, ec);
  return std::ofstream(log_path, std::ios::app);
}

// The hash a checkpoint keeps of the case (a resume must find it unchanged): the case file's bytes, or the table
// an in-process caller gave instead, with the overrides merged over either.
std::string case_hash(const RunOptions& opt, const std::string& path) {
  if (!opt.case_table && !opt.overrides) return case_file_hash(path);
  std::ostringstream text;
  if (opt.case_table)
    text << *opt.case_table;
  else
    text << case_file_hash(path);
  if (opt.overrides) text << '\n' << *opt.overrides;
  const std::string s = text.str();
  return bytes_hash(s.data(), s.size());
}

// The files the case reads besides itself, each once, in the case's order: the grids' files, the initial fields,
// the boundary series, the subfaults file. Absolute: a resume reads the case by its absolute path.
std::vector<std::string> case_input_files(const Case& c) {
  std::vector<std::string> files;
  auto add = [&](const std::string& given) {
    if (given.empty()) return;
    const std::string path = fs::absolute(given).lexically_normal().string();
    if (std::find(files.begin(), files.end(), path) == files.end()) files.push_back(path);
  };
  for (const GridSpec& g : c.grids) add(g.file);
  for (const auto* f : {&c.surface_deformation, &c.bottom_deformation, &c.u_velocity, &c.v_velocity})
    if (*f) add((*f)->file);
  for (const std::string& f : c.boundary_files) add(f);
  add(c.subfaults_file);
  return files;
}

// Their hashes (a checkpoint records them, a resume compares them). An MPI run: rank 0 reads the files, every rank
// gets the hashes.
std::vector<InputFile> hash_inputs(const Case& c) {
  std::vector<InputFile> inputs;
  for (const std::string& path : case_input_files(c)) inputs.push_back({path, ""});
  collective([&] {
    if (ranks::is_root())
      for (InputFile& f : inputs) f.hash = file_hash(f.path);
  });
  for (InputFile& f : inputs) ranks::broadcast(f.hash);
  return inputs;
}

}  // namespace

RunSummary run_case(const RunOptions& opt) {
  RunOptions options = opt;
  // An MPI run (docs/mpi.md): every rank reads and checks the inputs; an error of any rank ends every rank with its
  // message. Rank 0 writes the outputs and shows the progress.
  const bool mpi = ranks::size() > 1;
  if (mpi && !ranks::is_root()) options.quiet = true;
  std::optional<Checkpoint> resume;
  std::unique_ptr<RunInputs> inputs;  // made in place: RunInputs holds pointers into itself (not movable)
  std::unique_ptr<NestTree> tree;
  std::optional<OutputFiles> output_files;
  collective([&] {
    resume = read_resume(options);
    inputs.reset(new RunInputs(read_inputs(options)));  // every check of the inputs, before any output exists
    RunInputs& in = *inputs;
    in.case_hash = case_hash(options, in.c.path);
    if (mpi && !options.dump_dir.empty())
      throw Error("--dump-dir is not available in MPI runs (run the case on one process to trace its passes)");
    if (resume || CheckpointCadence(in.c).enabled()) in.inputs = hash_inputs(in.c);
    tree = make_tree(in, options);
    if (resume) restore_run(in, *resume, *tree);  // checked before any output changes
    output_files.emplace(in.directory, ranks::is_root());
  });
  RunInputs& in = *inputs;
  const Case& c = in.c;
  const auto dumpers = attach_dumpers(options, *tree);

  RunSummary summary;
  summary.case_path = c.path;
  summary.title = c.title;
  summary.directory = in.directory;
  summary.reference_runup_m = c.reference_max_runup_m.value_or(0.0);
  summary.reference_description = c.reference_description;
  summary.resumed_at_step = tree->steps(0);

  // Outputs: under temporary names, renamed at the end (also after Ctrl-C); removed if anything fails before a
  // checkpoint exists.
  InterruptGuard interrupt;
  OutputFiles& files = *output_files;
  std::vector<EarlierOutputs> earlier;
  if (resume) {
    files.keep_on_failure();
    earlier = set_aside_outputs(in);
  } else if (ranks::is_root()) {
    remove_earlier_run(in);
  }
  const std::string log_path = files.add("log.txt");
  // An MPI run: rank 0 writes the log.
  std::ofstream log = ranks::is_root() ? open_log(in.directory, log_path, resume ? &*resume : nullptr)
                                       : std::ofstream("/dev/null");
  if (!log) throw Error(log_path + ": cannot create the log");
  if (resume)
    log << fmt::format("resumed at step {} (t = {} s) from {}, {}\n", tree->steps(0), tree->time(0),
                       checkpoint_path(in.directory), local_time_text());
  else
    log_inputs(log, in, *tree);
  std::string blow_up;
  {
    NativeSink sink(in, *tree, files, log);
    tree->add_sink(&sink);
    const std::unique_ptr<StateMonitor> monitor = attach_monitor(in, *tree, sink, log);
    if (resume) continue_outputs(*resume, earlier, sink, files);
    PhaseProfile profile;  // --profile: every grid's passes, the feeds and the outputs
    if (options.profile)
      for (int g = 0; g < tree->size(); ++g) tree->solver(g).backend().set_pass_timer(&profile.passes);
    const double before = resume ? resume->loop_seconds : 0;  // wall time in the loop before the checkpoint
    std::function<void(double)> checkpoint;
    if (CheckpointCadence(c).enabled())
      checkpoint = [&](double s) { save_checkpoint(in, *tree, sink, files, log, log_path, before + s); };
    const double wall = run_loop(in, options, *tree, sink, summary, checkpoint);
    if (summary.interrupted && checkpoint) checkpoint(wall);  // a run stopped by a signal goes on from here
    if (options.profile) {
      profile.nesting = tree->feed_seconds();
      profile.io = sink.io_seconds;
      const std::string table = profile.table(wall);
      log << "profile (passes run one at a time over each grid while profiling):\n" << table;
      if (!options.quiet) fmt::print("profile of the time loop (passes run one at a time over each grid):\n{}", table);
    }
    summarize(in, *tree, sink, before + wall, summary);
    record_peak_courant(*monitor, *tree, summary);
    blow_up = sink.blow_up;
    log_end(log, summary, blow_up);
    log_exchanges(log, *tree);
    sink.close();
  }
  log.close();
  if (!log) throw Error(log_path + ": cannot write the log");
  files.commit();
  if (!summary.interrupted && ranks::is_root()) remove_checkpoint(in);  // the run ended: nothing to resume
  if (!blow_up.empty()) throw Error(blow_up);  // after the commit: the outputs up to it stay readable
  summary.outputs = files.names();
  return summary;
}

void print_summary(const RunSummary& s) {
  fmt::print("scarp run {}{}\n", s.case_path, s.title.empty() ? "" : ": " + s.title);
  const bool nest = s.grids.size() > 1;
  for (const GridSummary& g : s.grids) {
    fmt::print("  grid '{}'{}: {} x {} nodes ({}), dt = {} s; ", g.name, g.parent.empty() ? "" : " in '" + g.parent + "'",
               g.nx, g.ny, g.spherical ? "spherical" : "Cartesian", g.dt);
    if (!g.started) {
      fmt::print("not started (the wave did not reach it)\n");
      continue;
    }
    fmt::print("{} steps to t = {:.6g} s{}\n", g.steps, g.t_end,
               s.interrupted && !nest ? " (interrupted: the outputs hold the run so far)" : "");
    if (nest) fmt::print("    {:.2f} s in its steps, {:.3g} node-steps/s\n", g.step_seconds, g.node_steps_per_second);
    const char* unit = g.spherical ? "deg" : "m";
    fmt::print("{}{}\n", nest ? "    " : "  ", peak_courant_text(g));
    if (g.runup_found)
      fmt::print("{}max runup {:.4f} m at x = {:.6g} {}, y = {:.6g} {} ({})\n", nest ? "    " : "  ", g.max_runup_m,
                 g.runup_x, unit, g.runup_y, unit, g.runup_what);
    else
      fmt::print("{}max runup: {}\n", nest ? "    " : "  ", g.runup_what);
    const bool one_line = g.nx == 1 || g.ny == 1;
    fmt::print("{}mass balance: water volume {:.8g} at the start, {:.8g} at the end {} (relative change {:.2e})\n",
               nest ? "    " : "  ", g.volume_start, g.volume_end, one_line ? "(m2 per metre of width)" : "(m3)",
               relative_change(g.volume_start, g.volume_end));
  }
  if (nest)
    fmt::print("  {} root steps to t = {:.6g} s{}\n", s.steps, s.t_end,
               s.interrupted ? " (interrupted: the outputs hold the run so far)" : "");
  if (s.resumed_at_step > 0) fmt::print("  resumed at root step {} from the checkpoint in {}/\n", s.resumed_at_step, s.directory);
  fmt::print("  wall time {:.2f} s in the time loop, {:.3g} node-steps/s{}\n", s.wall_seconds, s.node_steps_per_second,
             nest ? " (all grids)" : "");
  if (s.reference_runup_m != 0)
    fmt::print("  reference {:.4f} m ({}): error {:+.1f}%{}\n", s.reference_runup_m,
               s.reference_description.empty() ? "[reference] max_runup_m" : s.reference_description,
               100 * (s.max_runup_m - s.reference_runup_m) / s.reference_runup_m,
               nest ? " (of the highest runup of all grids)" : "");
  fmt::print("  outputs in {}/: {}\n", s.directory, fmt::join(s.outputs, ", "));
}

}  // namespace scarp::native
