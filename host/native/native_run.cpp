// native_run.cpp — the program flow of `scarp run`: the start-up of numerics.md §6.1 from a TOML case, the time
// loop of §6.2 with CF outputs on their cadences, the mass balance and the summary.
#include "native_run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "../../kernels/portable.h"
#include "../case_setup.hpp"
#include "../progress.hpp"
#include "../solver.hpp"
#include "case_file.hpp"
#include "cf_inputs.hpp"
#include "cf_outputs.hpp"
#include "interrupt.hpp"
#include "output_files.hpp"

namespace scarp::native {

namespace {

namespace fs = std::filesystem;

// The boundary input of [boundary]: west/east for a grid with an x-sweep, south/north with a y-sweep.
std::optional<BoundaryInput> read_boundary(const Case& c, const Grid& grid) {
  if (!c.has_boundary) return std::nullopt;
  const bool sweeps[4] = {grid.nx > 2, grid.nx > 2, grid.ny > 2, grid.ny > 2};
  for (size_t s = 0; s < 4; ++s) {
    const std::string key = std::string("boundary.") + kBoundarySides[s];
    const std::string& file = c.boundary_files[s];
    if (sweeps[s] && file.empty())
      throw CaseError(fmt::format("{}: '{}' is missing: a grid of {} x {} nodes is forced on its {} sides", c.path, key,
                                  grid.nx, grid.ny, grid.nx > 2 && grid.ny > 2 ? "four" : "two open"));
    if (!sweeps[s] && !file.empty())
      throw CaseError(fmt::format("{} is given, but the grid ({} x {} nodes) has no sweep across that side",
                                  c.where(key), grid.nx, grid.ny));
    if (sweeps[s] && !fs::is_regular_file(file))
      throw CaseError(fmt::format("{} {}: cannot find the file", c.where(key), file));
  }
  try {
    return std::optional<BoundaryInput>(std::in_place, c.boundary_files, grid, c.still_sea_threshold_m,
                                        "the [boundary] files");
  } catch (const Error& e) {
    throw CaseError(c.where("boundary") + " " + e.what());
  }
}

// The gauges of [[gauge]] at their nodes: the nearest node to (x, y), or the node (i, j).
std::vector<GaugeNode> place_gauges(const Case& c, const Grid& grid) {
  auto nearest = [&](const std::string& key, const std::vector<double>& axis, double v, const char* name) {
    const double span = axis.back() - axis.front();
    if (v < axis.front() - 1e-9 * span || v > axis.back() + 1e-9 * span)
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
  return nodes;
}

// Everything a run reads, checked before any output exists.
struct RunInputs {
  Case c;
  Grid grid;                               // walls applied, and the bottom deformation
  GridReport grid_report;
  std::optional<BoundaryInput> boundary;
  const FieldSource* eta_spec = nullptr;   // surface or bottom deformation (in c)
  std::optional<InitialSource> eta, u, v;  // the initial fields on their lattices
  double t0 = 0;                           // model time at the start, s
  State initial;                           // the initial state (§4.2)
  CourantNumber courant;                   // the largest at the start
  std::vector<GaugeNode> gauges;
  std::vector<std::string> frame_variables;
  std::string directory;                   // output directory
};

RunInputs read_inputs(const RunOptions& opt) {
  RunInputs in;
  in.c = read_case(opt.case_path);
  const Case& c = in.c;
  const GridSpec& spec = c.grids.front();
  in.grid = read_grid_file(spec, c, in.grid_report);
  if (spec.walls_at_depth_m) apply_walls(in.grid, *spec.walls_at_depth_m);  // §3.3, before the initial conditions
  in.boundary = read_boundary(c, in.grid);
  const std::optional<double> t_start =
      in.boundary ? std::optional<double>(in.boundary->start_time()) : std::nullopt;
  in.eta_spec = c.surface_deformation ? &*c.surface_deformation : c.bottom_deformation ? &*c.bottom_deformation : nullptr;
  if (in.eta_spec) in.eta = read_initial_source(*in.eta_spec, c, t_start, in.grid.spherical);
  if (c.u_velocity) in.u = read_initial_source(*c.u_velocity, c, t_start, in.grid.spherical);
  if (c.v_velocity) in.v = read_initial_source(*c.v_velocity, c, t_start, in.grid.spherical);
  // Start time (§6.1 step 7): the boundary start, else the first record of the primary field (eta, u, v).
  const InitialSource* primary = in.eta ? &*in.eta : in.u ? &*in.u : in.v ? &*in.v : nullptr;
  if (in.boundary)
    in.t0 = in.boundary->start_time();
  else if (primary && !primary->times.empty())
    in.t0 = primary->times.front();

  InitialFields fields;
  if (in.eta) fields.eta = {&in.eta->lattice, &in.eta->values};
  if (in.u) fields.u = {&in.u->lattice, &in.u->values};
  if (in.v) fields.v = {&in.v->lattice, &in.v->values};
  fields.bottom_deformation = c.bottom_deformation.has_value();
  in.initial = initial_state(in.grid, fields, c.min_flow_depth_m);  // §4.2 (may change grid.dep)

  const SweepGeometry geometry = make_geometry(in.grid, spec.time_step_s, c.min_flow_depth_m, c.manning_n_squared);
  in.courant = max_courant_number(in.grid, geometry, in.initial, std::sqrt(SCARP_G * c.min_flow_depth_m));
  require_courant_at_most_one(in.courant, in.grid, spec.time_step_s, c.where(spec.key + ".time_step_s"));
  in.gauges = place_gauges(c, in.grid);

  if (c.output.frame_variables) {
    in.frame_variables = *c.output.frame_variables;
  } else {
    in.frame_variables.push_back("eta");
    if (in.grid.nx > 2) in.frame_variables.push_back("u");
    if (in.grid.ny > 2) in.frame_variables.push_back("v");
  }
  in.directory = !opt.out_dir.empty()            ? opt.out_dir
                 : !c.output.directory.empty() ? c.output.directory
                                               : fs::path(c.path).stem().string() + "-output";
  return in;
}

// The log's account of the inputs: what was read, how, and what the run will do.
void log_inputs(std::ostream& log, const RunInputs& in, Solver& solver) {
  const Case& c = in.c;
  const GridSpec& spec = c.grids.front();
  const Grid& grid = in.grid;
  const GridReport& r = in.grid_report;
  log << "scarp " << SCARP_VERSION << " (native mode), started " << local_time_text() << "\n";
  log << "case " << c.path << (c.title.empty() ? "" : ": " + c.title) << "\n";
  log << fmt::format("backend {}, threads {}\n", solver.backend().name(), omp_get_max_threads());
  log << fmt::format("grid '{}': {} ({} x {} nodes, {}; coordinates from {}); depth '{}' (found by {}{}), x '{}', "
                     "y '{}'\n",
                     spec.name, grid.path, grid.nx, grid.ny, grid.spherical ? "spherical" : "Cartesian",
                     r.coordinates_from, r.depth_variable, r.depth_found_by,
                     r.depth_is_elevation ? ", an elevation: negated" : "", r.x_variable, r.y_variable);
  const auto [s1lo, s1hi] = value_range(solver.geometry().s1);
  const auto [s2lo, s2hi] = value_range(solver.geometry().s2);
  const auto [dlo, dhi] = value_range(grid.dep);
  log << fmt::format("x spacing {:.8g} .. {:.8g} m, y spacing {:.8g} .. {:.8g} m, depth {:.8g} .. {:.8g} m{}\n", s1lo,
                     s1hi, s2lo, s2hi, dlo, dhi,
                     spec.walls_at_depth_m ? fmt::format(" (walls at depth <= {} m)", *spec.walls_at_depth_m) : "");
  log << fmt::format("dt {} s, {} steps, h_min {} m, manning_n_squared {}, still-sea threshold {} m\n",
                     spec.time_step_s, c.steps, c.min_flow_depth_m, c.manning_n_squared, c.still_sea_threshold_m);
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
  if (in.boundary) {
    for (const auto& f : in.boundary->files()) log << "boundary input " << f << "\n";
    log << fmt::format("boundary threshold reached at record {} of {}: the run starts at t = {} s\n",
                       in.boundary->start_record() + 1, in.boundary->records(), in.boundary->start_time());
  }
  log << fmt::format("start at t = {} s ({} + {} s); largest Courant number {:.4g}\n", in.t0, c.event_start, in.t0,
                     in.courant.value);
  for (const auto& g : in.gauges)
    log << fmt::format("gauge '{}' at node ({}, {}): x = {}, y = {}, depth {} m\n", g.name, g.i + 1, g.j + 1,
                       grid.x[static_cast<size_t>(g.i)], grid.y[static_cast<size_t>(g.j)], grid.dep[grid.at(g.i, g.j)]);
  log << fmt::format("frames every {} steps ({}), maxima every {} steps, gauges every {} steps, arrival threshold {} m "
                     "checked every {} steps\n",
                     c.output.frames_every_steps, fmt::join(in.frame_variables, ", "), c.output.maxima_every_steps,
                     c.output.gauges_every_steps, c.output.arrival_threshold_m, c.output.arrival_every_steps);
}

// The maximum runup: the highest max elevation on flooded land (depth <= 0), else on any node ever wet.
void find_runup(const Grid& grid, const State& s, double celmin, RunSummary& summary) {
  double best = -INFINITY;
  for (int pass = 0; pass < 2 && !summary.land_flooded; ++pass) {  // land first, then any wet node
    for (size_t k = 0; k < grid.size(); ++k) {
      if (!(s.hmax[k] > celmin) || (pass == 0 && s.dep[k] > 0)) continue;
      const double e = (s.hmax[k] * s.hmax[k]) / SCARP_G - s.dep[k];
      if (e > best) {
        best = e;
        summary.max_runup_m = e;
        summary.runup_x = grid.x[k % static_cast<size_t>(grid.nx)];
        summary.runup_y = grid.y[k / static_cast<size_t>(grid.nx)];
        summary.land_flooded = pass == 0;
      }
    }
  }
}

double relative_change(double from, double to) { return from > 0 ? (to - from) / from : 0.0; }

// The first node where the state is not finite, as an error message; "" if all is finite.
std::string non_finite(const RunInputs& in, const State& s, double t) {
  const Grid& g = in.grid;
  for (size_t k = 0; k < g.size(); ++k)
    if (!std::isfinite(s.cel[k]) || !std::isfinite(s.xvel[k]) || !std::isfinite(s.yvel[k]))
      return fmt::format("{}: the solution is not finite at t = {} s at node ({}, {}) (x = {}, y = {}, depth {} m): the "
                         "run stopped there, with its outputs so far in {}; a smaller '{}.time_step_s' or a larger "
                         "'physics.min_flow_depth_m', or less friction, may help",
                         in.c.path, t, k % g.x.size() + 1, k / g.x.size() + 1, g.x[k % g.x.size()],
                         g.y[k / g.x.size()], g.dep[k], in.directory, in.c.grids.front().key);
  return "";
}

}  // namespace

RunSummary run_case(const RunOptions& opt) {
  RunInputs in = read_inputs(opt);  // every check of the inputs, before any output exists
  const Case& c = in.c;
  const GridSpec& spec = c.grids.front();
  const Grid& grid = in.grid;
  Solver solver(grid, spec.time_step_s, c.min_flow_depth_m, c.manning_n_squared, opt.backend, opt.backend_options);
  const double celmin = solver.celmin();
  solver.set_state(in.initial);

  RunSummary summary;
  summary.case_path = c.path;
  summary.title = c.title;
  summary.grid_name = spec.name;
  summary.nx = grid.nx;
  summary.ny = grid.ny;
  summary.spherical = grid.spherical;
  summary.dt = spec.time_step_s;
  summary.directory = in.directory;
  summary.reference_runup_m = c.reference_max_runup_m.value_or(0.0);
  summary.reference_description = c.reference_description;

  // Outputs: under temporary names, renamed at the end (also after Ctrl-C); removed if anything fails.
  InterruptGuard interrupt;
  OutputFiles files(in.directory);
  std::string blow_up;  // set when the solution stops being finite (checked at each frame)
  CfContext cf;
  cf.event_start = c.event_start;
  cf.title = c.title;
  cf.case_file = c.path;
  cf.history = local_time_text() + ": scarp run " + c.path;
  cf.deflate_level = c.output.deflate_level;
  const std::string log_path = files.add("log.txt");
  std::ofstream log(log_path);
  if (!log) throw Error(log_path + ": cannot create the log");
  log_inputs(log, in, solver);
  {
    FramesWriter frames(files.add(spec.name + "_frames.nc"), grid, in.frame_variables, c.output.subsample_x,
                        c.output.subsample_y, cf);
    MaximaWriter maxima(files.add(spec.name + "_maxima.nc"), grid, c.output.arrival_threshold_m, cf);
    std::unique_ptr<GaugesWriter> gauges;
    if (!in.gauges.empty())
      gauges = std::make_unique<GaugesWriter>(files.add(spec.name + "_gauges.nc"), grid, in.gauges, cf);
    ArrivalTracker arrival(grid.size(), c.output.arrival_threshold_m);

    const double volume_start = water_volume(grid, solver.state(), celmin);
    auto write_frame = [&](double t) {  // a frame, its mass balance in the file and the log, a finiteness check
      const State& now = solver.state();
      blow_up = non_finite(in, now, t);
      const double volume = water_volume(grid, now, celmin);
      frames.write(t, now, celmin, volume);
      log << fmt::format("frame {} at t = {} s: water volume {:.10g} (relative change since the start {:.3e})\n",
                         frames.records(), t, volume, relative_change(volume_start, volume));
    };
    // Files are synced (readable even if the program is killed) after each maxima rewrite and at most every 5 s
    // otherwise: an HDF5 flush per record would cost more than the time step of a small grid.
    auto last_sync = std::chrono::steady_clock::now();
    auto sync = [&](bool now) {
      const auto clock = std::chrono::steady_clock::now();
      if (!now && clock - last_sync < std::chrono::seconds(5)) return;
      last_sync = clock;
      frames.sync();
      maxima.sync();
      if (gauges) gauges->sync();
    };

    write_frame(in.t0);
    if (gauges) gauges->write(in.t0, solver.state(), celmin);
    arrival.update(in.t0, solver.state(), celmin);
    TimeStepper stepper(solver, in.boundary ? &*in.boundary : nullptr,
                        c.stop_when_input_ends, spec.time_step_s, in.t0);
    Progress progress(opt.quiet, c.steps, in.t0, spec.time_step_s);
    const auto loop_start = std::chrono::steady_clock::now();
    for (long istep = 1; istep <= c.steps && blow_up.empty(); ++istep) {
      if (InterruptGuard::requested()) {
        summary.interrupted = true;
        break;
      }
      const TimeStepper::Step step = stepper.advance();  // t + dt, forcing, x- and y-sweeps, max wave (§6.2)
      const double t = stepper.time();
      if (step.forcing_ended) log << fmt::format("boundary input ended at step {} (t = {} s)\n", istep, t);
      if (step.stopped) break;
      if (istep % c.output.arrival_every_steps == 0) arrival.update(t, solver.state(), celmin);
      if (istep % c.output.frames_every_steps == 0) write_frame(t);
      if (gauges && istep % c.output.gauges_every_steps == 0) gauges->write(t, solver.state(), celmin);
      if (istep % c.output.maxima_every_steps == 0) maxima.write(solver.state(), celmin, arrival);
      sync(istep % c.output.maxima_every_steps == 0);
      progress.update(istep, t, static_cast<double>(grid.size()));
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
    progress.finish();
    maxima.write(solver.state(), celmin, arrival);

    summary.steps = solver.steps();
    summary.t_end = stepper.time();
    summary.wall_seconds = wall;
    summary.node_steps_per_second = wall > 0 ? static_cast<double>(grid.size()) * summary.steps / wall : 0;
    summary.volume_start = volume_start;
    summary.volume_end = water_volume(grid, solver.state(), celmin);
    summary.frames = frames.records();
    find_runup(grid, solver.state(), celmin, summary);
    if (!blow_up.empty()) log << "error: " << blow_up << "\n";
    if (summary.interrupted)
      log << fmt::format("interrupted (SIGINT) at t = {} s after {} steps\n", summary.t_end, summary.steps);
    log << fmt::format("end at t = {} s after {} steps; {:.3f} s in the time loop, {:.4g} node-steps/s\n",
                       summary.t_end, summary.steps, wall, summary.node_steps_per_second);
    log << fmt::format("max runup {:.6g} m at x = {}, y = {}{}\n", summary.max_runup_m, summary.runup_x,
                       summary.runup_y, summary.land_flooded ? "" : " (no land was flooded: highest water level)");
    log << fmt::format("water volume {:.10g} at start, {:.10g} at end (relative change {:.3e})\n", volume_start,
                       summary.volume_end, relative_change(volume_start, summary.volume_end));
    log << "finished " << local_time_text() << "\n";
    frames.close();
    maxima.close();
    if (gauges) gauges->close();
  }
  log.close();
  if (!log) throw Error(log_path + ": cannot write the log");
  files.commit();
  if (!blow_up.empty()) throw Error(blow_up);  // after the commit: the outputs up to it stay readable
  summary.outputs = files.names();
  return summary;
}

void print_summary(const RunSummary& s) {
  fmt::print("scarp run {}{}\n", s.case_path, s.title.empty() ? "" : ": " + s.title);
  fmt::print("  grid '{}': {} x {} nodes ({}), dt = {} s; {} steps to t = {:.6g} s{}\n", s.grid_name, s.nx, s.ny,
             s.spherical ? "spherical" : "Cartesian", s.dt, s.steps, s.t_end,
             s.interrupted ? " (interrupted: the outputs hold the run so far)" : "");
  fmt::print("  wall time {:.2f} s in the time loop, {:.3g} node-steps/s\n", s.wall_seconds, s.node_steps_per_second);
  const char* unit = s.spherical ? "deg" : "m";
  fmt::print("  max runup {:.4f} m at x = {:.6g} {}, y = {:.6g} {}{}\n", s.max_runup_m, s.runup_x, unit, s.runup_y,
             unit, s.land_flooded ? " (highest water level on flooded land)" : " (no land was flooded: highest water level)");
  if (s.reference_runup_m != 0)
    fmt::print("  reference {:.4f} m ({}): error {:+.1f}%\n", s.reference_runup_m,
               s.reference_description.empty() ? "[reference] max_runup_m" : s.reference_description,
               100 * (s.max_runup_m - s.reference_runup_m) / s.reference_runup_m);
  const bool one_line = s.nx == 1 || s.ny == 1;
  fmt::print("  mass balance: water volume {:.8g} at the start, {:.8g} at the end {} (relative change {:.2e})\n",
             s.volume_start, s.volume_end, one_line ? "(m2 per metre of width)" : "(m3)",
             relative_change(s.volume_start, s.volume_end));
  fmt::print("  outputs in {}/: {}\n", s.directory, fmt::join(s.outputs, ", "));
}

}  // namespace scarp::native
