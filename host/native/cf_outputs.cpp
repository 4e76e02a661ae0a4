// cf_outputs.cpp — CF-1.8 NetCDF-4 writers of `scarp run`.
#include "cf_outputs.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "../../kernels/portable.h"
#include "../core/parallel.hpp"
#include "../core/solver.hpp"
#include "../core/run_log.hpp"
#include "../core/start_up.hpp"

namespace scarp::native {

namespace {

// At most 256 Ki values per chunk of a field (1 MiB of float, HDF5's default chunk cache: a chunk that fits it is
// read and written through it), in bands of whole rows. Small chunks also keep the buffers of MPI's parallel
// compressed writes small: HDF5 holds whole chunks on the ranks that write them, and with chunks of up to
// 4 Mi values a grid of up to 2048 x 2048 was one chunk, held whole (perf/RESULTS.md "MPI").
constexpr size_t kMaxChunkValues = size_t{1} << 18;
constexpr size_t kTimeChunk = 1024;                   // records per chunk of a time series

// A new NetCDF-4 file with the global attributes every scarp output has; created by every rank together if
// `parallel` (block mode: the attributes must then be the same on every rank). The history line holds a clock
// reading, which may differ between ranks: rank 0's is written; the rest of cf comes from the case.
NcFile create_cf_file(const std::string& path, const CfContext& cf, const std::string& what, bool parallel = false) {
  std::string history = cf.history;
  if (parallel) ranks::broadcast(history);
  NcFile f(path, parallel ? NcFile::Mode::create_netcdf4_parallel : NcFile::Mode::create_netcdf4);
  f.put_att(NC_GLOBAL, "Conventions", "CF-1.8");
  f.put_att(NC_GLOBAL, "title", cf.title.empty() ? what : cf.title + ": " + what);
  f.put_att(NC_GLOBAL, "source", std::string("scarp ") + SCARP_VERSION +
                                     " (the Cliffs tsunami model: VTCS-2 on Riemann invariants, moving shoreline)");
  f.put_att(NC_GLOBAL, "history", history);
  f.put_att(NC_GLOBAL, "scarp_case_file", cf.case_file);
  f.put_att(NC_GLOBAL, "references", "E. Tolkova (2014), Cliffs; scarp docs/scheme.md");
  f.put_att(NC_GLOBAL, "comment", "NaN (the _FillValue) marks dry nodes, or nodes never wet in the maxima");
  return f;
}

// Rank 0's part of a 1-D variable that rank 0 alone writes in block mode: n values from `first`, and a zero count
// (every rank takes part in a parallel file's collective writes) on the other ranks.
struct RootSlab {
  std::vector<size_t> start, count;
  RootSlab(bool root, size_t first, size_t n) : start{root ? first : 0}, count{root ? n : 0} {}
};

// Standard attributes of a data variable.
struct FieldAttributes {
  const char* standard_name;  // nullptr: none fits
  const char* long_name;
  const char* units;
  const char* cell_methods;   // nullptr: none
};

// A compressed variable with a NaN _FillValue and its attributes.
int define_field(NcFile& f, const std::string& name, nc_type type, const std::vector<int>& dims,
                 const std::vector<size_t>& chunks, const FieldAttributes& a, const CfContext& cf,
                 const std::string& coordinates = "") {
  const int id = f.def_var(name, type, dims);
  f.def_var_chunking(id, chunks);
  if (cf.deflate_level > 0) f.def_var_deflate(id, cf.deflate_level);
  f.def_var_fill(id, NAN);
  if (a.standard_name) f.put_att(id, "standard_name", a.standard_name);
  f.put_att(id, "long_name", a.long_name);
  f.put_att(id, "units", a.units);
  if (a.cell_methods) f.put_att(id, "cell_methods", a.cell_methods);
  if (!coordinates.empty()) f.put_att(id, "coordinates", coordinates);
  return id;
}

// The x and y coordinate variables of a (subsampled) lattice: x, y in metres or lon, lat in degrees.
struct Axes {
  int xdim = -1, ydim = -1, xvar = -1, yvar = -1;
  std::vector<double> xs, ys;  // values kept
  // root: this process writes them (the others of a parallel file take part with a zero count).
  void write(NcFile& f, bool root = true) const {
    const RootSlab x(root, 0, xs.size()), y(root, 0, ys.size());
    f.write_double(xvar, x.start, x.count, xs.data());
    f.write_double(yvar, y.start, y.count, ys.data());
  }
};

void describe_coordinate(NcFile& f, int var, bool spherical, bool is_x) {
  if (spherical) {
    f.put_att(var, "standard_name", is_x ? "longitude" : "latitude");
    f.put_att(var, "long_name", is_x ? "longitude" : "latitude");
    f.put_att(var, "units", is_x ? "degrees_east" : "degrees_north");
  } else {
    f.put_att(var, "standard_name", is_x ? "projection_x_coordinate" : "projection_y_coordinate");
    f.put_att(var, "long_name", is_x ? "x (Cartesian)" : "y (Cartesian)");
    f.put_att(var, "units", "m");
  }
}

const char* x_name(const Grid& g) { return g.spherical ? "lon" : "x"; }
const char* y_name(const Grid& g) { return g.spherical ? "lat" : "y"; }

Axes define_axes(NcFile& f, const Grid& g, const std::vector<int>& is, const std::vector<int>& js) {
  Axes a;
  for (int i : is) a.xs.push_back(g.x[static_cast<size_t>(i)]);
  for (int j : js) a.ys.push_back(g.y[static_cast<size_t>(j)]);
  a.xdim = f.def_dim(x_name(g), a.xs.size());
  a.ydim = f.def_dim(y_name(g), a.ys.size());
  a.xvar = f.def_var(x_name(g), NC_DOUBLE, {a.xdim});
  a.yvar = f.def_var(y_name(g), NC_DOUBLE, {a.ydim});
  describe_coordinate(f, a.xvar, g.spherical, true);
  describe_coordinate(f, a.yvar, g.spherical, false);
  f.put_att(a.xvar, "axis", "X");
  f.put_att(a.yvar, "axis", "Y");
  return a;
}

int define_time(NcFile& f, int dim, const CfContext& cf) {
  const int t = f.def_var("time", NC_DOUBLE, {dim});
  f.def_var_chunking(t, {kTimeChunk});
  f.put_att(t, "standard_name", "time");
  f.put_att(t, "long_name", "model time");
  f.put_att(t, "units", cf.time_units());
  f.put_att(t, "calendar", "standard");
  f.put_att(t, "axis", "T");
  return t;
}

std::vector<int> every(int n, long step) {
  std::vector<int> k;
  for (int i = 0; i < n; i += static_cast<int>(step)) k.push_back(i);
  return k;
}


const FieldAttributes kEta = {"sea_surface_height_above_geoid",
                              "water surface elevation eta above the still-water datum", "m", nullptr};
FieldAttributes velocity(const Grid& g, bool is_u) {
  if (g.spherical)
    return {is_u ? "eastward_sea_water_velocity" : "northward_sea_water_velocity",
            is_u ? "depth-averaged eastward velocity" : "depth-averaged northward velocity", "m s-1", nullptr};
  return {is_u ? "sea_water_x_velocity" : "sea_water_y_velocity",
          is_u ? "depth-averaged velocity along x" : "depth-averaged velocity along y", "m s-1", nullptr};
}

// The id of variable `name` of an earlier output (a resumed run), of `records` records or more along dimension
// `time_axis`; throws Error if it is not there or shorter.
int earlier_variable(const NcFile& f, const std::string& name, size_t time_axis, size_t records) {
  const int id = f.find_var(name);
  const std::vector<int> dims = id < 0 ? std::vector<int>{} : f.var_dims(id);
  if (dims.size() <= time_axis)
    throw Error(f.path() + ": variable '" + name + "' is missing: not an output of this case");
  const size_t n = f.dim_len(dims[time_axis]);
  if (n < records)
    throw Error(fmt::format("{}: variable '{}' has {} records, the checkpoint counts {}: the file was damaged or "
                            "replaced after the checkpoint",
                            f.path(), name, n, records));
  return id;
}

}  // namespace

CfContext cf_context(const Case& c, const std::string& command) {
  CfContext cf;
  cf.event_start = c.event_start;
  cf.title = c.title;
  cf.case_file = c.path;
  cf.history = local_time_text() + ": scarp " + command + " " + c.path;
  cf.deflate_level = c.output.deflate_level;
  return cf;
}

void write_deformation_file(const std::string& path, const Grid& grid, const GridDeformation& d, const CfContext& cf) {
  NcFile f = create_cf_file(path, cf, "sea-floor deformation of the [source] faults");
  f.put_att(NC_GLOBAL, "comment", "Okada (1985) surface displacement of the case's rectangular subfaults, summed "
                                  "(docs/case-file.md, [source])");
  const Axes axes = define_axes(f, grid, every(grid.nx, 1), every(grid.ny, 1));
  const std::vector<int> dims = {axes.ydim, axes.xdim};
  const size_t nx = static_cast<size_t>(grid.nx), ny = static_cast<size_t>(grid.ny);
  const std::vector<size_t> chunks = {std::max<size_t>(1, std::min(ny, kMaxChunkValues / nx)), nx};
  const struct {
    const char* name;
    FieldAttributes a;
    const std::vector<double>* values;
  } fields[] = {
      {"uz", {nullptr, "vertical displacement of the sea floor (Okada), up", "m", nullptr}, &d.uz},
      {"ux", {nullptr, grid.spherical ? "eastward displacement (Okada)" : "displacement along x (Okada)", "m", nullptr},
       &d.ux},
      {"uy", {nullptr, grid.spherical ? "northward displacement (Okada)" : "displacement along y (Okada)", "m", nullptr},
       &d.uy},
      {"horizontal_term",
       {nullptr, "uplift by the horizontal displacement of the slope, ux dd/dx + uy dd/dy (Tanioka and Satake 1996)",
        "m", nullptr},
       &d.horizontal_term},
      {"bottom_uplift", {nullptr, "uplift of the sea floor: uz + horizontal_term, as applied", "m", nullptr},
       &d.bottom_uplift},
      {"surface_uplift",
       {nullptr, "initial sea-surface displacement: bottom_uplift, Kajiura-filtered if asked for, as applied", "m",
        nullptr},
       &d.surface_uplift},
  };
  std::vector<int> ids;
  for (const auto& field : fields) ids.push_back(define_field(f, field.name, NC_DOUBLE, dims, chunks, field.a, cf));
  f.enddef();
  axes.write(f);
  for (size_t k = 0; k < ids.size(); ++k) f.write_double(ids[k], {0, 0}, {ny, nx}, fields[k].values->data());
  f.close();
}

// ---- Frames ---------------------------------------------------------------------------------------------

CfFramesWriter::CfFramesWriter(const std::string& path, const Grid& grid, const std::vector<std::string>& variables,
                               long subsample_x, long subsample_y, const CfContext& cf, const BlockExchange* block)
    : is_(every(grid.nx, grid.nx <= 2 ? 1 : subsample_x)), js_(every(grid.ny, grid.ny <= 2 ? 1 : subsample_y)),
      block_(OutputBlock::of(block, grid)), kept_(kept_block(block_.owned, is_, js_)),
      root_(!block || block->rank() == 0), file_(create_cf_file(path, cf, "sea-state frames", block != nullptr)) {
  const Axes axes = define_axes(file_, grid, is_, js_);
  const int tdim = file_.def_dim("time", 0);
  time_var_ = define_time(file_, tdim, cf);
  const size_t nxs = is_.size(), nys = js_.size();
  const std::vector<size_t> chunks = {1, std::max<size_t>(1, std::min(nys, kMaxChunkValues / nxs)), nxs};
  const std::vector<int> dims = {tdim, axes.ydim, axes.xdim};
  for (const auto& v : variables) {
    if (v == "eta") eta_var_ = define_field(file_, "eta", NC_FLOAT, dims, chunks, kEta, cf);
    if (v == "u") u_var_ = define_field(file_, "u", NC_FLOAT, dims, chunks, velocity(grid, true), cf);
    if (v == "v") v_var_ = define_field(file_, "v", NC_FLOAT, dims, chunks, velocity(grid, false), cf);
  }
  const bool one_line = grid.nx == 1 || grid.ny == 1;
  volume_var_ = define_field(file_, "water_volume", NC_DOUBLE, {tdim}, {kTimeChunk},
                             {nullptr, "total water volume: sum of flow depth times node area over wet nodes",
                              one_line ? "m2" : "m3", nullptr},
                             cf);
  if (one_line) file_.put_att(volume_var_, "comment", "per metre of width: the grid has one row or column");
  file_.enddef();
  file_.set_collective_access();
  axes.write(file_, root_);
}

std::vector<size_t> CfFramesWriter::frame_start(size_t record) const {
  const std::vector<size_t> yx = kept_.start();
  return {record, yx[0], yx[1]};
}

void CfFramesWriter::write(double t, const State& s, double celmin, double water_volume) {
  const std::vector<size_t> start = frame_start(record_), count = frame_count();
  auto put = [&](int var, auto value_at) {
    if (var < 0) return;
    kept_values(
        kept_, is_, js_, block_, [&](size_t k) { return s.cel[k] > celmin ? static_cast<float>(value_at(k)) : NAN; },
        buf_);
    file_.write_float(var, start, count, buf_.data());
  };
  const RootSlab record(root_, record_, 1);
  file_.write_double(time_var_, record.start, record.count, &t);
  put(eta_var_, [&](size_t k) { return elevation(s, k); });
  put(u_var_, [&](size_t k) { return s.xvel[k]; });
  put(v_var_, [&](size_t k) { return s.yvel[k]; });
  file_.write_double(volume_var_, record.start, record.count, &water_volume);
  ++record_;
}

void CfFramesWriter::copy_records(const std::string& earlier, size_t n) {
  const NcFile f(earlier, NcFile::Mode::read);
  const int time = earlier_variable(f, "time", 0, n), volume = earlier_variable(f, "water_volume", 0, n);
  std::vector<std::pair<int, int>> fields;  // (earlier, this file)
  const std::pair<const char*, int> named[] = {{"eta", eta_var_}, {"u", u_var_}, {"v", v_var_}};
  for (const auto& [name, var] : named)
    if (var >= 0) fields.emplace_back(earlier_variable(f, name, 0, n), var);
  for (size_t r = 0; r < n; ++r) {
    const RootSlab record(root_, r, 1);
    const std::vector<double> t = f.read_double(time, record.start, record.count),
                              w = f.read_double(volume, record.start, record.count);
    file_.write_double(time_var_, record.start, record.count, t.data());
    file_.write_double(volume_var_, record.start, record.count, w.data());
    for (const auto& [from, to] : fields) {
      const std::vector<float> values = f.read_float(from, frame_start(r), frame_count());
      file_.write_float(to, frame_start(r), frame_count(), values.data());
    }
  }
  record_ = n;
}

// ---- Arrival and maxima ---------------------------------------------------------------------------------

CfMaximaWriter::CfMaximaWriter(const std::string& path, const Grid& grid, double arrival_threshold_m,
                               const CfContext& cf, const BlockExchange* block)
    : block_(OutputBlock::of(block, grid)), root_(!block || block->rank() == 0),
      file_(create_cf_file(path, cf, "maxima and first arrival", block != nullptr)) {
  const Axes axes = define_axes(file_, grid, every(grid.nx, 1), every(grid.ny, 1));
  const std::vector<int> dims = {axes.ydim, axes.xdim};
  const size_t nx = static_cast<size_t>(grid.nx), ny = static_cast<size_t>(grid.ny);
  const std::vector<size_t> chunks = {std::max<size_t>(1, std::min(ny, kMaxChunkValues / nx)), nx};
  const int depth_var = define_field(
      file_, "depth", NC_FLOAT, dims, chunks,
      {"sea_floor_depth_below_geoid", "still-water depth (negative: land elevation), walls and deformation applied",
       "m", nullptr},
      cf);
  elevation_var_ = define_field(file_, "max_elevation", NC_FLOAT, dims, chunks,
                                {"sea_surface_height_above_geoid",
                                 "maximum water surface elevation (on land: ground elevation + flow depth)", "m",
                                 "time: maximum"},
                                cf);
  inundation_var_ = define_field(file_, "max_inundation_depth", NC_FLOAT, dims, chunks,
                                 {"sea_floor_depth_below_sea_surface",
                                  "maximum flow depth on land (nodes of depth <= 0), NaN elsewhere", "m",
                                  "time: maximum"},
                                 cf);
  speed_var_ = define_field(file_, "max_speed", NC_FLOAT, dims, chunks,
                            {"sea_water_speed", "maximum speed sqrt(u^2 + v^2)", "m s-1", "time: maximum"}, cf);
  // Seconds after the event start (the time coordinate's origin), as a plain duration: "seconds since" units
  // would make readers decode it as dates, with NaT warnings for the nodes the wave never reached.
  arrival_var_ = define_field(file_, "arrival_time", NC_DOUBLE, dims, chunks,
                              {nullptr, "first arrival: first time |eta| exceeds the threshold on a wet node", "s",
                               nullptr},
                              cf);
  file_.put_att(arrival_var_, "comment", "seconds after " + cf.event_start + " (the event start); NaN: not reached");
  file_.put_att(arrival_var_, "threshold_m", NC_DOUBLE, {arrival_threshold_m});
  file_.enddef();
  file_.set_collective_access();
  axes.write(file_, root_);
  // The depth of the owned nodes, from the grid's held nodes.
  const NodeRect& o = block_.owned;
  buf_.resize(o.size());
  for (int j = 0; j < o.ny; ++j)
    for (int i = 0; i < o.nx; ++i)
      buf_[static_cast<size_t>(j) * o.nx + i] = static_cast<float>(grid.dep[grid.held_at(o.i0 + i, o.j0 + j)]);
  file_.write_float(depth_var, owned_start(), owned_count(), buf_.data());
}

template <class T, class F>
void CfMaximaWriter::owned_values(std::vector<T>& buf, F value_at) const {
  const NodeRect& o = block_.owned;
  buf.resize(o.size());
  size_t n = 0;
  for (int j = o.j0; j < o.j0 + o.ny; ++j)
    for (int i = o.i0; i < o.i0 + o.nx; ++i) buf[n++] = value_at(block_.at(i, j));
}

void CfMaximaWriter::write(const State& s, double celmin, const std::vector<double>& arrival_s) {
  auto put = [&](int var, auto value_at) {
    owned_values(buf_, [&](size_t k) {
      const bool ever_wet = s.hmax[k] > celmin;  // as Cliffs' MaxE / MaxV mask (§8)
      return ever_wet ? value_at(k) : NAN;
    });
    file_.write_float(var, owned_start(), owned_count(), buf_.data());
  };
  put(elevation_var_, [&](size_t k) { return static_cast<float>(surface_elevation(s.hmax[k], s.dep[k])); });
  put(inundation_var_, [&](size_t k) {
    return s.dep[k] <= 0 ? static_cast<float>((s.hmax[k] * s.hmax[k]) / SCARP_G) : NAN;
  });
  put(speed_var_, [&](size_t k) { return static_cast<float>(std::sqrt(s.velmax[k])); });
  if (block_.owned_is_local()) {  // a one-process run: the whole array, without a copy
    file_.write_double(arrival_var_, owned_start(), owned_count(), arrival_s.data());
    return;
  }
  owned_values(arrival_buf_, [&](size_t k) { return arrival_s[k]; });
  file_.write_double(arrival_var_, owned_start(), owned_count(), arrival_buf_.data());
}

// ---- Gauges ---------------------------------------------------------------------------------------------

CfGaugesWriter::CfGaugesWriter(const std::string& path, const Grid& grid, const std::vector<GaugeNode>& gauges,
                               const CfContext& cf)
    : file_(create_cf_file(path, cf, "gauge time series")) {
  file_.put_att(NC_GLOBAL, "featureType", "timeSeries");
  const size_t n = gauges.size();
  const int sdim = file_.def_dim("station", n);
  const int tdim = file_.def_dim("time", 0);
  time_var_ = define_time(file_, tdim, cf);
  const int name_var = file_.def_var("station_name", NC_STRING, {sdim});
  file_.put_att(name_var, "cf_role", "timeseries_id");
  file_.put_att(name_var, "long_name", "gauge name");
  const int xvar = file_.def_var(x_name(grid), NC_DOUBLE, {sdim});
  const int yvar = file_.def_var(y_name(grid), NC_DOUBLE, {sdim});
  describe_coordinate(file_, xvar, grid.spherical, true);
  describe_coordinate(file_, yvar, grid.spherical, false);
  file_.put_att(xvar, "comment", "the grid node the gauge records");
  file_.put_att(yvar, "comment", "the grid node the gauge records");
  const int rx = file_.def_var(std::string("requested_") + x_name(grid), NC_DOUBLE, {sdim});
  const int ry = file_.def_var(std::string("requested_") + y_name(grid), NC_DOUBLE, {sdim});
  for (int v : {rx, ry}) {
    file_.def_var_fill(v, NAN);
    file_.put_att(v, "long_name", "where the case placed the gauge (NaN: placed by node indices)");
    file_.put_att(v, "units", grid.spherical ? (v == rx ? "degrees_east" : "degrees_north") : "m");
  }
  const int ivar = file_.def_var("node_i", NC_INT, {sdim});
  const int jvar = file_.def_var("node_j", NC_INT, {sdim});
  file_.put_att(ivar, "long_name", "node index along x, 1-based");
  file_.put_att(jvar, "long_name", "node index along y, 1-based");
  const int dvar = file_.def_var("depth", NC_DOUBLE, {sdim});
  file_.put_att(dvar, "standard_name", "sea_floor_depth_below_geoid");
  file_.put_att(dvar, "long_name", "still-water depth at the node (negative: land elevation)");
  file_.put_att(dvar, "units", "m");
  const std::vector<size_t> chunks = {n, std::max<size_t>(1, std::min(kTimeChunk, kMaxChunkValues / 16 / n))};
  const std::string coords = std::string("time ") + y_name(grid) + " " + x_name(grid) + " station_name";
  eta_var_ = define_field(file_, "eta", NC_DOUBLE, {sdim, tdim}, chunks, kEta, cf, coords);
  if (grid.nx > 2) u_var_ = define_field(file_, "u", NC_DOUBLE, {sdim, tdim}, chunks, velocity(grid, true), cf, coords);
  if (grid.ny > 2) v_var_ = define_field(file_, "v", NC_DOUBLE, {sdim, tdim}, chunks, velocity(grid, false), cf, coords);
  file_.enddef();

  std::vector<std::string> names;
  std::vector<double> x, y, req_x, req_y, depth;
  std::vector<int> ii, jj;
  for (const auto& g : gauges) {
    names.push_back(g.name);
    nodes_.push_back(grid.at(g.i, g.j));
    x.push_back(grid.x[static_cast<size_t>(g.i)]);
    y.push_back(grid.y[static_cast<size_t>(g.j)]);
    req_x.push_back(g.requested_x);
    req_y.push_back(g.requested_y);
    depth.push_back(g.depth_m);
    ii.push_back(g.i + 1);
    jj.push_back(g.j + 1);
  }
  file_.write_strings(name_var, 0, names);
  file_.write_double(xvar, {0}, {n}, x.data());
  file_.write_double(yvar, {0}, {n}, y.data());
  file_.write_double(rx, {0}, {n}, req_x.data());
  file_.write_double(ry, {0}, {n}, req_y.data());
  file_.write_int(ivar, {0}, {n}, ii.data());
  file_.write_int(jvar, {0}, {n}, jj.data());
  file_.write_double(dvar, {0}, {n}, depth.data());
}

GaugeSample gauge_sample(const State& s, size_t k, double celmin) {
  if (!(s.cel[k] > celmin)) return {};
  return {elevation(s, k), s.xvel[k], s.yvel[k]};
}

void CfGaugesWriter::write(double t, const State& s, double celmin) {
  samples_.clear();
  for (size_t k : nodes_) samples_.push_back(gauge_sample(s, k, celmin));
  write(t, samples_);
}

void CfGaugesWriter::write(double t, const std::vector<GaugeSample>& samples) {
  if (samples.size() != nodes_.size())
    throw Error(fmt::format("{}: {} gauge samples for {} gauges", file_.path(), samples.size(), nodes_.size()));
  pending_time_.push_back(t);
  for (const GaugeSample& g : samples) {
    pending_[0].push_back(g.eta);
    pending_[1].push_back(g.u);
    pending_[2].push_back(g.v);
  }
  if (pending_time_.size() >= kTimeChunk) flush();
}

void CfGaugesWriter::copy_records(const std::string& earlier, size_t n) {
  const NcFile f(earlier, NcFile::Mode::read);
  const int time = earlier_variable(f, "time", 0, n);
  const size_t stations = nodes_.size();
  std::vector<std::pair<int, int>> series;  // (earlier, this file)
  const std::pair<const char*, int> named[] = {{"eta", eta_var_}, {"u", u_var_}, {"v", v_var_}};
  for (const auto& [name, var] : named)
    if (var >= 0) series.emplace_back(earlier_variable(f, name, 1, n), var);
  for (size_t r = 0; r < n; r += kTimeChunk) {  // a block of records at a time
    const size_t m = std::min(kTimeChunk, n - r);
    const std::vector<double> t = f.read_double(time, {r}, {m});
    file_.write_double(time_var_, {r}, {m}, t.data());
    for (const auto& [from, to] : series) {
      const std::vector<double> values = f.read_double(from, {0, r}, {stations, m});
      file_.write_double(to, {0, r}, {stations, m}, values.data());
    }
  }
  written_ = n;
}

void CfGaugesWriter::flush() {
  const size_t m = pending_time_.size(), n = nodes_.size();
  if (m == 0) return;
  file_.write_double(time_var_, {written_}, {m}, pending_time_.data());
  const int vars[3] = {eta_var_, u_var_, v_var_};
  block_.resize(n * m);
  for (int c = 0; c < 3; ++c) {
    if (vars[c] < 0) continue;
    for (size_t r = 0; r < m; ++r)
      for (size_t g = 0; g < n; ++g) block_[g * m + r] = pending_[c][r * n + g];
    file_.write_double(vars[c], {0, written_}, {n, m}, block_.data());
  }
  written_ += m;
  pending_time_.clear();
  for (auto& p : pending_) p.clear();
}

}  // namespace scarp::native
