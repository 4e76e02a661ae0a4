// commands.cpp — native-mode subcommands:
//   scarp run [--backend B] [--device D] [--quiet] [--profile] [--dump-dir DIR [--dump-steps A:B]] [--out DIR] CASE.toml
//   scarp run [--backend B] ... --resume OUTDIR [CASE.toml]
//   scarp deform CASE.toml --out DIR
//   scarp convert-cliffs [-o CASE.toml] [--child PARAMS]... OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMS [notes...]
#include <fmt/format.h>

#include <memory>

#include "../../backends/error.hpp"
#include "../cli.hpp"
#include "convert_cliffs.hpp"
#include "fault_inputs.hpp"
#include "native_run.hpp"

namespace scarp {

void register_native_commands(CLI::App& app, CommandRegistry& reg, CommonOptions& common) {
  // The parsed values must outlive this function: the actions run after parsing.
  auto run_options = std::make_shared<native::RunOptions>();
  auto* run = app.add_subcommand("run", "Run a TOML case (docs/case-file.md): CF-1.8 NetCDF-4 outputs, progress, "
                                        "mass balance");
  add_common_options(run, common);
  add_dump_options(run, common);
  run->add_option("case", run_options->case_path, "the case file (with --resume: the checkpoint's case if not given)");
  run->add_option("--resume", run_options->resume_dir,
                  "go on with the run whose checkpoint is OUTDIR/checkpoint.nc ([run] checkpoint_every_steps or "
                  "checkpoint_every_s); its case file must be unchanged");
  run->add_option("--out", run_options->out_dir,
                  "output directory (default: output.directory of the case, else <case name>-output)");
  reg.add(run, [run_options, &common] {
    if (run_options->case_path.empty() && run_options->resume_dir.empty())
      throw Error("scarp run: the case file is missing (or give --resume OUTDIR)");
    if (!run_options->resume_dir.empty() && !run_options->out_dir.empty())
      throw Error("scarp run: --out and --resume are both given: a resumed run writes to the directory it resumes");
    if (!run_options->resume_dir.empty() && !common.dump_dir.empty())
      throw Error("scarp run: --dump-dir cannot be combined with --resume (dumps number the steps of one process)");
    run_options->backend = common.backend;
    run_options->backend_options = common.backend_options;
    run_options->dump_dir = common.dump_dir;
    run_options->dump_steps = common.dump_steps;
    run_options->quiet = common.quiet;
    run_options->profile = common.profile;
    const native::RunSummary s = native::run_case(*run_options);
    native::print_summary(s);
    return s.interrupted ? 128 + s.interrupt_signal : 0;  // 130 (SIGINT), 143 (SIGTERM), as a shell reports them
  });

  auto deform_case = std::make_shared<std::string>();
  auto deform_out = std::make_shared<std::string>();
  auto* deform = app.add_subcommand("deform", "Write the sea-floor deformation of a case's [source] faults on each "
                                              "of its grids (<grid>_deformation.nc), without running the tsunami");
  deform->add_option("case", *deform_case, "the case file")->required();
  deform->add_option("--out", *deform_out, "output directory")->required();
  reg.add(deform, [deform_case, deform_out] {
    for (const std::string& path : native::deform_case(*deform_case, *deform_out)) fmt::print("wrote {}\n", path);
    return 0;
  });

  auto convert_options = std::make_shared<native::ConvertOptions>();
  auto* convert = app.add_subcommand("convert-cliffs",
                                     "Write the TOML case of a Cliffs run (the arguments of `scarp cliffs`)");
  convert->add_option("-o,--output", convert_options->case_path, "the case file to write (default: CASETITLE.toml)");
  convert->add_option("--child", convert_options->child_params,
                      "the parameter file of a nested grid (repeat for each, any depth): the nest becomes one case")
      ->allow_extra_args(false);  // one file per --child, so the positional arguments stay positional
  convert->add_option("args", convert_options->cliffs_args,
                      "OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMFILE [notes...]")
      ->required();
  convert->positionals_at_end();
  reg.add(convert, [convert_options] {
    const std::string path = native::convert_cliffs(*convert_options);
    fmt::print("wrote {}; run it with: scarp run {}\n", path, path);
    return 0;
  });
}

}  // namespace scarp
