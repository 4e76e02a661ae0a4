// main.cpp — the scarp command line. Each mode registers its own subcommands (host/cli.hpp):
//   scarp cliffs [--backend B] [--device D] [--quiet] [--profile] [--dump-dir DIR [--dump-steps A:B]]
//                OUT/PREFIX SRCDIR/ BPREFIX APREFIX PARAMDIR/PARAMS [notes...]    (here; host/cliffs)
//   scarp run [...] CASE.toml, scarp convert-cliffs [...]                          (host/native/commands.cpp)
//   scarp smooth-depth [...], scarp boundary-from-sea [...]                        (host/tools/commands.cpp)
//   scarp demo [--data DIR] [--out DIR], scarp dump-diff DIR_A DIR_B, scarp info   (here)
//   scarp plot OUTDIR [...]                                                       (here: python/scarp/plot.py)
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <fmt/format.h>

#include "../backends/backend.hpp"
#include "../backends/runtime.hpp"
#include "cli.hpp"
#include "cliffs/cliffs_run.hpp"
#include "tools/demo.hpp"
#include "../backends/error.hpp"
#include "core/parallel.hpp"
#include "core/input_checks.hpp"
#include "core/pass_dump.hpp"
#include <new>


namespace scarp {

void add_common_options(CLI::App* sub, CommonOptions& common) {
  sub->add_option("--backend", common.backend, "compute backend: openmp, kokkos or opencl (or SCARP_BACKEND)")
      ->capture_default_str();
  sub->add_option("--decomposition", common.backend_options.decomposition,
                  "MPI runs (mpirun -np N scarp ...): the PXxPY block layout of every grid (default: per grid, the "
                  "shortest cuts)");
  sub->add_option("--device", common.backend_options.device,
                  "device of the opencl backend: P:D indices or part of its name (or SCARP_OPENCL_DEVICE); see `scarp info`");
  sub->add_flag("--quiet", common.quiet, "no progress line");
  sub->add_flag("--profile", common.profile, "print a per-phase timer table (front, update, shore, edge, max, nesting, I/O)");
}

void add_dump_options(CLI::App* sub, CommonOptions& common) {
  sub->add_option("--dump-dir", common.dump_dir, "write every field after every pass to this directory (slow)");
  sub->add_option("--dump-steps", common.dump_steps, "with --dump-dir: only time steps FIRST:LAST (1-based)");
}

namespace {

// `scarp plot OUTDIR [...]`: the pictures of the Python package (python/scarp/plot.py, docs/python.md), drawn by
// Debian's python3 with the package this build made (build/python) first on its path; the arguments go to it.
int run_plot(const std::vector<std::string>& args) {
  std::string path;
#ifdef SCARP_PYTHON_DIR
  path = SCARP_PYTHON_DIR;
#endif
  if (const char* old = std::getenv("PYTHONPATH"); old && *old) path += (path.empty() ? "" : ":") + std::string(old);
  if (!path.empty()) setenv("PYTHONPATH", path.c_str(), 1);
  const char* python = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  std::vector<std::string> words = {python, "-m", "scarp", "plot"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  execvp(python, argv.data());
  throw Error(fmt::format("plot: cannot run {} (the pictures need Python 3 and the scarp package, docs/python.md): {}",
                          python, std::strerror(errno)));
}

int print_info() {
  fmt::print("scarp {} — a portable implementation of the Cliffs tsunami model\n", SCARP_VERSION);
  fmt::print("compiler: {}\n", SCARP_COMPILER);
  fmt::print("build flags: {}\n", SCARP_BUILD_FLAGS);
  fmt::print("precision: {}\n", scarp::precision_name());
  std::string list;
  for (auto& b : available_backends()) list += (list.empty() ? "" : ", ") + b;
  fmt::print("backends: {} (default: openmp)\n", list);
  for (const std::string& line : BackendRuntime::description_lines()) fmt::print("  {}\n", line);
  return 0;
}

}  // namespace
}  // namespace scarp

namespace {
// MPI_Init at the start of main, MPI_Finalize at every return (a no-op without MPI). The ranks other than 0 write
// nothing to stdout (the summary and messages come once, from rank 0); their errors still go to stderr.
struct MpiSession {
  MpiSession(int* argc, char*** argv) {
    scarp::ranks::init(argc, argv);
    if (!scarp::ranks::is_root()) std::freopen("/dev/null", "w", stdout);
  }
  ~MpiSession() { scarp::ranks::finalize(); }
};
}  // namespace

int main(int argc, char** argv) {
  using namespace scarp;
  MpiSession mpi(&argc, &argv);
#if defined(__GLIBC__)
  // Arrays of 256 KiB and more get their own pages, returned to the system when freed. glibc would otherwise raise
  // this threshold after the first large free, so that later grid-sized temporaries (file reads, start-up) stay in
  // its heap after use and count in the peak memory (about 9 B per node on a 1024 x 1024 grid).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
#endif
  CLI::App app{"scarp — a portable C++ implementation of the Cliffs tsunami model (VTCS-2, moving shoreline)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(SCARP_VERSION));
  CommandRegistry reg;
  CommonOptions common;
  if (const char* env = std::getenv("SCARP_BACKEND")) common.backend = env;
  BackendRuntime runtime(argc, argv);  // once per process, for the whole run; takes the --kokkos-* options

  std::vector<std::string> cliffs_args;
  auto* cliffs = app.add_subcommand("cliffs", "Run a case with Cliffs' own arguments, parameter file and file layout");
  add_common_options(cliffs, common);
  add_dump_options(cliffs, common);
  cliffs->add_option("args", cliffs_args, "OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMFILE [notes...]")
      ->required();
  cliffs->positionals_at_end();
  reg.add(cliffs, [&] {
    CliffsRunOptions o;
    o.args = cliffs_args;
    o.backend = common.backend;
    o.backend_options = common.backend_options;
    o.dump_dir = common.dump_dir;
    o.dump_steps = common.dump_steps;
    o.quiet = common.quiet;
    o.profile = common.profile;
    auto s = run_cliffs(o);
    if (!common.quiet)
      fmt::print("scarp cliffs: {} steps to t = {} s in {:.2f} s ({:.3g} node-steps/s); water volume change {:.3e}\n",
                 s.steps, s.t_end, s.wall_seconds, s.node_steps_per_second,
                 s.volume_start > 0 ? (s.volume_end - s.volume_start) / s.volume_start : 0.0);
    return 0;
  });

  std::string data_dir = SCARP_DEFAULT_DATA_DIR, demo_out = "scarp-demo";
  auto* demo = app.add_subcommand("demo", "Run the embedded default case (BP1 solitary wave on a beach) and print its runup");
  demo->add_option("--data", data_dir, "the project's data/ directory")->capture_default_str();
  demo->add_option("--out", demo_out, "output directory")->capture_default_str();
  add_common_options(demo, common);
  reg.add(demo, [&] {
    run_demo(data_dir, demo_out, common.backend, common.quiet);
    return 0;
  });

  std::string dump_a, dump_b;
  auto* dump_diff = app.add_subcommand("dump-diff", "Report the first pass and node where two --dump-dir runs differ");
  dump_diff->add_option("first", dump_a, "dump directory")->required();
  dump_diff->add_option("second", dump_b, "dump directory")->required();
  reg.add(dump_diff, [&] {
    std::string d = first_dump_difference(dump_a, dump_b);
    fmt::print("{}\n", d.empty() ? "identical: every field after every pass is bitwise equal" : d);
    return d.empty() ? 0 : 2;
  });

  auto* plot = app.add_subcommand("plot", "Draw the maps, gauge plots and animation of a run's outputs (the Python "
                                          "package: scarp plot OUTDIR [--out DIR] [--frames A:B] [--fps N]; --help)");
  plot->prefix_command();  // every argument, --help included, goes to the Python command
  plot->set_help_flag();
  reg.add(plot, [plot] { return run_plot(plot->remaining()); });

  register_native_commands(app, reg, common);
  register_tool_commands(app, reg, common);
  reg.add(app.add_subcommand("info", "Print version, backends and build options"), [] { return print_info(); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // SCARP_OPENCL_DEVICE is the OpenCL device when --device does not name one (the other backends ignore it).
  const char* opencl_env = std::getenv("SCARP_OPENCL_DEVICE");
  if (opencl_env && common.backend == "opencl" && common.backend_options.device.empty())
    common.backend_options.device = opencl_env;
  // An error of every rank (CollectiveError, or any error of a one-rank job) is printed once and ends the program
  // with code 1; an error one rank of several met alone ends the whole job (ranks::abort), naming the rank.
  const auto rank_text = [] { return ranks::size() > 1 ? fmt::format(" (rank {})", ranks::rank()) : std::string(); };
  try {
    for (auto& [sub, action] : reg.actions)
      if (*sub) return action();
  } catch (const CollectiveError& e) {
    if (ranks::is_root()) std::fprintf(stderr, "scarp: error: %s\n", printable(e.what()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {  // a last resort: sizes are checked before they are allocated
    std::fprintf(stderr, "scarp: error%s: out of memory: the inputs need more memory than this machine has\n",
                 rank_text().c_str());
    if (ranks::size() > 1) ranks::abort(1);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scarp: error%s: %s\n", rank_text().c_str(), printable(e.what()).c_str());  // one line
    if (ranks::size() > 1) ranks::abort(1);
    return 1;
  }
  return 0;
}
