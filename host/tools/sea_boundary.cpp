// sea_boundary.cpp — ComputeBoundaryInput (docs/scheme.md §11.2): boundary-input files from a sea-state record.
// The original read the sea-state lattice with a wrong argument list (8 arguments for 2); here each file's
// lattice is read and checked on its own, and the u and v files must match the h file's lattice and times.
#include "sea_boundary.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <system_error>

#include <fmt/format.h>

#include "../cliffs/cliffs_outputs.hpp"
#include "../core/child_feed.hpp"
#include "../core/interpolation.hpp"
#include "../cliffs/cliffs_params.hpp"
#include "../../backends/error.hpp"
#include "../core/grid.hpp"
#include "../core/netcdf.hpp"

namespace scarp {

namespace fs = std::filesystem;

namespace {

constexpr float kCentimetre = 0.01f;  // the cm -> m factor, applied in float32 to the float32 values

const std::initializer_list<const char*> kTimeNames = {"tim", "TIM"};
const std::initializer_list<const char*> kXNames = {"xxx", "lon", "LON"};
const std::initializer_list<const char*> kYNames = {"yyy", "lat", "LAT"};

// One sea-state file: its lattice found by name prefix (§11.2 step 3) and its data variable (the last one,
// stored as (time, y, x)).
struct SeaStateFile {
  NcFile file;
  int data_var = -1;
  std::vector<double> xs, ys, ts;  // source coordinates (x: m or degrees east, y: m or degrees north), times (s)

  explicit SeaStateFile(const std::string& path) : file(path, NcFile::Mode::read) {
    const int tdim = find_by_prefix(file, true, kTimeNames);
    const int xdim = find_by_prefix(file, true, kXNames);
    const int ydim = find_by_prefix(file, true, kYNames);
    if (tdim < 0) throw Error(path + ": no time dimension (a dimension named tim... or TIM...)");
    if (xdim < 0) throw Error(path + ": no x dimension (a dimension named xxx..., lon... or LON...)");
    if (ydim < 0) throw Error(path + ": no y dimension (a dimension named yyy..., lat... or LAT...)");
    xs = read_coordinate(file, kXNames, file.dim_len(xdim), "x coordinate");
    ys = read_coordinate(file, kYNames, file.dim_len(ydim), "y coordinate");
    ts = read_coordinate(file, kTimeNames, file.dim_len(tdim), "time");
    if (ts.empty()) throw Error(path + ": the time dimension '" + file.dim_name(tdim) + "' has no records");
    if (xs.size() < 2 || ys.size() < 2)
      throw Error(path + ": a sea-state lattice needs at least 2 nodes along x and y (it has " +
                  std::to_string(xs.size()) + " x " + std::to_string(ys.size()) + ")");
    data_var = file.nvars() - 1;
    const auto dims = file.var_dims(data_var);
    if (dims.size() != 3 || dims[0] != tdim || dims[1] != ydim || dims[2] != xdim)
      throw Error(path + ": data variable '" + file.var_name(data_var) + "' must be stored as (" +
                  file.dim_name(tdim) + ", " + file.dim_name(ydim) + ", " + file.dim_name(xdim) + ")");
    const nc_type t = file.var_type(data_var);
    if (t == NC_CHAR || t == NC_STRING || t >= NC_FIRSTUSERTYPEID)
      throw Error(path + ": data variable '" + file.var_name(data_var) + "' is not numeric");
  }

