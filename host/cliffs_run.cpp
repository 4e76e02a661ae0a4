// cliffs_run.cpp — the Cliffs program flow (numerics.md §6) on a scarp backend.
#include "cliffs_run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "../kernels/portable.h"
#include "case_setup.hpp"
#include "cliffs_inputs.hpp"
#include "cliffs_outputs.hpp"
#include "cliffs_params.hpp"
#include "error.hpp"
#include "grid.hpp"
#include "pass_dump.hpp"
#include "profile.hpp"
#include "progress.hpp"
#include "solver.hpp"

namespace scarp {

CliffsRunSummary run_cliffs(const CliffsRunOptions& opt) {
  const auto& a = opt.args;
  if (a.size() < 5)
    throw Error("usage: scarp cliffs OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMFILE [notes...]");
  auto [outdir, casetitle] = split_at_last_slash(a[0]);
  if (casetitle.empty()) throw Error("argument 1 '" + a[0] + "': the case title after the last '/' is empty");
  const std::string srcdir = a[1], bprefix = a[2], aprefix = a[3];
  std::string notes;
  for (size_t k = 5; k < a.size(); ++k) notes += (k > 5 ? " " : "") + a[k];
  const std::string out = outdir + casetitle;
  if (bprefix == "0" && aprefix == "0") throw Error("no input of any kind (BPREFIX and APREFIX are both 0)");

  // Inputs first: every check that can fail does so before an output file exists.
  CliffsParams P = read_cliffs_params(a[4]);
  Grid grid = read_cliffs_grid(P.indir + P.master_grid, P.spherical());
  {
    NcFile grid_file(grid.path, NcFile::Mode::read);
    reject_fill_values_in_depth(grid, grid_file.var_name(2), declared_fill_values(grid_file, 2));
  }
  if (!P.children.empty() && (grid.nx < 3 || grid.ny < 3))
    throw Error(P.file + ": nested grids need a 2-D master grid (nesting in 1-D is not permitted)");
  for (auto [I, J] : P.gauges)
    if (I < 1 || I > grid.nx || J < 1 || J > grid.ny)
      throw Error(P.file + ": gauge (" + std::to_string(I) + ", " + std::to_string(J) + ") is outside the grid (1.." +
                  std::to_string(grid.nx) + ", 1.." + std::to_string(grid.ny) + ")");
  std::vector<ChildFeed> children;
  for (const auto& line : P.children) {
    std::vector<double> xc, yc;
    read_cliffs_lattice(P.indir + line, xc, yc);
    children.emplace_back(cliffs_child_name(line), xc, yc, grid, P.cuke, P.ground);
  }
  // Walls (§3.3): before the initial conditions.
  if (P.itopo == 0) apply_walls(grid, P.dwall);

  std::optional<BoundaryInput> bnd;
  if (bprefix != "0") bnd.emplace(srcdir + bprefix, P.master_stem(), grid, P.cuke);
  std::optional<InitialConditions> ic;
  if (aprefix != "0") {
    ic = read_initial_conditions(srcdir + aprefix,
                                 bnd ? std::optional<double>(bnd->start_time()) : std::nullopt);
    if (!ic && !bnd)
      throw Error(srcdir + aprefix + "_{h,u,v}.nc: no initial-condition file found and no boundary input");
  }
  double t = bnd ? bnd->start_time() : (ic ? ic->ts.front() : 0.0);

  // Initial state (§4.2).
  const State s = initial_state(grid, ic ? cliffs_initial_fields(*ic, P.quake == 1) : InitialFields{}, P.ground);

  Solver solver(grid, P.dt, P.ground, P.crough, opt.backend, opt.backend_options);
  std::unique_ptr<PassDumper> dumper;
  if (!opt.dump_dir.empty()) {
    const auto [first, last] = opt.dump_steps.empty() ? std::pair<long, long>{1, -1} : parse_dump_steps(opt.dump_steps);
    dumper = std::make_unique<PassDumper>(opt.dump_dir, grid.nx, grid.ny, first, last);
    solver.backend().set_pass_observer(dumper.get());
  }
  const double celmin = solver.celmin();
  require_courant_at_most_one(max_courant_number(grid, solver.geometry(), s, celmin), grid, P.dt,
                              P.file + ": 'time step'");
  solver.set_state(s);

  // Outputs. On any failure from here on, every file created is removed.
  std::vector<std::string> created;
  CliffsRunSummary summary;
  std::ofstream log(out + "_log.txt");
  if (!log) throw Error(out + "_log.txt: cannot create the log (does the directory '" + outdir + "' exist?)");
  std::printf("*%s_log.txt*\n", out.c_str());
  created.push_back(out + "_log.txt");
  try {
    log << "scarp " << SCARP_VERSION << " (Cliffs mode), started " << local_time_text() << "\n" << notes << "\n";
    log << "backend " << solver.backend().name() << ", threads " << omp_get_max_threads() << "\n";
    log << fmt::format("parameters {}: {} grid {}, {} nested; cuke {} ground {} crough {} itopo {} dwall {} dt {} "
                       "steps {} quake {} freeze-flag {} seaout {} lonsub {} latsub {} bndout {} maxout {} gauges {}\n",
                       P.file, P.spherical() ? "spherical" : "Cartesian", P.master_grid, P.children.size(), P.cuke,
                       P.ground, P.crough, P.itopo, P.dwall, P.dt, P.steps_total, P.quake, P.freeze_flag, P.seaout,
                       P.lonsub, P.latsub, P.bndout, P.maxout, P.gauges.size());
    log << fmt::format("grid {} x {}\n", grid.nx, grid.ny);
    auto [s1lo, s1hi] = value_range(solver.geometry().s1);
    auto [s2lo, s2hi] = value_range(solver.geometry().s2);
    log << fmt::format("x spacing {:.8g} .. {:.8g} m, y spacing {:.8g} .. {:.8g} m\n", s1lo, s1hi, s2lo, s2hi);
    if (bnd) {
      for (auto& f : bnd->files()) log << "boundary input " << f << "\n";
      log << fmt::format("boundary threshold exceeded at record {} of {}, t0 = {}\n", bnd->start_record() + 1,
                         bnd->records(), bnd->start_time());
    }
    if (aprefix != "0") {
      for (const char* c : {"_h.nc", "_u.nc", "_v.nc"}) {
        std::string p = srcdir + aprefix + c;
        bool found = ic && ((ic->h && ic->h->path == p) || (ic->u && ic->u->path == p) || (ic->v && ic->v->path == p));
        log << "initial condition " << p << (found ? "" : " not found") << "\n";
      }
      if (ic) {
        log << fmt::format("IC record {} at time {} applied at {}\n", ic->record + 1, ic->ts[static_cast<size_t>(ic->record)], t);
        log << fmt::format("Max initial u/v/q {:.16E} {} {:.16E}\n", ic->max_u, ic->max_v, ic->max_h);
        log << fmt::format("Min initial u/v/q {:.16E} {} {:.16E}\n", ic->min_u, ic->min_v, ic->min_h);
      }
    }

    std::vector<std::unique_ptr<FeedWriter>> feeds;
    for (auto& c : children) {
      feeds.push_back(std::make_unique<FeedWriter>(out, c));
      for (auto& f : feeds.back()->files()) created.push_back(f);
    }
    MaxwaveWriter maxwave(out, grid);
    created.push_back(maxwave.file());
    std::unique_ptr<ScreenshotWriter> shots;
    if (P.seaout <= P.steps_total) {
      shots = std::make_unique<ScreenshotWriter>(out, grid, P.lonsub, P.latsub);
      for (auto& f : shots->files()) created.push_back(f);
      shots->write(t, solver.state(), celmin);
      log << fmt::format("screenshot {} at t = {} s, max elevation {:.8E}\n", shots->records(), t, shots->last_max_elevation());
    }
    std::unique_ptr<GaugeWriter> gauges;
    if (!P.gauges.empty()) {
      gauges = std::make_unique<GaugeWriter>(out, grid, P.gauges);
      created.push_back(gauges->file());
      gauges->write(t, solver.state(), celmin);
    }
    std::vector<double> fw, fe, fs, fn;  // child feed sides, reused
    auto feed_children = [&](double time) {
      for (size_t c = 0; c < children.size(); ++c) {
        bool was = children[c].arrived();
        if (!children[c].test_arrival(solver.state(), solver.state().dep)) continue;
        if (!was) log << fmt::format("reached child grid {} at t = {} s\n", c + 1, time);
        children[c].sides(solver.state(), solver.state().dep, fw, fe, fs, fn);
        feeds[c]->write(time, fw, fe, fs, fn);
      }
    };
    if (!children.empty()) feed_children(t);

    PhaseProfile profile;
    if (opt.profile) solver.backend().set_pass_timer(&profile.passes);
    TimeStepper stepper(solver, bnd ? &*bnd : nullptr, P.freeze_flag == 0, P.dt, t);
    summary.volume_start = water_volume(grid, solver.state(), celmin);
    Progress progress(opt.quiet, P.steps_total, t, P.dt);
    const auto t_begin = std::chrono::steady_clock::now();
    long istep = 0;
    for (istep = 1; istep <= P.steps_total; ++istep) {
      const TimeStepper::Step step = stepper.advance();  // t + dt (accumulated, §6.2), forcing, sweeps, max wave
      t = stepper.time();
      if (step.forcing_ended) log << "bndr feed ended at step " << istep << "\n";
      if (step.stopped) break;  // the rest of this step is skipped (quirk 9)
      if (!children.empty() && istep % P.bndout == 0) PhaseProfile::time(profile.nesting, [&] { feed_children(t); });
      PhaseProfile::time(profile.io, [&] {
        if (shots && istep % P.seaout == 0) {
          shots->write(t, solver.state(), celmin);
          log << fmt::format("screenshot {} at t = {} s, max elevation {:.8E}\n", shots->records(), t,
                             shots->last_max_elevation());
        }
        if (gauges && istep % P.gout == 0) gauges->write(t, solver.state(), celmin);
        if (istep % P.maxout == 0) maxwave.write(solver.state(), solver.state().dep, celmin);
      });
      progress.update(istep, t, static_cast<double>(grid.size()));
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
    maxwave.write(solver.state(), solver.state().dep, celmin);
    progress.finish();
    summary.steps = solver.steps();
    summary.t_end = t;
    summary.wall_seconds = wall;
    summary.node_steps_per_second = wall > 0 ? static_cast<double>(grid.size()) * summary.steps / wall : 0;
    summary.volume_end = water_volume(grid, solver.state(), celmin);
    log << fmt::format("end at t = {} s after {} steps; {:.3f} s in the time loop, {:.4g} node-steps/s\n", t,
                       summary.steps, wall, summary.node_steps_per_second);
    log << fmt::format("water volume {:.10g} at start, {:.10g} at end (relative change {:.3e})\n", summary.volume_start,
                       summary.volume_end,
                       summary.volume_start > 0 ? (summary.volume_end - summary.volume_start) / summary.volume_start : 0.0);
    if (opt.profile) {
      const std::string table = profile.table(wall);
      log << "profile (passes run one at a time over the grid while profiling):\n" << table;
      if (!opt.quiet) fmt::print("profile of the time loop (passes run one at a time over the grid):\n{}", table);
    }
    log << "finished " << local_time_text() << "\n";
  } catch (const std::exception& e) {
    log << "error: " << e.what() << "\n";
    log.close();
    for (size_t k = 1; k < created.size(); ++k) std::remove(created[k].c_str());  // keep the log with the error
    throw;
  }
  summary.outputs = created;
  return summary;
}

}  // namespace scarp
