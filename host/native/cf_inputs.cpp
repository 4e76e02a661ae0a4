// cf_inputs.cpp — grid and initial-field input of `scarp run`, by variable name and CF attributes.
#include "cf_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <tuple>

#include <fmt/format.h>

#include "../core/input_checks.hpp"
#include "../core/parallel.hpp"
#include "../core/start_up.hpp"
#include "../core/netcdf.hpp"

namespace scarp::native {

namespace {

// Standard names and variable names that identify a depth (positive down) or an elevation (positive up).
const std::vector<std::string> kDepthStandardNames = {"sea_floor_depth_below_geoid",
                                                      "sea_floor_depth_below_mean_sea_level",
                                                      "sea_floor_depth_below_sea_level", "sea_floor_depth",
                                                      "sea_floor_depth_below_reference_ellipsoid", "depth"};
const std::vector<std::string> kElevationStandardNames = {"height_above_mean_sea_level", "height_above_geoid",
                                                          "surface_altitude", "altitude",
                                                          "height_above_reference_ellipsoid", "bedrock_altitude"};
const std::vector<std::string> kDepthNames = {"depth", "bathy", "bathymetry", "dep", "h"};
const std::vector<std::string> kElevationNames = {"elevation", "topo", "topography", "z"};

bool contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

// What a coordinate variable's attributes say about it.
struct AxisFacts {
  std::optional<bool> degrees;  // true: longitude/latitude in degrees; false: metres; unset: cannot tell
  char axis = 0;                // 'X', 'Y', 'T' (time) or 0 when the attributes and the name do not say
};

AxisFacts axis_facts(const NcFile& f, int var) {
  AxisFacts a;
  const std::string sn = f.att_text(var, "standard_name"), units = lower(f.att_text(var, "units"));
  const std::string axis = f.att_text(var, "axis");
  if (sn == "longitude" || sn == "grid_longitude") a = {true, 'X'};
  if (sn == "latitude" || sn == "grid_latitude") a = {true, 'Y'};
  if (sn == "projection_x_coordinate") a = {false, 'X'};
  if (sn == "projection_y_coordinate") a = {false, 'Y'};
  for (const char* u : {"degrees_east", "degree_east", "degrees_e", "degree_e", "degreese", "degreee"})
    if (units == u) a = {true, 'X'};
  for (const char* u : {"degrees_north", "degree_north", "degrees_n", "degree_n", "degreesn", "degreen"})
    if (units == u) a = {true, 'Y'};
  if (units == "degrees" || units == "degree") a.degrees = true;
  for (const char* u : {"m", "meter", "meters", "metre", "metres"})
    if (units == u) a.degrees = false;
  if (sn == "time" || units.find(" since ") != std::string::npos) a.axis = 'T';
  if (axis == "X" || axis == "Y" || axis == "T") a.axis = axis[0];
  if (a.axis == 0) {  // the attributes do not say: the usual names do
    const std::string name = lower(f.var_name(var));
    for (const char* x : {"x", "xxx", "lon", "longitude"})
      if (name == x) a.axis = 'X';
    for (const char* y : {"y", "yyy", "lat", "latitude"})
      if (name == y) a.axis = 'Y';
    for (const char* t : {"t", "tim", "time"})
      if (name == t) a.axis = 'T';
  }
  return a;
}

std::string variable_list(const NcFile& f, size_t min_rank) {
  std::string list;
  for (int v = 0; v < f.nvars(); ++v)
    if (f.var_dims(v).size() >= min_rank) list += (list.empty() ? "" : ", ") + f.var_name(v);
  return list.empty() ? "none" : list;
}

std::string dims_text(const NcFile& f, const std::vector<int>& dims) {
  std::string t;
  for (int d : dims) t += (t.empty() ? "" : ", ") + f.dim_name(d);
  return "(" + t + ")";
}

// Reading one NetCDF file named by the case key `file_key`; its errors name the case key and the file.
class CaseInput {
 public:
  CaseInput(const Case& c, std::string key_prefix, const std::string& path)
      : case_(c), prefix_(std::move(key_prefix)), path_(path) {
    if (!input_file_exists(path)) throw in_file("cannot find the file");
    file_ = NcFile(path, NcFile::Mode::read);
  }
  const NcFile& file() const { return file_; }

