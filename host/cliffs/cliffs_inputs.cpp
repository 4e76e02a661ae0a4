// cliffs_inputs.cpp — Cliffs' initial-condition files (docs/scheme.md §4.1).
#include "cliffs_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

#include "../../backends/error.hpp"
#include "../core/input_checks.hpp"
#include "../core/netcdf.hpp"
#include "../core/parallel.hpp"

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

// One field's log figures (docs/scheme.md §9.4) over the whole field.
struct FieldFigures {
  double max = -INFINITY, min = INFINITY;
};

// The record's values of the field in `path` (through float32; below -1e10 -> 0) for the source nodes `box`. The
// check of finite values and the figures cover the whole field: with `split`, each rank reads its band of the
// field's rows for them and the answers are combined over the ranks (a collective call; every rank reads the
// same file), so that no rank reads the whole field.
IcField read_ic_field(const std::string& path, const SourceLayout& primary, int record, const NodeRect& box, bool split,
                      FieldFigures& figures) {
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
  auto value_of = [](float v) { return static_cast<double>(v) < kMissingBelow ? 0.0 : static_cast<double>(v); };
  // The check and the figures: this rank's band of rows (all of them without split).
  const size_t n = split ? static_cast<size_t>(ranks::size()) : 1, r = split ? static_cast<size_t>(ranks::rank()) : 0;
  const size_t row0 = L.ny * r / n, row1 = L.ny * (r + 1) / n;
  // A read error of one rank's part ends every rank here, before the combined check (collective()).
  std::vector<float> band, slab;
  collective([&] {
    band = f.read_float(var, {static_cast<size_t>(record), row0, 0}, {1, row1 - row0, L.nx});
    slab = f.read_float(var, {static_cast<size_t>(record), static_cast<size_t>(box.j0), static_cast<size_t>(box.i0)},
                        {1, static_cast<size_t>(box.ny), static_cast<size_t>(box.nx)});
  });
  bool finite = true;
  for (float v : band) {
    if (!std::isfinite(v)) {
      finite = false;
      break;
    }
    figures.max = std::max(figures.max, value_of(v));
    figures.min = std::min(figures.min, value_of(v));
  }
  std::vector<float>().swap(band);  // before the values are widened: the start-up's peak holds one of them
  if (split) {
    finite = !ranks::any(!finite);
    figures.max = ranks::max(figures.max);
    figures.min = -ranks::max(-figures.min);
  }
  if (!finite) throw Error(path + ": data variable '" + f.var_name(var) + "' has non-finite values (NaN or Inf)");
  IcField field;
  field.path = path;
  field.box = box;
  field.values.resize(slab.size());
  for (size_t k = 0; k < slab.size(); ++k) field.values[k] = value_of(slab[k]);
  return field;
}

}  // namespace

std::optional<InitialConditions> read_initial_conditions(const std::string& base, std::optional<double> t_start,
                                                         const Grid* grid) {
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
  // What is read: the part the grid's held nodes interpolate from, or the whole lattice.
  const NodeRect box = grid ? source_box(ic, *grid) : NodeRect{0, 0, static_cast<int>(L.nx), static_cast<int>(L.ny)};
  const bool split = grid && grid->block;
  FieldFigures h, u, v;
  if (has_h) ic.h = read_ic_field(ph, L, ic.record, box, split, h);
  if (has_u) ic.u = read_ic_field(pu, L, ic.record, box, split, u);
  if (has_v) ic.v = read_ic_field(pv, L, ic.record, box, split, v);
  if (has_u) std::tie(ic.max_u, ic.min_u) = std::make_pair(u.max, u.min);
  if (has_v) std::tie(ic.max_v, ic.min_v) = std::make_pair(v.max, v.min);
  if (has_h) std::tie(ic.max_h, ic.min_h) = std::make_pair(h.max, h.min);
  return ic;
}

}  // namespace scarp
