// cliffs_outputs.cpp — writers of Cliffs' output files.
#include "cliffs_outputs.hpp"

#include <algorithm>
#include <cmath>

#include "../../kernels/portable.h"
#include "../core/parallel.hpp"
#include "../core/solver.hpp"
#include "cliffs_inputs.hpp"
#include "../../backends/error.hpp"

namespace scarp {

namespace {

const float kFill = static_cast<float>(SCARP_CLIFFS_FILL);  // Cliffs' mask value (float32 -1e32)
const double kFillDouble = kFill;                             // its double widening, used in the gauge file
const char* kNameAtt = "name";  // Cliffs names its descriptive attribute "name" (file sizes match the original)

// Cliffs' two attributes of a variable, in its order: "name" (the description), then "units".
void describe(NcFile& f, int var, const std::string& name, const std::string& units) {
  f.put_att(var, kNameAtt, name);
  f.put_att(var, "units", units);
}

std::string x_name(const Grid& g) { return g.spherical ? "lon" : "xxx"; }
std::string y_name(const Grid& g) { return g.spherical ? "lat" : "yyy"; }

double eta_of(const State& s, const std::vector<double>& dep, size_t k) {
  return surface_elevation(s.cel[k], dep[k]);
}

// Runs work on every rank of a block-mode writer through collective() (rank 0's file errors end every rank), or
// simply in a one-process writer.
void on_every_rank(const BlockExchange* block, const std::function<void()>& work) {
  if (block)
    collective(work);
  else
    work();
}

// 0, 1, ..., n - 1.
std::vector<int> all_nodes(int n) {
  std::vector<int> k(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) k[static_cast<size_t>(i)] = i;
  return k;
}

}  // namespace

// ---- Screenshots ----------------------------------------------------------------------------------------

CliffsScreenshotWriter::CliffsScreenshotWriter(const std::string& out, const Grid& grid, long lonsub, long latsub,
                                               const BlockExchange* block)
    : block_(block), nodes_(OutputBlock::of(block, grid)), root_(!block || block->rank() == 0),
      lonsub_(grid.nx <= 2 ? 1 : lonsub), latsub_(grid.ny <= 2 ? 1 : latsub), has_u_(grid.nx > 2),
      has_v_(grid.ny > 2) {
  for (int i = 0; i < grid.nx; i += static_cast<int>(lonsub_)) is_.push_back(i);
  for (int j = 0; j < grid.ny; j += static_cast<int>(latsub_)) js_.push_back(j);
  std::vector<double> xs, ys;
  for (int i : is_) xs.push_back(grid.x[i]);
  for (int j : js_) ys.push_back(grid.y[j]);
  auto create = [&](Out& o, const std::string& path, const char* var, const char* long_name, const char* units) {
    files_.push_back(path);
    if (!root_) return;
    o.file = NcFile(path, NcFile::Mode::create_classic);
    int dx = o.file.def_dim(x_name(grid), xs.size());
    int dy = o.file.def_dim(y_name(grid), ys.size());
    int dt = o.file.def_dim("time", 0);
    int vx = o.file.def_var(x_name(grid), NC_DOUBLE, {dx});
    int vy = o.file.def_var(y_name(grid), NC_DOUBLE, {dy});
    o.time_var = o.file.def_var("time", NC_DOUBLE, {dt});
    o.data_var = o.file.def_var(var, NC_FLOAT, {dt, dy, dx});
    describe(o.file, vx, grid.spherical ? "subset_longitude" : "subset_x", grid.spherical ? "degrees_east" : "meters");
    describe(o.file, vy, grid.spherical ? "subset_latitude" : "subset_y", grid.spherical ? "degrees_north" : "meters");
    describe(o.file, o.time_var, "time", "seconds");
    describe(o.file, o.data_var, long_name, units);
    o.file.enddef();
    o.file.write_double(vx, {0}, {xs.size()}, xs.data());
    o.file.write_double(vy, {0}, {ys.size()}, ys.data());
  };
  on_every_rank(block, [&] {
    create(h_, out + "_sea_h.nc", "ha", "Surface Displacement", "meters");
    if (has_u_) create(u_, out + "_sea_u.nc", "ua", "U (zonal) Velocity", "meters/second");
    if (has_v_) create(v_, out + "_sea_v.nc", "va", "V (meridional) Velocity", "meters/second");
  });
}

void CliffsScreenshotWriter::write(double t, const State& s, double celmin) {
  // Part by part (bands of kRowsPerWrite sampled rows, or one rank's block at a time): the buffer stays small on
  // large grids (same file contents).
  bool first_value = true;
  auto put = [&](Out& o, bool track_max, auto value) {
    auto fill = [&](const KeptBlock& part, std::vector<float>& values) {
      kept_values(
          part, is_, js_, nodes_, [&](size_t k) { return s.cel[k] > celmin ? static_cast<float>(value(k)) : kFill; },
          values);
    };
    auto write_part = [&](const KeptBlock& part, const std::vector<float>& values) {
      if (part.size() == 0) return;
      if (track_max) {
        const float m = *std::max_element(values.begin(), values.end());
        last_max_ = first_value ? m : std::max(last_max_, m);
        first_value = false;
      }
      o.file.write_float(o.data_var, {record_, part.y.begin, part.x.begin}, {1, part.y.count(), part.x.count()},
                         values.data());
    };
    write_field_in_parts(block_, is_, js_, kRowsPerWrite, buf_, fill, write_part);
    if (!root_) return;
    o.file.write_double(o.time_var, {record_}, {1}, &t);
    o.file.sync();
  };
  on_every_rank(block_, [&] {
    put(h_, true, [&](size_t k) { return eta_of(s, s.dep, k); });
    if (has_u_) put(u_, false, [&](size_t k) { return s.xvel[k]; });
    if (has_v_) put(v_, false, [&](size_t k) { return s.yvel[k]; });
  });
  // Rank 0 saw every value: the others get its maximum (-inf contributes nothing; float -> double -> float is exact).
  if (block_) last_max_ = static_cast<float>(ranks::max(root_ ? last_max_ : -INFINITY));
  ++record_;
}

// ---- Gauges ---------------------------------------------------------------------------------------------

CliffsGaugeWriter::CliffsGaugeWriter(const std::string& out, const Grid& grid, const std::vector<std::pair<int, int>>& gauges)
    : file_(out + "_gages.nc", NcFile::Mode::create_classic) {
  std::vector<double> gx, gy;
  for (auto [I, J] : gauges) {
    nodes_.push_back(grid.at(I - 1, J - 1));
    gx.push_back(grid.x[static_cast<size_t>(I - 1)]);
    gy.push_back(grid.y[static_cast<size_t>(J - 1)]);
  }
  int dp = file_.def_dim("point", gauges.size());
  int dt = file_.def_dim("time", 0);
  int vx = file_.def_var(x_name(grid), NC_DOUBLE, {dp});
  int vy = file_.def_var(y_name(grid), NC_DOUBLE, {dp});
  time_var_ = file_.def_var("time", NC_DOUBLE, {dt});
  gage_var_ = file_.def_var("gage", NC_DOUBLE, {dt, dp});
  if (grid.nx > 2) u_var_ = file_.def_var("u", NC_DOUBLE, {dt, dp});
  if (grid.ny > 2) v_var_ = file_.def_var("v", NC_DOUBLE, {dt, dp});
  describe(file_, gage_var_, "wave elevation at the gage", "meters");
  if (u_var_ >= 0) {
    describe(file_, u_var_, "x (zonal) velocity", "m/s");
  }
  if (v_var_ >= 0) {
    describe(file_, v_var_, "y (meridional) velocity", "m/s");
  }
  describe(file_, vx, grid.spherical ? "longitude" : "x-axis", grid.spherical ? "degrees_east" : "meters");
  describe(file_, vy, grid.spherical ? "latitude" : "y-axis", grid.spherical ? "degrees_north" : "meters");
  describe(file_, time_var_, "time", "seconds");  // the original writes 35 garbage bytes here (§9.2)
  file_.put_att(NC_GLOBAL, "model", "Cliffs");
  file_.enddef();
  file_.write_double(vx, {0}, {gx.size()}, gx.data());
  file_.write_double(vy, {0}, {gy.size()}, gy.data());
  buf_.resize(nodes_.size());
}

CliffsGaugeWriter::Sample CliffsGaugeWriter::sample(const State& s, size_t k, double celmin) {
  return {s.cel[k] > celmin ? eta_of(s, s.dep, k) : kFillDouble, s.xvel[k], s.yvel[k]};
}

void CliffsGaugeWriter::write(double t, const State& s, double celmin) {
  samples_.clear();
  for (size_t k : nodes_) samples_.push_back(sample(s, k, celmin));
  write(t, samples_);
}

void CliffsGaugeWriter::write(double t, const std::vector<Sample>& samples) {
  if (samples.size() != nodes_.size())
    throw Error(file_.path() + ": " + std::to_string(samples.size()) + " gauge samples for " +
                std::to_string(nodes_.size()) + " gauges");
  const std::vector<size_t> start = {record_, 0}, count = {1, nodes_.size()};
  file_.write_double(time_var_, {record_}, {1}, &t);
  auto put = [&](int var, double Sample::*value) {
    if (var < 0) return;
    for (size_t g = 0; g < nodes_.size(); ++g) buf_[g] = samples[g].*value;
    file_.write_double(var, start, count, buf_.data());
  };
  put(gage_var_, &Sample::eta);
  put(u_var_, &Sample::u);
  put(v_var_, &Sample::v);
  file_.sync();
  ++record_;
}

// ---- Max wave -------------------------------------------------------------------------------------------

CliffsMaxwaveWriter::CliffsMaxwaveWriter(const std::string& out, const Grid& grid, const BlockExchange* block)
    : block_(block), nodes_(OutputBlock::of(block, grid)), all_x_(all_nodes(grid.nx)), all_y_(all_nodes(grid.ny)),
      path_(out + "_maxwave.nc") {
  on_every_rank(block, [&] {
    if (block && block->rank() != 0) return;  // rank 0 alone has the file
    file_ = NcFile(path_, NcFile::Mode::create_classic);
    int dx = file_.def_dim(x_name(grid), static_cast<size_t>(grid.nx));
    int dy = file_.def_dim(y_name(grid), static_cast<size_t>(grid.ny));
    int vx = file_.def_var(x_name(grid), NC_DOUBLE, {dx});
    int vy = file_.def_var(y_name(grid), NC_DOUBLE, {dy});
    e_var_ = file_.def_var("MaxE", NC_FLOAT, {dy, dx});
    v_var_ = file_.def_var("MaxV", NC_FLOAT, {dy, dx});
    describe(file_, e_var_, "Maximal Water Elevation", "m");
    describe(file_, v_var_, "Maximal Current", "m/s");
    describe(file_, vx, grid.spherical ? "longitude" : "x-axis", grid.spherical ? "degrees East" : "meters");
    describe(file_, vy, grid.spherical ? "latitude" : "y-axis", grid.spherical ? "degrees North" : "meters");
    file_.enddef();
    file_.write_double(vx, {0}, {grid.x.size()}, grid.x.data());
    file_.write_double(vy, {0}, {grid.y.size()}, grid.y.data());
  });
}

void CliffsMaxwaveWriter::write(const State& s, const std::vector<double>& dep, double celmin) {
  // Part by part (bands of kRowsPerWrite rows, or one rank's block at a time): small buffers.
  auto put = [&](int var, std::vector<float>& buf, auto value) {
    auto fill = [&](const KeptBlock& part, std::vector<float>& values) {
      kept_values(
          part, all_x_, all_y_, nodes_, [&](size_t k) { return s.hmax[k] > celmin ? value(k) : kFill; }, values);
    };
    auto write_part = [&](const KeptBlock& part, const std::vector<float>& values) {
      file_.write_float(var, part.start(), part.count(), values.data());
    };
    write_field_in_parts(block_, all_x_, all_y_, kRowsPerWrite, buf, fill, write_part);
  };
  on_every_rank(block_, [&] {
    put(e_var_, e_, [&](size_t k) { return static_cast<float>(surface_elevation(s.hmax[k], dep[k])); });
    put(v_var_, v_, [&](size_t k) { return static_cast<float>(std::sqrt(s.velmax[k])); });
    if (file_.is_open()) file_.sync();
  });
}

CliffsFeedWriter::CliffsFeedWriter(const std::string& out, const ChildFeed& child) : CliffsFeedWriter(out, child.name(), child.m(), child.l()) {}

CliffsFeedWriter::CliffsFeedWriter(const std::string& out, const std::string& name, int m, int l) {
  const char* names[4] = {"west", "east", "south", "north"};
  for (int s = 0; s < 4; ++s) {
    Side& side = sides_[s];
    side.points = s < 2 ? l : m;
    side.file = NcFile(out + "_" + name + "_" + names[s] + ".nc", NcFile::Mode::create_classic);
    int dp = side.file.def_dim("pnt", static_cast<size_t>(side.points));
    int dc = side.file.def_dim("uvq", 3);
    int dt = side.file.def_dim("tim", 0);
    side.vals = side.file.def_var("vals", NC_DOUBLE, {dt, dc, dp});
    side.time = side.file.def_var("time", NC_DOUBLE, {dt});
    side.file.enddef();
  }
}

std::vector<std::string> CliffsFeedWriter::files() const {
  std::vector<std::string> f;
  for (const auto& s : sides_) f.push_back(s.file.path());
  return f;
}

void CliffsFeedWriter::write(double t, const std::vector<double>& west, const std::vector<double>& east,
                       const std::vector<double>& south, const std::vector<double>& north) {
  const std::vector<double>* data[4] = {&west, &east, &south, &north};
  for (int s = 0; s < 4; ++s) {
    Side& side = sides_[s];
    const size_t np = static_cast<size_t>(side.points);
    buf_.resize(3 * np);
    for (size_t p = 0; p < np; ++p)
      for (int c = 0; c < 3; ++c) buf_[static_cast<size_t>(c) * np + p] = (*data[s])[p * 3 + c];  // (uvq, pnt)
    side.file.write_double(side.time, {record_}, {1}, &t);
    side.file.write_double(side.vals, {record_, 0, 0}, {1, 3, np}, buf_.data());
    side.file.sync();
  }
  ++record_;
}

}  // namespace scarp
