// smooth_depth_tool.cpp — the depth_ssl file tool: read, smooth, write a copy with only the depth changed.
#include "smooth_depth_tool.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "../core/grid.hpp"
#include "../core/input_checks.hpp"
#include "../core/netcdf.hpp"
#include "../core/start_up.hpp"

namespace scarp {

namespace fs = std::filesystem;

namespace {

constexpr int kDepthVar = 2;  // variable 3 (C id 2) of a Cliffs grid is the depth

// The input's depth by ID, checked as scarp cliffs checks a master grid (host/grid.cpp): (y, x), float or double,
// finite. Index j*nx + i, m.
std::vector<double> read_depth(const NcFile& f, int nx) {
  if (f.nvars() < 3) throw Error(f.path() + ": no depth variable (variable 3)");
  auto dims = f.var_dims(kDepthVar);
  if (dims.size() != 2 || dims[0] != 1 || dims[1] != 0)
    throw Error(f.path() + ": depth variable '" + f.var_name(kDepthVar) + "' must be stored as (" + f.dim_name(1) +
                ", " + f.dim_name(0) + ")");
  const nc_type t = f.var_type(kDepthVar);
  if (t != NC_FLOAT && t != NC_DOUBLE)
    throw Error(f.path() + ": variable 3 ('" + f.var_name(kDepthVar) + "', depth) must be float or double");
  std::vector<double> depth = f.read_double(kDepthVar);  // float values widen exactly
  for (size_t k = 0; k < depth.size(); ++k)
    if (!std::isfinite(depth[k]))
      throw Error(f.path() + ": depth variable '" + f.var_name(kDepthVar) + "' has a non-finite value at node (" +
                  std::to_string(k % static_cast<size_t>(nx) + 1) + ", " + std::to_string(k / static_cast<size_t>(nx) + 1) +
                  ")");
  reject_fill_values_in_depth(f.path(), depth, nx, f.var_name(kDepthVar), declared_fill_values(f, kDepthVar));
  return depth;
}

std::vector<size_t> var_shape(const NcFile& f, int var) {
  std::vector<size_t> shape;
  for (int d : f.var_dims(var)) shape.push_back(f.dim_len(d));
  return shape;
}

// Writes `out` as a copy of `in` (dimensions, global and variable attributes, every variable with its type and
// values) except for the depth variable, whose values are `depth` (converted to its type by netCDF: rounded to
// nearest when float).
void write_copy(const NcFile& in, NcFile& out, const std::vector<double>& depth) {
  int nunlim = 0;
  in.check(nc_inq_unlimdims(in.id(), &nunlim, nullptr), "cannot read the unlimited dimensions");
  std::vector<int> unlimited(static_cast<size_t>(nunlim));
  if (nunlim > 0) in.check(nc_inq_unlimdims(in.id(), &nunlim, unlimited.data()), "cannot read the unlimited dimensions");

  auto copy_atts = [&](int in_var, int out_var) {
    int natts = 0;
    in.check(nc_inq_varnatts(in.id(), in_var, &natts), "cannot count attributes");
    for (int a = 0; a < natts; ++a) {
      char name[NC_MAX_NAME + 1] = {0};
      in.check(nc_inq_attname(in.id(), in_var, a, name), "cannot read an attribute name");
      out.check(nc_copy_att(in.id(), in_var, name, out.id(), out_var), std::string("cannot copy attribute '") + name + "'");
    }
  };
  for (int d = 0; d < in.ndims(); ++d) {
    bool is_unlimited = false;
    for (int u : unlimited) is_unlimited = is_unlimited || u == d;
    out.def_dim(in.dim_name(d), is_unlimited ? 0 : in.dim_len(d));
  }
  copy_atts(NC_GLOBAL, NC_GLOBAL);
  for (int v = 0; v < in.nvars(); ++v) {
    const nc_type t = in.var_type(v);
    if (t == NC_STRING || t >= NC_FIRSTUSERTYPEID)
      throw Error(in.path() + ": variable '" + in.var_name(v) + "' has a string or user-defined type, which cannot be copied");
    out.def_var(in.var_name(v), t, in.var_dims(v));
    copy_atts(v, v);
  }
  out.enddef();
  for (int v = 0; v < in.nvars(); ++v) {
    const std::vector<size_t> shape = var_shape(in, v), start(shape.size(), 0);
    if (v == kDepthVar) {
      out.write_double(v, start, shape, depth.data());
      continue;
    }
    size_t type_bytes = 0;
    in.check(nc_inq_type(in.id(), in.var_type(v), nullptr, &type_bytes), "cannot read the size of a type");
    const size_t count = value_count(shape);
    if (count == 0 || type_bytes == 0) continue;
    // the values in the variable's own type, bit for bit
    const std::string what = in.path() + ": copying variable '" + in.var_name(v) + "'";
    std::vector<unsigned char> raw(checked_allocation_size(count, type_bytes, what) * type_bytes);
    in.check(nc_get_vara(in.id(), v, start.data(), shape.data(), raw.data()), "cannot read variable '" + in.var_name(v) + "'");
    out.check(nc_put_vara(out.id(), v, start.data(), shape.data(), raw.data()), "cannot write variable '" + in.var_name(v) + "'");
  }
}

bool is_netcdf4(const NcFile& f) {
  int format = 0;
  f.check(nc_inq_format(f.id(), &format), "cannot read the file format");
  return format == NC_FORMAT_NETCDF4 || format == NC_FORMAT_NETCDF4_CLASSIC;
}

// <stem>_ssl.nc, stem = the file name without its directory and a trailing ".nc".
std::string default_output_name(const std::string& input) {
  std::string base = fs::path(input).filename().string();
  if (base.size() > 3 && base.compare(base.size() - 3, 3, ".nc") == 0) base.resize(base.size() - 3);
  return base + "_ssl.nc";
}

}  // namespace

SmoothDepthResult run_smooth_depth(const SmoothDepthOptions& o) {
  const SmoothingOptions& s = o.smoothing;
  if (!(s.ratio >= kSmoothingRatioMin && s.ratio <= kSmoothingRatioMax))
    throw Error(fmt::format("smooth-depth: --ratio {} is outside the range [{}, {}] that depth_ssl allows", s.ratio,
                            kSmoothingRatioMin, kSmoothingRatioMax));
  if (!(s.min_depth > 0) || !std::isfinite(s.min_depth))
    throw Error(fmt::format("smooth-depth: --min-depth {} must be a positive depth in metres", s.min_depth));
  std::error_code ec;
  if (!fs::is_directory(o.outdir, ec))
    throw Error("smooth-depth: output directory '" + o.outdir + "' does not exist");
  const std::string name = o.name.empty() ? default_output_name(o.input) : o.name;
  if (name.find('/') != std::string::npos || name == "." || name == ".." || name.empty())
    throw Error("smooth-depth: --name '" + printable(name) + "' must be a file name in OUTDIR (without '/')");
  const std::string output = (fs::path(o.outdir) / name).string();

  // Input, checked like a scarp cliffs master grid.
  std::vector<double> x, y;
  read_cliffs_lattice(o.input, x, y);
  NcFile in(o.input, NcFile::Mode::read);
  const int nx = static_cast<int>(x.size()), ny = static_cast<int>(y.size());
  const std::vector<double> original = read_depth(in, nx);
  if (fs::exists(output, ec) && fs::equivalent(output, o.input, ec))
    throw Error("smooth-depth: the output " + output + " would overwrite the input; choose another --name or OUTDIR");

  if (!o.quiet)
    fmt::print("smooth-depth: {} ({} x {} nodes), alpha {}, depmin {} m\n", o.input, nx, ny, s.ratio, s.min_depth);
  SmoothDepthResult result;
  result.output = output;
  std::vector<double> depth = original;
  result.report = smooth_depth(depth, nx, ny, s, [&](SmoothingStage stage, const SmoothingPass& p) {
    if (o.quiet) return;
    fmt::print("  {} pass {:2d}: {} adjustments ({} along columns, {} along rows)\n",
               stage == SmoothingStage::open_water ? "open water" : "coastline ", p.number, p.adjustments(),
               p.column_adjustments, p.row_adjustments);
    std::fflush(stdout);
  });
  for (size_t k = 0; k < depth.size(); ++k) result.nodes_changed += depth[k] != original[k];
  auto warn = [&](const char* stage, const std::vector<SmoothingPass>& passes) {
    std::fprintf(stderr, "scarp: warning: %s smoothing did not converge in %d passes (the last one made %ld adjustments)\n",
                 stage, s.max_passes, passes.back().adjustments());
  };
  if (!result.report.open_water_converged()) warn("open-water", result.report.open_water);
  if (!result.report.coastline_converged()) warn("coastline", result.report.coastline);

  // Output: a copy of the input with the new depth; removed again if anything fails.
  try {
    NcFile out(output, is_netcdf4(in) ? NcFile::Mode::create_netcdf4 : NcFile::Mode::create_classic);
    write_copy(in, out, depth);
    out.close();
  } catch (...) {
    std::remove(output.c_str());
    throw;
  }
  if (!o.quiet) fmt::print("smooth-depth: {} nodes changed, wrote {}\n", result.nodes_changed, output);
  return result;
}

}  // namespace scarp
