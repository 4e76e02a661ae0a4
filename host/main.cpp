// main.cpp — the scarp command line. Each subcommand is registered by its module:
//   scarp cliffs [--backend B] [--quiet] OUT/PREFIX SRCDIR/ BPREFIX APREFIX PARAMDIR/PARAMS [notes...]
//   scarp demo [--data DIR] [--out DIR]
//   scarp info
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "../backends/backend.hpp"
#include "cli.hpp"
#include "cliffs_run.hpp"
#include "demo.hpp"
#include "error.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace scarp {

void add_common_options(CLI::App* sub, CommonOptions& common) {
  sub->add_option("--backend", common.backend, "compute backend (or SCARP_BACKEND)")->capture_default_str();
  sub->add_flag("--quiet", common.quiet, "no progress line");
}

namespace {

int print_info() {
  fmt::print("scarp {} — a portable implementation of the Cliffs tsunami model\n", SCARP_VERSION);
  fmt::print("compiler: {}\n", SCARP_COMPILER);
  fmt::print("build flags: {}\n", SCARP_BUILD_FLAGS);
  fmt::print("precision: double (float64)\n");
  std::string list;
  for (auto& b : available_backends()) list += (list.empty() ? "" : ", ") + b;
  fmt::print("backends: {} (default: openmp)\n", list);
#ifdef _OPENMP
  fmt::print("OpenMP: {} threads available (OMP_NUM_THREADS sets it)\n", omp_get_max_threads());
#endif
  return 0;
}

}  // namespace
}  // namespace scarp

int main(int argc, char** argv) {
  using namespace scarp;
  CLI::App app{"scarp — a portable C++ implementation of the Cliffs tsunami model (VTCS-2, moving shoreline)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(SCARP_VERSION));
  CommandRegistry reg;
  CommonOptions common;
  if (const char* env = std::getenv("SCARP_BACKEND")) common.backend = env;

  std::vector<std::string> cliffs_args;
  auto* cliffs = app.add_subcommand("cliffs", "Run a case with Cliffs' own arguments, parameter file and file layout");
  add_common_options(cliffs, common);
  cliffs->add_option("args", cliffs_args, "OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMFILE [notes...]")
      ->required();
  cliffs->positionals_at_end();
  reg.add(cliffs, [&] {
    CliffsRunOptions o;
    o.args = cliffs_args;
    o.backend = common.backend;
    o.quiet = common.quiet;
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

  register_native_commands(app, reg, common);
  register_tool_commands(app, reg, common);
  reg.add(app.add_subcommand("info", "Print version, backends and build options"), [] { return print_info(); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, action] : reg.actions)
      if (*sub) return action();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scarp: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