  // "CASE:LINE: 'PREFIX.file' PATH: MESSAGE"
  CaseError in_file(const std::string& message) const {
    return CaseError(case_.where(prefix_ + ".file") + " " + path_ + ": " + message);
  }
  // "CASE:LINE: 'PREFIX.KEY' MESSAGE (in PATH)"
  CaseError at_key(const std::string& key, const std::string& message) const {
    return CaseError(case_.where(prefix_ + "." + key) + " " + message + " (in " + path_ + ")");
  }

  // The variable named by the case key `key` (value `name`), which must exist.
  int named_variable(const std::string& key, const std::string& name) const {
    const int id = file_.find_var(name);
    if (id < 0)
      throw at_key(key, fmt::format("= \"{}\": no such variable; the file has: {}", name, variable_list(file_, 0)));
    return id;
  }

  // The coordinate variable along dimension `dim`: the one named by the case key `key` (value `name`), or the
  // variable named like the dimension. `role` ("x", "y", "time") is for messages.
  int coordinate(int dim, const std::string& key, const std::string& name, const std::string& role,
                 const std::string& data_variable) const {
    const std::string dim_name = file_.dim_name(dim);
    int id = -1;
    if (!name.empty()) {
      id = named_variable(key, name);
      const auto d = file_.var_dims(id);
      if (d.size() != 1)
        throw at_key(key, fmt::format("= \"{}\" must be 1-D (a coordinate); it has dimensions {}", name,
                                      dims_text(file_, d)));
      if (d[0] != dim)
        throw at_key(key, fmt::format("= \"{}\" runs along '{}', but the {} dimension of '{}' is '{}': '{}' must be "
                                      "stored as (..., y, x)",
                                      name, file_.dim_name(d[0]), role, data_variable, dim_name, data_variable));
    } else {
      id = file_.find_var(dim_name);
      if (id < 0 || file_.var_dims(id) != std::vector<int>{dim})
        throw in_file(fmt::format("no coordinate variable for the {} dimension '{}' of '{}' (a 1-D variable named "
                                  "'{}'); name it with '{}.{}'",
                                  role, dim_name, data_variable, dim_name, prefix_, key));
    }
    require_unpacked_number(id);
    return id;
  }

  void require_unpacked_number(int id) const {
    const nc_type t = file_.var_type(id);
    if (t == NC_CHAR || t == NC_STRING) throw in_file(fmt::format("variable '{}' is not numeric", file_.var_name(id)));
    if (file_.has_att(id, "scale_factor") || file_.has_att(id, "add_offset"))
      throw in_file(fmt::format("variable '{}' is packed (scale_factor/add_offset); unpack it first (e.g. "
                                "ncpdq -U)",
                                file_.var_name(id)));
  }

  // A coordinate's values, which must be finite and strictly increasing.
  std::vector<double> increasing_values(int id) const {
    std::vector<double> v = file_.read_double(id);
    require_coordinate_values(v, path_, file_.var_name(id));
    for (size_t k = 0; k < v.size(); ++k) {
      if (!std::isfinite(v[k]))
        throw in_file(fmt::format("coordinate '{}' has a non-finite value at index {}", file_.var_name(id), k + 1));
      if (k > 0 && !(v[k] > v[k - 1]))
        throw in_file(fmt::format("coordinate '{}' is not strictly increasing (values {} and {}: {} and {})",
                                  file_.var_name(id), k, k + 1, v[k - 1], v[k]));
    }
    return v;
  }