  // Record `rec` of the data over columns i0.., rows k0.. (ni x nk values, x fastest), read as float32, missing
  // values (below -1e10) replaced by 0.
  std::vector<float> block(int rec, int i0, int ni, int k0, int nk) const {
    auto v = file.read_float(data_var, {static_cast<size_t>(rec), static_cast<size_t>(k0), static_cast<size_t>(i0)},
                             {1, static_cast<size_t>(nk), static_cast<size_t>(ni)});
    for (float& a : v) {
      if (!std::isfinite(a))
        throw Error(file.path() + ": data variable '" + file.var_name(data_var) + "' has non-finite values (NaN or "
                    "Inf) in record " + std::to_string(rec + 1));
      if (static_cast<double>(a) < kMissingBelow) a = 0.0f;
    }
    return v;
  }
};

void expect_same_lattice(const SeaStateFile& h, const SeaStateFile& other) {
  auto differs = [&](const char* what) {
    throw Error(other.file.path() + ": its " + std::string(what) + " differ from those of " + h.file.path());
  };
  if (other.xs != h.xs) differs("x coordinates");
  if (other.ys != h.ys) differs("y coordinates");
  if (other.ts != h.ts) differs("record times");
}

}  // namespace

std::string sea_companion_file(const std::string& h_file, char component) {
  const size_t slash = h_file.find_last_of('/');
  const size_t h = h_file.find_last_of('h');
  if (h == std::string::npos || (slash != std::string::npos && h < slash))
    throw Error(h_file + ": the u and v file names are formed by replacing the last 'h' of the h file's name, "
                "and this name has none");
  std::string name = h_file;
  name[h] = component;
  return name;
}

// The options' own checks: units, threshold, and an output directory that exists.
void check_options(const SeaBoundaryOptions& o) {
  if (o.units != "m" && o.units != "cm")
    throw Error("boundary-from-sea: --units must be m or cm, not '" + o.units + "'");
  if (!(o.threshold >= 0) || !std::isfinite(o.threshold))
    throw Error(fmt::format("boundary-from-sea: --threshold {} must be a non-negative elevation", o.threshold));
  const size_t slash = o.out_case.find_last_of('/');
  const std::string outdir = slash == std::string::npos ? "" : o.out_case.substr(0, slash + 1);
  if (o.out_case.substr(outdir.size()).empty())
    throw Error("boundary-from-sea: '" + o.out_case + "': the case title after the last '/' is empty");
  std::error_code ec;
  if (!outdir.empty() && !fs::is_directory(outdir, ec))
    throw Error("boundary-from-sea: output directory '" + outdir + "' does not exist");
}

// The source block (i0, ni) x (k0, nk) of h.xs x h.ys that the interpolation onto the target's sides reads.
struct SourceBlock {
  int i0, ni, k0, nk;
};

// The first record whose block has max |h| > threshold (strict, in the data set's units); an error if none, or if
// fewer than 2 records are left from it.
int first_record_above(const SeaStateFile& h, const SourceBlock& b, double threshold) {
  const int nt = static_cast<int>(h.ts.size());
  int first = -1;
  for (int r = 0; r < nt && first < 0; ++r)
    for (float a : h.block(r, b.i0, b.ni, b.k0, b.nk))
      if (std::fabs(static_cast<double>(a)) > threshold) {
        first = r;
        break;
      }
  if (first < 0)
    throw Error(fmt::format("{}: |h| never exceeds the threshold {} around the target grid (records 1..{})", h.file.path(),
                            threshold, nt));
  if (nt - first < 2)
    throw Error(fmt::format("{}: |h| first exceeds the threshold {} at the last record ({}); a boundary input needs "
                            "at least 2 records",
                            h.file.path(), threshold, nt));
  return first;
}

SeaBoundaryResult run_boundary_from_sea(const SeaBoundaryOptions& o) {
  check_options(o);

  // Inputs: the target lattice (by ID) and the three sea-state files on one lattice.
  std::vector<double> xc, yc;
  read_cliffs_lattice(o.target_grid, xc, yc);
  const SeaStateFile h(o.h_file);
  const SeaStateFile u(sea_companion_file(o.h_file, 'u'));
  const SeaStateFile v(sea_companion_file(o.h_file, 'v'));
  expect_same_lattice(h, u);
  expect_same_lattice(h, v);
  if (xc.front() < h.xs.front() || xc.back() > h.xs.back() || yc.front() < h.ys.front() || yc.back() > h.ys.back())
    throw Error(fmt::format("{}: the target grid (x {} .. {}, y {} .. {}) is not inside the sea-state lattice of {} "
                            "(x {} .. {}, y {} .. {})",
                            o.target_grid, xc.front(), xc.back(), yc.front(), yc.back(), o.h_file, h.xs.front(),
                            h.xs.back(), h.ys.front(), h.ys.back()));
  CliffsParams naming;  // the stem exactly as scarp cliffs forms it from its master-grid line
  naming.master_grid = o.target_grid;
  SeaBoundaryResult result;
  result.stem = naming.master_stem();

  // Interpolation of §10.1 (no land mask) and the source block it reads.
  const FeedInterpolation interp(h.xs, h.ys, xc, yc);
  const int i0 = interp.i_first(), ni = interp.i_last() - i0 + 1;
  const int k0 = interp.k_first(), nk = interp.k_last() - k0 + 1;
  const int nt = static_cast<int>(h.ts.size());
  const int first = first_record_above(h, SourceBlock{i0, ni, k0, nk}, o.threshold);
  result.first_record = first;
  result.records = nt - first;

  // Output, removed again if anything fails.
  for (const char* side : {"west", "east", "south", "north"})
    result.files.push_back(o.out_case + "_" + result.stem + "_" + side + ".nc");
  try {
    CliffsFeedWriter writer(o.out_case, result.stem, interp.m(), interp.l());
    const bool centimetres = o.units == "cm";
    std::vector<double> west, east, south, north;
    for (int r = first; r < nt; ++r) {
      std::vector<float> H = h.block(r, i0, ni, k0, nk), U = u.block(r, i0, ni, k0, nk), V = v.block(r, i0, ni, k0, nk);
      if (centimetres)
        for (auto* field : {&H, &U, &V})
          for (float& a : *field) a = a * kCentimetre;
      // Value of source node (i, k) with weight w: (w*u, w*v, w*h), every node (no land mask).
      auto value = [&](int i, int k, double w, double out[3]) {
        const size_t n = static_cast<size_t>(k - k0) * static_cast<size_t>(ni) + static_cast<size_t>(i - i0);
        out[0] = w * static_cast<double>(U[n]);
        out[1] = w * static_cast<double>(V[n]);
        out[2] = w * static_cast<double>(H[n]);
      };
      interp.sides(value, west, east, south, north);
      writer.write(h.ts[static_cast<size_t>(r)], west, east, south, north);
    }
  } catch (...) {
    for (const auto& f : result.files) std::remove(f.c_str());
    throw;
  }
  if (!o.quiet) {
    fmt::print("boundary-from-sea: target {} ({} x {} nodes), records {}..{} of {} (t = {} .. {} s), units {}\n",
               o.target_grid, interp.m(), interp.l(), first + 1, nt, o.h_file, h.ts[static_cast<size_t>(first)],
               h.ts.back(), o.units);
    for (const auto& f : result.files) fmt::print("  wrote {}\n", f);
  }
  return result;
}

}  // namespace scarp
