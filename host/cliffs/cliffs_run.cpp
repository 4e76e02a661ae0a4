// cliffs_run.cpp — `scarp cliffs`: Cliffs' command line, parameter file, inputs and outputs (docs/scheme.md §6), run
// by the engine (nesting.hpp) as a tree of one grid whose children are fed through Cliffs' feed files.
#include "cliffs_run.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "../core/run_log.hpp"
#include "../core/input_checks.hpp"
#include "../core/start_up.hpp"
#include "cliffs_inputs.hpp"
#include "cliffs_outputs.hpp"
#include "cliffs_params.hpp"
#include "../../backends/error.hpp"
#include "../core/grid.hpp"
#include "../core/nest_tree.hpp"
#include "../core/parallel.hpp"
#include "../core/pass_dump.hpp"
#include "../core/profile.hpp"
#include "../core/progress.hpp"
#include "../core/solver.hpp"

namespace scarp {

namespace {

// Cliffs' positional arguments: OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMFILE [notes...].
struct CliffsArgs {
  std::string outdir, out;  // out = OUTDIR/CASETITLE, the prefix of every output
  std::string srcdir, bprefix, aprefix, param_file, notes;
};

CliffsArgs parse_args(const std::vector<std::string>& a) {
  if (a.size() < 5)
    throw Error("usage: scarp cliffs OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMFILE [notes...]");
  CliffsArgs r;
  const auto [outdir, casetitle] = split_at_last_slash(a[0]);
  if (casetitle.empty()) throw Error("argument 1 '" + a[0] + "': the case title after the last '/' is empty");
  r.outdir = outdir;
  r.out = outdir + casetitle;
  r.srcdir = a[1];
  r.bprefix = a[2];
  r.aprefix = a[3];
  r.param_file = a[4];
  for (size_t k = 5; k < a.size(); ++k) r.notes += (k > 5 ? " " : "") + a[k];
  if (r.bprefix == "0" && r.aprefix == "0") throw Error("no input of any kind (BPREFIX and APREFIX are both 0)");
  return r;
}

// Everything a Cliffs run reads, checked before any output exists.
struct CliffsInputs {
  CliffsParams P;
  Grid grid;                                  // walls applied, and the bottom deformation
  std::vector<ChildFeed> children;            // the nested grids fed through files
  std::shared_ptr<BoundaryInput> boundary;    // null: no boundary input
  std::optional<InitialConditions> ic;
  double t0 = 0;                              // model time at the start, s
  State initial;                              // §4.2
};

CliffsInputs read_inputs(const CliffsArgs& a, const CliffsRunOptions& opt) {
  CliffsInputs in;
  CliffsParams& P = in.P;
  P = read_cliffs_params(a.param_file);
  // An MPI run: only this rank's block (and halo) of the grid and the initial fields is read (docs/mpi.md).
  const std::string decomposition = opt.backend_options.decomposition;
  in.grid = read_cliffs_grid(P.indir + P.master_grid, P.spherical(), [&](int nx, int ny) -> std::optional<NodeRect> {
    const auto layout = run_layout(nx, ny, decomposition, P.master_stem());
    if (!layout) return std::nullopt;
    return held_rect(layout, nx, ny);
  });
  Grid& grid = in.grid;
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
  for (const auto& line : P.children) {
    std::vector<double> xc, yc;
    read_cliffs_lattice(P.indir + line, xc, yc);
    const std::string name = cliffs_child_name(line);
    const std::string problem = nesting_problem(name, xc, yc, grid.spherical, grid);
    if (!problem.empty()) throw Error(P.file + ": " + problem);
    in.children.emplace_back(name, xc, yc, grid, P.still_sea_threshold_m, P.min_flow_depth_m);
  }
  if (P.itopo == 0) apply_walls(grid, P.dwall);  // §3.3: before the initial conditions

  if (a.bprefix != "0") in.boundary = std::make_shared<BoundaryInput>(a.srcdir + a.bprefix, P.master_stem(), grid, P.still_sea_threshold_m);
  if (a.aprefix != "0") {
    in.ic = read_initial_conditions(a.srcdir + a.aprefix,
                                    in.boundary ? std::optional<double>(in.boundary->start_time()) : std::nullopt, &grid);
    if (!in.ic && !in.boundary)
      throw Error(a.srcdir + a.aprefix + "_{h,u,v}.nc: no initial-condition file found and no boundary input");
  }
  in.t0 = in.boundary ? in.boundary->start_time() : (in.ic ? in.ic->ts.front() : 0.0);
  in.initial = initial_state(grid, in.ic ? cliffs_initial_fields(*in.ic, P.quake == 1) : InitialFields{}, P.min_flow_depth_m);
  if (in.ic)  // applied: only the log's figures of the files are needed from here on
    for (auto* f : {&in.ic->h, &in.ic->u, &in.ic->v})
      if (*f) std::vector<double>().swap((*f)->values);
  return in;
}

// The tree of one grid (the master grid; its children are fed through files, added with the outputs). The grid and
// the initial state move into the tree (one copy of each): use tree.grid(0) from here on.
std::unique_ptr<NestTree> make_tree(CliffsInputs& in, const CliffsRunOptions& opt) {
  std::vector<NestTree::GridSetup> setups(1);
  NestTree::GridSetup& s = setups[0];
  s.name = in.P.master_stem();
  s.grid = std::move(in.grid);
  s.dt = in.P.dt;
  s.min_flow_depth_m = in.P.min_flow_depth_m;
  s.manning_n_squared = in.P.manning_n_squared;
  s.still_sea_threshold_m = in.P.still_sea_threshold_m;
  s.backend = opt.backend;
  s.backend_options = opt.backend_options;
  // The root starts once: the state is handed over, not copied.
  auto initial = std::make_shared<State>(std::move(in.initial));
  s.initial_state = [initial](double) { return std::move(*initial); };
  s.file_input = in.boundary;
  return std::make_unique<NestTree>(std::move(setups), in.t0);
}

// The log's account of the inputs.
void log_inputs(std::ostream& log, const CliffsArgs& a, const CliffsInputs& in, Solver& solver) {
  const CliffsParams& P = in.P;
  log << "scarp " << SCARP_VERSION << " (Cliffs mode), started " << local_time_text() << "\n" << a.notes << "\n";
  log << "backend " << solver.backend().name() << ", threads " << omp_get_max_threads() << "\n";
  log << fmt::format("parameters {}: {} grid {}, {} nested; still-sea threshold {} m, h_min {} m, n^2 {} itopo {} dwall {} dt {} "
                     "steps {} quake {} freeze-flag {} seaout {} lonsub {} latsub {} bndout {} maxout {} gauges {}\n",
                     P.file, P.spherical() ? "spherical" : "Cartesian", P.master_grid, P.children.size(), P.still_sea_threshold_m,
                     P.min_flow_depth_m, P.manning_n_squared, P.itopo, P.dwall, P.dt, P.steps_total, P.quake, P.freeze_flag, P.seaout,
                     P.lonsub, P.latsub, P.bndout, P.maxout, P.gauges.size());
  log << fmt::format("grid {} x {}\n", solver.grid().nx, solver.grid().ny);
  if (const std::string b = block_summary(solver.blocks()); !b.empty()) log << b << "\n";
  auto [s1lo, s1hi] = solver.metric_ranges().s1;
  auto [s2lo, s2hi] = solver.metric_ranges().s2;
  log << fmt::format("x spacing {:.8g} .. {:.8g} m, y spacing {:.8g} .. {:.8g} m\n", s1lo, s1hi, s2lo, s2hi);
  if (const BoundaryInput* bnd = in.boundary.get()) {
    for (auto& f : bnd->files()) log << "boundary input " << f << "\n";
    log << fmt::format("boundary threshold exceeded at record {} of {}, t0 = {}\n", bnd->start_record() + 1,
                       bnd->records(), bnd->start_time());
  }
  if (a.aprefix == "0") return;
  const std::optional<InitialConditions>& ic = in.ic;
  for (const char* c : {"_h.nc", "_u.nc", "_v.nc"}) {
    std::string p = a.srcdir + a.aprefix + c;
    bool found = ic && ((ic->h && ic->h->path == p) || (ic->u && ic->u->path == p) || (ic->v && ic->v->path == p));
    log << "initial condition " << p << (found ? "" : " not found") << "\n";
  }
  if (!ic) return;
  log << fmt::format("IC record {} at time {} applied at {}\n", ic->record + 1, ic->ts[static_cast<size_t>(ic->record)],
                     in.t0);
  log << fmt::format("Max initial u/v/q {:.16E} {} {:.16E}\n", ic->max_u, ic->max_v, ic->max_h);
  log << fmt::format("Min initial u/v/q {:.16E} {} {:.16E}\n", ic->min_u, ic->min_v, ic->min_h);
}

// Cliffs' outputs as a sink of the engine: screenshots, gauges and max wave on their step cadences, the log.
class CliffsSink final : public NestTree::GridSink {
 public:
  CliffsSink(const std::string& out, const CliffsParams& P, NestTree& tree, std::ostream& log,
             std::vector<std::string>& created)
      : P_(P), tree_(tree), log_(log) {
    for (auto [I, J] : P.gauges) gauge_nodes_.push_back(global_index(I - 1, J - 1, tree.grid(0).nx));
    // An MPI run (docs/mpi.md): the screenshots and the max wave are made by every rank (rank 0 writes them, one
    // block at a time), the gauges by rank 0 from their nodes gathered.
    const bool root = ranks::is_root();
    const BlockExchange* blocks = tree.solver(0).blocks();
    maxwave_ = std::make_unique<CliffsMaxwaveWriter>(out, tree.grid(0), blocks);
    if (root) created.push_back(maxwave_->file());
    if (P.seaout <= P.steps_total) {
      shots_ = std::make_unique<CliffsScreenshotWriter>(out, tree.grid(0), P.lonsub, P.latsub, blocks);
      if (root)
        for (auto& f : shots_->files()) created.push_back(f);
    }
    if (!P.gauges.empty() && root) {
      gauges_ = std::make_unique<CliffsGaugeWriter>(out, tree.grid(0), P.gauges);
      created.push_back(gauges_->file());
    }
  }
  void stepped(int, long step, double t) override {
    const auto io_start = std::chrono::steady_clock::now();
    const bool shot = P_.seaout <= P_.steps_total && step % P_.seaout == 0;
    const bool gauge = !P_.gauges.empty() && step % P_.gout == 0;
    const bool max_due = step > 0 && step % P_.maxout == 0;
    if (step != 0 && !shot && !gauge && !max_due) return;  // nothing due: no download from a device backend
    Solver& solver = tree_.solver(0);
    const double celmin = solver.celmin();
    // In an MPI run the writers take each rank's own state, the gauges their nodes only: nothing is gathered whole.
    if (step == 0) volume_start = water_volume(solver);
    if (shot) {
      shots_->write(t, solver.local_state(), celmin);
      log_ << fmt::format("screenshot {} at t = {} s, max elevation {:.8E}\n", shots_->records(), t,
                          shots_->last_max_elevation());
    }
    if (gauge) {  // only the gauges' nodes are fetched (from their owners in an MPI run)
      const State at = solver.state_at(gauge_nodes_);
      std::vector<CliffsGaugeWriter::Sample> samples;
      for (size_t n = 0; n < gauge_nodes_.size(); ++n) samples.push_back(CliffsGaugeWriter::sample(at, n, celmin));
      if (gauges_) gauges_->write(t, samples);
    }
    if (max_due) write_maxwave();
    io_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - io_start).count();
  }
  void input_ended(int, long step) override { log_ << "bndr feed ended at step " << step << "\n"; }
  void finish() { write_maxwave(); }
  void write_maxwave() {
    Solver& solver = tree_.solver(0);
    const State& s = solver.local_state();
    maxwave_->write(s, s.dep, solver.celmin());
  }
  double volume_start = 0;  // m^3 (m^2 on a grid of one row)
  double io_seconds = 0;    // wall time in the outputs, s

