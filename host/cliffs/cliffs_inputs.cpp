// cliffs_inputs.cpp — Cliffs' initial-condition files (docs/scheme.md §4.1).
#include "cliffs_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "../../backends/error.hpp"
#include "../core/input_checks.hpp"
#include "../core/netcdf.hpp"

namespace scarp {

// ---- Initial conditions -------------------------------------------------------------------------------

namespace {

struct SourceLayout {
  int tdim = -1, xdim = -1, ydim = -1;
  size_t nt = 0, nx = 0, ny = 0;
};

SourceLayout read_layout(const NcFile& f) {
  SourceLayout L;
  L.tdim = find_by_prefix(f, true, {"tim"});
  L.xdim = find_by_prefix(f, true, {"xxx", "lon"});
  L.ydim = find_by_prefix(f, true, {"yyy", "lat"});
  if (L.tdim < 0) throw Error(f.path() + ": no time dimension (a dimension named tim...)");
  if (L.xdim < 0) throw Error(f.path() + ": no x dimension (a dimension named xxx... or lon...)");
  if (L.ydim < 0) throw Error(f.path() + ": no y dimension (a dimension named yyy... or lat...)");
  L.nt = f.dim_len(L.tdim);
  L.nx = f.dim_len(L.xdim);
  L.ny = f.dim_len(L.ydim);
  if (L.nt < 1) throw Error(f.path() + ": the time dimension '" + f.dim_name(L.tdim) + "' has no records");
  return L;
}

IcField read_ic_field(const std::string& path, const SourceLayout& primary, int record) {
  NcFile f(path, NcFile::Mode::read);
  SourceLayout L = read_layout(f);
  if (L.nx != primary.nx || L.ny != primary.ny || L.nt != primary.nt)
    throw Error(path + ": its lattice (" + std::to_string(L.nx) + " x " + std::to_string(L.ny) + " x " +
                std::to_string(L.nt) + ") differs from the primary IC file's");
  const int var = f.nvars() - 1;
  auto dims = f.var_dims(var);
  if (dims.size() != 3 || dims[0] != L.tdim || dims[1] != L.ydim || dims[2] != L.xdim)
    throw Error(path + ": data variable '" + f.var_name(var) + "' must be stored as (time, y, x)");
  nc_type t = f.var_type(var);
  if (t == NC_CHAR || t == NC_STRING)
    throw Error(path + ": data variable '" + f.var_name(var) + "' is not numeric");
  auto slab = f.read_float(var, {static_cast<size_t>(record), 0, 0}, {1, L.ny, L.nx});  // through float32
  IcField field;
  field.path = path;
  field.values.resize(slab.size());
  for (size_t k = 0; k < slab.size(); ++k) {
    double v = static_cast<double>(slab[k]);
    if (!std::isfinite(v))
      throw Error(path + ": data variable '" + f.var_name(var) + "' has non-finite values (NaN or Inf)");
    field.values[k] = v < kMissingBelow ? 0.0 : v;
  }
  return field;
}

void min_max(const std::optional<IcField>& f, double& mx, double& mn) {
  if (!f) return;
  mx = *std::max_element(f->values.begin(), f->values.end());
  mn = *std::min_element(f->values.begin(), f->values.end());
}

}  // namespace

std::optional<InitialConditions> read_initial_conditions(const std::string& base, std::optional<double> t_start) {
  const std::string ph = base + "_h.nc", pu = base + "_u.nc", pv = base + "_v.nc";
  const bool has_h = input_file_exists(ph), has_u = input_file_exists(pu), has_v = input_file_exists(pv);
  if (!has_h && !has_u && !has_v) return std::nullopt;
  InitialConditions ic;
  ic.primary = has_h ? ph : has_u ? pu : pv;
  SourceLayout L;
  {
    NcFile f(ic.primary, NcFile::Mode::read);
    L = read_layout(f);
    ic.xs = read_coordinate(f, {"xxx", "lon"}, L.nx, "x coordinate");
    ic.ys = read_coordinate(f, {"yyy", "lat"}, L.ny, "y coordinate");
    ic.ts = read_coordinate(f, {"tim"}, L.nt, "time");
  }
  // Record: the first one without boundary input; else the left bracket of the boundary start time, which
  // picks the previous record on an exact match (docs/scheme.md §4.1, quirk 7).
  ic.record = t_start ? locate(ic.ts, *t_start).ip : 0;
  if (has_h) ic.h = read_ic_field(ph, L, ic.record);
  if (has_u) ic.u = read_ic_field(pu, L, ic.record);
  if (has_v) ic.v = read_ic_field(pv, L, ic.record);
  min_max(ic.u, ic.max_u, ic.min_u);
  min_max(ic.v, ic.max_v, ic.min_v);
  min_max(ic.h, ic.max_h, ic.min_h);
  return ic;
}

}  // namespace scarp