 private:
  const Case& case_;
  std::string prefix_;
  std::string path_;
  NcFile file_;
};

// The depth variable: named by the case, else the first with a known standard_name, else with a known name.
// Sets `elevation` when the variable is positive up.
int find_depth_variable(const CaseInput& in, const GridSpec& g, GridReport& r, bool& elevation) {
  const NcFile& f = in.file();
  int id = -1;
  if (!g.depth_variable.empty()) {
    id = in.named_variable("depth_variable", g.depth_variable);
    r.depth_found_by = "the case";
    elevation = false;
  }
  for (int v = 0; v < f.nvars() && id < 0; ++v) {
    const std::string sn = f.att_text(v, "standard_name");
    if (contains(kDepthStandardNames, sn) || contains(kElevationStandardNames, sn)) {
      id = v;
      elevation = contains(kElevationStandardNames, sn);
      r.depth_found_by = "standard_name '" + sn + "'";
    }
  }
  for (int v = 0; v < f.nvars() && id < 0; ++v) {
    const std::string name = lower(f.var_name(v));
    if (f.var_dims(v).size() >= 2 && (contains(kDepthNames, name) || contains(kElevationNames, name))) {
      id = v;
      elevation = contains(kElevationNames, name);
      r.depth_found_by = "its name";
    }
  }
  if (id < 0)
    throw in.in_file(fmt::format("cannot tell which variable is the depth: none has a standard_name such as "
                                 "sea_floor_depth_below_geoid or height_above_mean_sea_level, or a name such as "
                                 "depth, bathy or elevation; set '{}.depth_variable' to one of: {}",
                                 g.key, variable_list(f, 2)));
  const std::string positive = lower(f.att_text(id, "positive"));
  if (positive == "up" || positive == "down") elevation = positive == "up";
  if (!g.depth_positive.empty()) elevation = g.depth_positive == "up";
  return id;
}

// The places, among a field's dimensions `dims`, of its x, y and (3-D) time axes: a dimension is the one a coordinate
// named in the case runs along, else what its coordinate variable (named like it) says it is (AxisFacts: axis,
// standard_name, units, name); where that does not tell every axis apart, the CF order ((time,) y, x).
struct FieldAxes {
  int x = -1, y = -1, t = -1;  // -1: none (t of a 2-D field)
};
FieldAxes field_axes(const NcFile& f, const FieldSource& s, const std::vector<int>& dims) {
  const int rank = static_cast<int>(dims.size());
  const FieldAxes cf_order{rank - 1, rank - 2, rank == 3 ? 0 : -1};
  FieldAxes found;
  for (int p = 0; p < rank; ++p) {
    const std::vector<int> along = {dims[static_cast<size_t>(p)]};
    auto named_along = [&](const std::string& var) {
      const int id = var.empty() ? -1 : f.find_var(var);
      return id >= 0 && f.var_dims(id) == along;
    };
    char role = 0;
    if (named_along(s.x_variable)) role = 'X';
    else if (named_along(s.y_variable)) role = 'Y';
    else if (named_along(s.time_variable)) role = 'T';
    else if (const int id = f.find_var(f.dim_name(along[0])); id >= 0 && f.var_dims(id) == along)
      role = axis_facts(f, id).axis;
    int* slot = role == 'X' ? &found.x : role == 'Y' ? &found.y : role == 'T' ? &found.t : nullptr;
    if (!slot || *slot >= 0) return cf_order;  // a dimension that says nothing, or two that say the same
    *slot = p;
  }
  if (found.x < 0 || found.y < 0 || (rank == 3) != (found.t >= 0)) return cf_order;
  return found;
}

// A slab read in the file's order of the dimensions (counts `count`, 1 along time) as (y, x), x fastest.
std::vector<float> in_y_x_order(const std::vector<float>& slab, const std::vector<size_t>& count, const FieldAxes& ax) {
  const size_t rank = count.size();
  std::vector<size_t> stride(rank, 1);
  for (size_t p = rank - 1; p > 0; --p) stride[p - 1] = stride[p] * count[p];
  const size_t nx = count[static_cast<size_t>(ax.x)], ny = count[static_cast<size_t>(ax.y)];
  const size_t sx = stride[static_cast<size_t>(ax.x)], sy = stride[static_cast<size_t>(ax.y)];
  std::vector<float> out(nx * ny);
  for (size_t j = 0; j < ny; ++j)
    for (size_t i = 0; i < nx; ++i) out[j * nx + i] = slab[j * sy + i * sx];
  return out;
}

}  // namespace

Grid read_grid_file(const GridSpec& g, const Case& c, GridReport& r, const HeldNodes& held) {
  try {
    CaseInput in(c, g.key, g.file);
    const NcFile& f = in.file();
    bool elevation = false;
    const int depth_id = find_depth_variable(in, g, r, elevation);
    r.depth_variable = f.var_name(depth_id);
    r.depth_is_elevation = elevation;
    in.require_unpacked_number(depth_id);
    const std::vector<int> dims = f.var_dims(depth_id);
    if (dims.size() != 2)
      throw in.in_file(fmt::format("depth variable '{}' must have 2 dimensions (y, x); it has {} {}", r.depth_variable,
                                   dims.size(), dims_text(f, dims)));
    const int x_id = in.coordinate(dims[1], "x_variable", g.x_variable, "x (last)", r.depth_variable);
    const int y_id = in.coordinate(dims[0], "y_variable", g.y_variable, "y (first)", r.depth_variable);
    r.x_variable = f.var_name(x_id);
    r.y_variable = f.var_name(y_id);
    const AxisFacts xf = axis_facts(f, x_id), yf = axis_facts(f, y_id);
    if (xf.axis == 'Y' || yf.axis == 'X')
      throw in.in_file(fmt::format("depth variable '{}' must be stored as (y, x); it is stored as {}",
                                   r.depth_variable, dims_text(f, dims)));

    Grid grid;
    grid.path = g.file;
    grid.x = in.increasing_values(x_id);
    grid.y = in.increasing_values(y_id);
    grid.nx = static_cast<int>(grid.x.size());
    grid.ny = static_cast<int>(grid.y.size());
    if (grid.nx <= 2 && grid.ny <= 2)
      throw in.in_file(fmt::format("the grid ({} x {} nodes) has no sweep direction: it needs 3 nodes or more along x "
                                   "or y",
                                   grid.nx, grid.ny));
    if (!g.coordinates.empty()) {
      grid.spherical = g.coordinates == "spherical";
      r.coordinates_from = "the case";
    } else if (xf.degrees) {
      grid.spherical = *xf.degrees;
      r.coordinates_from = fmt::format("the attributes of '{}'", r.x_variable);
    } else {
      throw in.in_file(fmt::format("cannot tell whether coordinate '{}' is in metres or degrees (units \"{}\"); set "
                                   "'{}.coordinates' to \"cartesian\" or \"spherical\"",
                                   r.x_variable, f.att_text(x_id, "units"), g.key));
    }

    // An MPI run: the depth of this rank's held nodes only (a read error of one rank's hyperslab ends every rank
    // here, before the combined checks below: collective()).
    if (held) grid.block = held(grid.nx, grid.ny);
    const NodeRect h = grid.held();
    collective([&] {
      grid.dep = f.read_double(depth_id, {static_cast<size_t>(h.j0), static_cast<size_t>(h.i0)},
                               {static_cast<size_t>(h.ny), static_cast<size_t>(h.nx)});  // float values widen exactly
    });
    // The first non-finite depth (whole-grid index), of every rank's held nodes (their union is the grid).
    long long bad = -1;
    for (size_t k = 0; k < grid.dep.size() && bad < 0; ++k)
      if (!std::isfinite(grid.dep[k]))
        bad = static_cast<long long>(grid.at(h.i0 + static_cast<int>(k % static_cast<size_t>(h.nx)),
                                             h.j0 + static_cast<int>(k / static_cast<size_t>(h.nx))));
    ranks::FirstBad first{bad, bad >= 0 ? grid.dep[grid.held_at(static_cast<int>(bad % grid.nx),
                                                                 static_cast<int>(bad / grid.nx))]
                                        : 0.0};
    if (grid.block) first = ranks::first_bad(first.index, first.value);
    if (first.index >= 0) {
      const size_t k = static_cast<size_t>(first.index), nx = grid.x.size();
      throw in.in_file(fmt::format("depth variable '{}' has a non-finite value ({}) at node ({}, {}) (x = {}, y = {}): "
                                   "every node needs a depth",
                                   r.depth_variable, first.value, k % nx + 1, k / nx + 1, grid.x[k % nx], grid.y[k / nx]));
    }
    reject_fill_values_in_depth(grid, r.depth_variable, declared_fill_values(f, depth_id));
    if (elevation)
      for (double& d : grid.dep) d = -d;

    if (!g.zeta_variable.empty()) {
      const int z_id = in.named_variable("zeta_variable", g.zeta_variable);
      in.require_unpacked_number(z_id);
      std::vector<double> zeta = f.read_double(z_id);
      if (grid.ny <= 2 || zeta.size() != static_cast<size_t>(grid.ny))
        throw in.at_key("zeta_variable", fmt::format("= \"{}\" needs one value per row of a grid of more than 2 rows "
                                                     "({} values, {} rows)",
                                                     g.zeta_variable, zeta.size(), grid.ny));
      grid.zeta_override = zeta;
    }
    return grid;
  } catch (const CaseError&) {
    throw;
  } catch (const Error& e) {
    throw CaseError(c.where(g.key + ".file") + " " + e.what());
  }
}

Grid read_depth_box(const Grid& grid, const GridReport& r, const NodeRect& box) {
  Grid part;
  part.path = grid.path;
  part.nx = grid.nx;
  part.ny = grid.ny;
  part.x = grid.x;
  part.y = grid.y;
  part.spherical = grid.spherical;
  part.block = box;
  collective([&] {
    const NcFile f(grid.path, NcFile::Mode::read);
    const int id = f.find_var(r.depth_variable);
    if (id < 0) throw Error(fmt::format("{}: no variable '{}'", grid.path, r.depth_variable));
    part.dep = f.read_double(id, {static_cast<size_t>(box.j0), static_cast<size_t>(box.i0)},
                             {static_cast<size_t>(box.ny), static_cast<size_t>(box.nx)});
  });
  if (r.depth_is_elevation)
    for (double& d : part.dep) d = -d;
  return part;
}

namespace {

// The values (float32, in (y, x) order) of the source nodes of rectangle r of a field (its axes `ax` among its
// `rank` dimensions; `start` gives the record along time) from the file; none for an empty rectangle.
std::vector<float> read_source_rect(const NcFile& f, int id, const FieldAxes& ax, std::vector<size_t> start,
                                    const NodeRect& r) {
  if (r.size() == 0) return {};
  std::vector<size_t> count(start.size(), 1);
  start[static_cast<size_t>(ax.x)] = static_cast<size_t>(r.i0);
  start[static_cast<size_t>(ax.y)] = static_cast<size_t>(r.j0);
  count[static_cast<size_t>(ax.x)] = static_cast<size_t>(r.nx);
  count[static_cast<size_t>(ax.y)] = static_cast<size_t>(r.ny);
  return in_y_x_order(f.read_float(id, start, count), count, ax);
}

}  // namespace

InitialSource read_initial_source(const FieldSource& s, const Case& c, std::optional<double> t_start,
                                  bool grid_spherical, const std::vector<const Grid*>& grids) {
  try {
    CaseInput in(c, s.key, s.file);
    const NcFile& f = in.file();
    int id = -1;
    if (!s.variable.empty()) {
      id = in.named_variable("variable", s.variable);
    } else {
      std::vector<int> candidates;
      for (int v = 0; v < f.nvars(); ++v) {
        const size_t rank = f.var_dims(v).size();
        if (rank == 2 || rank == 3) candidates.push_back(v);
      }
      if (candidates.size() != 1)
        throw in.in_file(fmt::format("{} 2-D or 3-D variables: name the field with '{}.variable' (variables: {})",
                                     candidates.empty() ? "no" : "several", s.key, variable_list(f, 2)));
      id = candidates.front();
    }
    InitialSource src;
    src.variable = f.var_name(id);
    in.require_unpacked_number(id);
    const std::vector<int> dims = f.var_dims(id);
    if (dims.size() != 2 && dims.size() != 3)
      throw in.in_file(fmt::format("variable '{}' must be stored as (y, x) or (time, y, x); it has dimensions {}",
                                   src.variable, dims_text(f, dims)));
    const size_t rank = dims.size();
    const FieldAxes ax = field_axes(f, s, dims);
    const int x_id = in.coordinate(dims[ax.x], "x_variable", s.x_variable, "x", src.variable);
    const int y_id = in.coordinate(dims[ax.y], "y_variable", s.y_variable, "y", src.variable);
    src.lattice.xs = in.increasing_values(x_id);
    src.lattice.ys = in.increasing_values(y_id);
    const size_t nx = src.lattice.xs.size(), ny = src.lattice.ys.size();
    if (!((nx > 2 && ny > 2) || (ny == 1 && nx > 2) || (nx == 1 && ny > 2)))
      throw in.in_file(fmt::format("variable '{}' is given on {} x {} points: a field needs 3 points or more along "
                                   "each axis it varies along (x, y or both)",
                                   src.variable, nx, ny));
    const AxisFacts xf = axis_facts(f, x_id);
    if (xf.degrees && *xf.degrees != grid_spherical)
      throw in.in_file(fmt::format("coordinate '{}' is in {} but the grid's are in {}", f.var_name(x_id),
                                   *xf.degrees ? "degrees" : "metres", grid_spherical ? "degrees" : "metres"));
    std::vector<size_t> start(rank, 0);  // in the file's order of the dimensions
    if (rank == 3) {
      const int t_id = in.coordinate(dims[ax.t], "time_variable", s.time_variable, "time", src.variable);
      src.times = in.increasing_values(t_id);
      if (src.times.empty()) throw in.in_file(fmt::format("variable '{}' has no time records", src.variable));
      src.record = t_start ? locate(src.times, *t_start).ip : 0;  // §4.1, the left bracket (quirk 7)
      src.record = std::clamp(src.record, 0, static_cast<int>(src.times.size()) - 1);
      start[static_cast<size_t>(ax.t)] = static_cast<size_t>(src.record);
    }
    src.lattice.ts = src.times;
    src.lattice.record = src.record;
    std::vector<float> fills;
    for (double v : declared_fill_values(f, id)) fills.push_back(static_cast<float>(v));
    const bool nan_is_fill = std::any_of(fills.begin(), fills.end(), [](float v) { return std::isnan(v); });
    auto value_of = [&](float v) {  // a checked value as used: no data is no deformation, no velocity
      const bool fill = std::isnan(v) || std::find(fills.begin(), fills.end(), v) != fills.end();
      const double value = static_cast<double>(v);
      return (fill || value < kMissingBelow) ? 0.0 : value;
    };

    // What is read: for the checks and the log's figures, a band of the field's rows (every row in one process, one
    // band per rank in an MPI run); for each grid, the nodes its held nodes interpolate from (taken from the band
    // when it holds them). A read error of one rank ends every rank here, before the combined checks (collective()).
    const bool split = std::any_of(grids.begin(), grids.end(), [](const Grid* g) { return g->block.has_value(); });
    const size_t n = split ? static_cast<size_t>(ranks::size()) : 1, me = split ? static_cast<size_t>(ranks::rank()) : 0;
    const NodeRect band{0, static_cast<int>(ny * me / n), static_cast<int>(nx),
                        static_cast<int>(ny * (me + 1) / n - ny * me / n)};
    std::vector<float> band_values;
    std::vector<std::vector<float>> own(grids.size());  // a grid's nodes outside the band, read for it alone
    for (const Grid* g : grids) src.parts.push_back({source_box(src.lattice, *g), {}});
    collective([&] {
      band_values = read_source_rect(f, id, ax, start, band);
      for (size_t k = 0; k < grids.size(); ++k)
        if (!rect_contains(band, src.parts[k].box)) own[k] = read_source_rect(f, id, ax, start, src.parts[k].box);
    });
    // The first bad value in the field's (y, x) order, and the figures, over every rank's band.
    long long bad = -1;
    double bad_value = 0, lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < band_values.size(); ++k) {
      const float v = band_values[k];
      if ((std::isnan(v) && !nan_is_fill) || std::isinf(v)) {
        bad = static_cast<long long>(static_cast<size_t>(band.j0) * nx + k);
        bad_value = static_cast<double>(v);
        break;
      }
      const double value = value_of(v);
      if (value < lo) lo = value;
      if (value > hi) hi = value;
    }
    ranks::FirstBad first{bad, bad_value};
    if (split) {
      first = ranks::first_bad(bad, bad_value);
      std::tie(lo, hi) = ranks::min_max(lo, hi);
    }
    if (first.index >= 0) {
      const size_t k = static_cast<size_t>(first.index);
      if (std::isnan(first.value))
        throw in.in_file(fmt::format("variable '{}' has a NaN at point ({}, {}) and no _FillValue NaN", src.variable,
                                     k % nx + 1, k / nx + 1));
      throw in.in_file(fmt::format("variable '{}' has a non-finite value ({}) at point ({}, {})", src.variable,
                                   static_cast<float>(first.value), k % nx + 1, k / nx + 1));
    }
    src.min = lo;
    src.max = hi;
    for (size_t k = 0; k < grids.size(); ++k) {
      InitialSource::Part& part = src.parts[k];
      const bool from_band = own[k].empty();
      const std::vector<float>& from = from_band ? band_values : own[k];
      const NodeRect r = from_band ? band : part.box;
      part.values.resize(part.box.size());
      for (int j = 0; j < part.box.ny; ++j)
        for (int i = 0; i < part.box.nx; ++i)
          part.values[static_cast<size_t>(j) * static_cast<size_t>(part.box.nx) + static_cast<size_t>(i)] =
              value_of(from[static_cast<size_t>(part.box.j0 + j - r.j0) * static_cast<size_t>(r.nx) +
                            static_cast<size_t>(part.box.i0 + i - r.i0)]);
    }
    return src;
  } catch (const CaseError&) {
    throw;
  } catch (const Error& e) {
    throw CaseError(c.where(s.key + ".file") + " " + e.what());
  }
}

}  // namespace scarp::native