 private:
  const CliffsParams& P_;
  NestTree& tree_;
  std::ostream& log_;
  // The writers (shots_ and gauges_ null when the case has none; gauges_ also on the ranks other than 0).
  std::unique_ptr<CliffsMaxwaveWriter> maxwave_;
  std::unique_ptr<CliffsScreenshotWriter> shots_;
  std::unique_ptr<CliffsGaugeWriter> gauges_;
  std::vector<GlobalIndex> gauge_nodes_;  // the gauges' nodes, j*nx + i
};

// The children's feed files (§10.3), fed by the engine every bndout steps once the wave has arrived.
std::vector<std::unique_ptr<CliffsFeedWriter>> add_feed_files(const std::string& out, CliffsInputs& in, NestTree& tree,
                                                        std::ostream& log, std::vector<std::string>& created) {
  std::vector<std::unique_ptr<CliffsFeedWriter>> feeds;
  for (size_t c = 0; c < in.children.size(); ++c) {
    // An MPI run: every rank computes the records (the engine's feed is collective), rank 0 writes them.
    CliffsFeedWriter* writer = nullptr;
    if (ranks::is_root()) {
      feeds.push_back(std::make_unique<CliffsFeedWriter>(out, in.children[c]));
      for (auto& f : feeds.back()->files()) created.push_back(f);
      writer = feeds.back().get();
    }
    auto reached = std::make_shared<bool>(false);
    tree.add_file_feed(0, std::move(in.children[c]), in.P.bndout,
                       [writer, reached, c, &log](double t, const std::vector<double>& w, const std::vector<double>& e,
                                                  const std::vector<double>& s, const std::vector<double>& n) {
                         if (!*reached) log << fmt::format("reached child grid {} at t = {} s\n", c + 1, t);
                         *reached = true;
                         if (writer) writer->write(t, w, e, s, n);
                       });
  }
  return feeds;
}

// The time loop and the end of the log; fills the summary.
void run_loop(const CliffsRunOptions& opt, const CliffsParams& P, NestTree& tree, CliffsSink& sink, std::ostream& log,
              CliffsRunSummary& summary) {
  PhaseProfile profile;
  if (opt.profile) tree.solver(0).backend().set_pass_timer(&profile.passes);
  const Grid& grid = tree.grid(0);
  Progress progress(opt.quiet, P.steps_total, tree.start_time(0), P.dt);
  NestTree::Loop loop;
  loop.steps = P.steps_total;
  loop.stop_when_input_ends = P.freeze_flag == 0;
  loop.after_root_step = [&](long istep) { progress.update(istep, tree.time(0), static_cast<double>(grid.size())); };
  const auto t_begin = std::chrono::steady_clock::now();
  tree.run(loop);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  sink.finish();
  progress.finish();
  Solver& solver = tree.solver(0);
  summary.steps = solver.steps();
  summary.t_end = tree.time(0);
  summary.wall_seconds = wall;
  summary.node_steps_per_second = wall > 0 ? static_cast<double>(grid.size()) * summary.steps / wall : 0;
  summary.volume_start = sink.volume_start;
  summary.volume_end = water_volume(solver);
  log << fmt::format("end at t = {} s after {} steps; {:.3f} s in the time loop, {:.4g} node-steps/s\n", summary.t_end,
                     summary.steps, wall, summary.node_steps_per_second);
  log << fmt::format("water volume {:.10g} at start, {:.10g} at end (relative change {:.3e})\n", summary.volume_start,
                     summary.volume_end, relative_change(summary.volume_start, summary.volume_end));
  if (const BlockExchange* b = solver.blocks()) log << "MPI: " << exchange_summary(*b, summary.steps, tree.step_seconds(0)) << "\n";
  if (opt.profile) {
    profile.nesting = tree.feed_seconds();
    profile.io = sink.io_seconds;
    const std::string table = profile.table(wall);
    log << "profile (passes run one at a time over the grid while profiling):\n" << table;
    if (!opt.quiet) fmt::print("profile of the time loop (passes run one at a time over the grid):\n{}", table);
  }
  log << "finished " << local_time_text() << "\n";
}

}  // namespace

