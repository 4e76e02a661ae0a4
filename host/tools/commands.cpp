// commands.cpp — the companion tools' subcommands (docs/scheme.md §11):
//   scarp smooth-depth IN.nc OUTDIR/ [--ratio A] [--min-depth D] [--name OUT] [--quiet]       (depth_ssl)
//   scarp boundary-from-sea H.nc TARGET.nc OUTDIR/CASE [--units m|cm] [--threshold T] [--quiet]
//                                                                                  (ComputeBoundaryInput)
//   scarp boundary-from-gauge RECORD OUT.nc --depth D [--side S] [--points N] [--velocity simple-wave|record]
// Every value is an option: unlike the originals, nothing is read from a prompt.
#include <memory>

#include "../cli.hpp"
#include "gauge_boundary.hpp"
#include "sea_boundary.hpp"
#include "smooth_depth_tool.hpp"

namespace scarp {

void register_tool_commands(CLI::App& app, CommandRegistry& reg, CommonOptions& common) {
  auto smooth = std::make_shared<SmoothDepthOptions>();
  auto* sd = app.add_subcommand("smooth-depth",
                                "Limit abrupt depth jumps in a bathymetry grid (Cliffs' depth_ssl): open-water, "
                                "then coastline passes; writes OUTDIR/<stem>_ssl.nc");
  sd->add_option("input", smooth->input, "bathymetry grid (Cliffs layout: x, y, depth(y, x) by ID)")->required();
  sd->add_option("outdir", smooth->outdir, "existing output directory")->required();
  sd->add_option("--ratio", smooth->smoothing.ratio,
                 "alpha: largest allowed ratio of sqrt(depth) between neighbours, 1.5 to 2.5")
      ->capture_default_str();
  sd->add_option("--min-depth", smooth->smoothing.min_depth, "depmin, m: nodes shallower than this are land")
      ->capture_default_str();
  sd->add_option("--name", smooth->name, "output file name in OUTDIR (default <input stem>_ssl.nc)");
  sd->add_flag("--quiet", common.quiet, "no per-pass progress");
  reg.add(sd, [smooth, &common] {
    smooth->quiet = common.quiet;
    run_smooth_depth(*smooth);
    return 0;
  });

  auto sea = std::make_shared<SeaBoundaryOptions>();
  auto* bs = app.add_subcommand("boundary-from-sea",
                                "Build a grid's boundary-input files from a sea-state record (Cliffs' "
                                "ComputeBoundaryInput), e.g. from a parent run's screenshots");
  bs->add_option("h_file", sea->h_file,
                 "sea-surface elevation, lon x lat x time; the u and v files are its name with the last 'h' "
                 "replaced by 'u' and 'v'")
      ->required();
  bs->add_option("target", sea->target_grid, "the grid to force (its lattice is read by ID)")->required();
  bs->add_option("out_case", sea->out_case,
                 "OUTDIR/CASE: writes OUTDIR/CASE_<target stem>_{west,east,south,north}.nc (BPREFIX = CASE)")
      ->required();
  bs->add_option("--units", sea->units, "units of the data set: m, or cm (h, u and v all scaled by 0.01)")
      ->capture_default_str();
  bs->add_option("--threshold", sea->threshold,
                 "still-sea threshold in the data set's units: start at the first record whose |h| exceeds it "
                 "around the target")
      ->capture_default_str();
  bs->add_flag("--quiet", common.quiet, "no summary");
  reg.add(bs, [sea, &common] {
    sea->quiet = common.quiet;
    run_boundary_from_sea(*sea);
    return 0;
  });

  auto gauge = std::make_shared<GaugeBoundaryOptions>();
  auto* bg = app.add_subcommand("boundary-from-gauge",
                                "Build one side's boundary file (for [boundary] of a case) from a gauge record of "
                                "eta: a wave coming in across that side");
  bg->add_option("record", gauge->record, "the gauge record: .csv (columns time_s, eta_m, optional u_m_s) or NetCDF "
                                          "(variables time and eta, optional u)")
      ->required();
  bg->add_option("output", gauge->output, "the boundary file to write, e.g. west.nc")->required();
  bg->add_option("--depth", gauge->depth_m, "still-water depth at the side, m")->required();
  bg->add_option("--side", gauge->side, "west, east, south or north: the side the wave comes in across")
      ->capture_default_str();
  bg->add_option("--points", gauge->points, "nodes along the side (rows for west/east, columns for south/north)")
      ->capture_default_str();
  bg->add_option("--velocity", gauge->velocity,
                 "simple-wave: u = 2 (sqrt(g (d + eta)) - sqrt(g d)) inwards; record: the record's u (m/s, inwards)")
      ->capture_default_str();
  bg->add_option("--variable", gauge->variable, "NetCDF: the elevation variable (default eta, or the only 1-D one)");
  bg->add_flag("--quiet", common.quiet, "no summary");
  reg.add(bg, [gauge, &common] {
    gauge->quiet = common.quiet;
    run_boundary_from_gauge(*gauge);
    return 0;
  });
}

}  // namespace scarp