CliffsRunSummary run_cliffs(const CliffsRunOptions& opt) {
  CliffsRunOptions options = opt;
  // An MPI run (docs/mpi.md): every rank reads and checks the inputs (an error of any rank ends every rank with
  // its message); rank 0 writes the files and shows the progress.
  const bool root = ranks::is_root();
  if (!root) options.quiet = true;
  CliffsArgs a;
  std::unique_ptr<CliffsInputs> inputs;  // made in place (as read_inputs returns it)
  std::unique_ptr<NestTree> tree;
  collective([&] {
    if (ranks::size() > 1 && !options.dump_dir.empty())
      throw Error("--dump-dir is not available in MPI runs (run the case on one process to trace its passes)");
    a = parse_args(options.args);
    // Inputs first: every check that can fail does so before an output file exists.
    inputs.reset(new CliffsInputs(read_inputs(a, options)));
    CliffsInputs& in = *inputs;
    // Over the held nodes (an MPI rank's block and halo), the largest of all ranks'.
    const double celmin = std::sqrt(SCARP_G * in.P.min_flow_depth_m);
    const CourantNumber courant = max_courant_over_ranks(
        max_courant_number(in.grid, ShortestSpacing(in.grid), in.P.dt, in.initial, celmin), in.grid.nx);
    require_courant_at_most_one(courant, in.grid, in.P.dt, in.P.file + ": 'time step'");
    tree = make_tree(in, options);
    if (root) {
      require_writable_directory(a.outdir, a.out + "_log.txt: cannot create the log");
      require_replaceable_output(a.out + "_log.txt");
    }
  });
  CliffsInputs& in = *inputs;
  Solver& solver = tree->solver(0);
  const std::unique_ptr<PassDumper> dumper =
      attach_pass_dumper(solver.backend(), opt.dump_dir, opt.dump_steps, solver.grid().nx, solver.grid().ny);

  // Outputs. On any failure from here on, every file created is removed.
  std::vector<std::string> created;
  CliffsRunSummary summary;
  std::ofstream log(root ? a.out + "_log.txt" : "/dev/null");
  if (!log) throw Error(a.out + "_log.txt: cannot create the log (does the directory '" + a.outdir + "' exist?)");
  std::printf("*%s_log.txt*\n", a.out.c_str());
  if (root) created.push_back(a.out + "_log.txt");
  bool running = false;  // outputs that cannot be created leave nothing; a run that fails keeps its log
  try {
    log_inputs(log, a, in, solver);
    const auto feeds = add_feed_files(a.out, in, *tree, log, created);
    CliffsSink sink(a.out, in.P, *tree, log, created);
    tree->add_sink(&sink);
    running = true;
    run_loop(options, in.P, *tree, sink, log, summary);
  } catch (const std::exception& e) {
    log << "error: " << e.what() << "\n";
    log.close();
    for (size_t k = running && root ? 1 : 0; k < created.size(); ++k) std::remove(created[k].c_str());
    throw;
  }
  summary.outputs = created;
  return summary;
}

}  // namespace scarp
