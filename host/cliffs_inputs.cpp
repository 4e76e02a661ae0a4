// cliffs_inputs.cpp — initial conditions and boundary input of Cliffs' file layout.
#include "cliffs_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "error.hpp"
#include "netcdf.hpp"

namespace scarp {

namespace {
constexpr double kMissing = -1.0e10;                      // IC values below this become 0 (nanum)
const double kCoordTolerance = static_cast<double>(1e-21f);  // IC acceptance window (zero)

bool file_exists(const std::string& path) {
  std::ifstream f(path);
  return static_cast<bool>(f);
}
}  // namespace

Bracket locate(const std::vector<double>& xx, double xp) {
  const int m = static_cast<int>(xx.size());
  int ip = 1, ip2 = m;  // 1-based as in the original
  while (ip + 2 <= ip2) {
    int med = (ip + ip2) / 2;
    if (xp > xx[static_cast<size_t>(med - 1)])
      ip = med;
    else
      ip2 = med;
  }
  Bracket b;
  b.ip = ip - 1;
  b.w = m > 1 ? (xx[static_cast<size_t>(ip)] - xp) / (xx[static_cast<size_t>(ip)] - xx[static_cast<size_t>(ip - 1)]) : 0.5;
  return b;
}

// ---- Initial conditions -------------------------------------------------------------------------------

namespace {

// Dimension or variable id whose name starts with one of the prefixes (first three characters), or -1.
int find_by_prefix(const NcFile& f, bool dims, std::initializer_list<const char*> prefixes) {
  const int n = dims ? f.ndims() : f.nvars();
  for (int id = 0; id < n; ++id) {
    std::string name = dims ? f.dim_name(id) : f.var_name(id);
    for (const char* p : prefixes)
      if (name.compare(0, 3, p) == 0) return id;
  }
  return -1;
}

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

std::vector<double> read_coordinate(const NcFile& f, std::initializer_list<const char*> prefixes, size_t n,
                                    const std::string& what) {
  int id = find_by_prefix(f, false, prefixes);
  if (id < 0) throw Error(f.path() + ": no " + what + " variable");
  auto v = f.read_double(id);
  if (v.size() != n)
    throw Error(f.path() + ": " + what + " variable '" + f.var_name(id) + "' has " + std::to_string(v.size()) +
                " values, expected " + std::to_string(n));
  for (size_t k = 0; k + 1 < v.size(); ++k)
    if (!(v[k + 1] > v[k]))
      throw Error(f.path() + ": " + what + " variable '" + f.var_name(id) + "' is not strictly increasing");
  return v;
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
    if (std::isnan(v)) throw Error(path + ": data variable '" + f.var_name(var) + "' has NaN values");
    field.values[k] = v < kMissing ? 0.0 : v;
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
  const bool has_h = file_exists(ph), has_u = file_exists(pu), has_v = file_exists(pv);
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
  // picks the previous record on an exact match (numerics.md §4.1, quirk 7).
  ic.record = t_start ? locate(ic.ts, *t_start).ip : 0;
  if (has_h) ic.h = read_ic_field(ph, L, ic.record);
  if (has_u) ic.u = read_ic_field(pu, L, ic.record);
  if (has_v) ic.v = read_ic_field(pv, L, ic.record);
  min_max(ic.u, ic.max_u, ic.min_u);
  min_max(ic.v, ic.max_v, ic.min_v);
  min_max(ic.h, ic.max_h, ic.min_h);
  return ic;
}

void add_interpolated(const InitialConditions& ic, const std::vector<double>& q, const Grid& grid,
                      std::vector<double>& target, double sign) {
  const int nx = static_cast<int>(ic.xs.size()), ny = static_cast<int>(ic.ys.size());
  const double x1 = ic.xs.front() - kCoordTolerance, x2 = ic.xs.back() + kCoordTolerance;
  const double y1 = ic.ys.front() - kCoordTolerance, y2 = ic.ys.back() + kCoordTolerance;
  auto Q = [&](int i, int j) { return sign * q[static_cast<size_t>(j) * nx + i]; };
  if (nx > 2 && ny > 2) {
    for (int j = 0; j < grid.ny; ++j) {
      if (!(grid.y[j] >= y1 && grid.y[j] <= y2)) continue;
      Bracket by = locate(ic.ys, grid.y[j]);
      const int jj = by.ip;
      const double b = by.w;
      for (int i = 0; i < grid.nx; ++i) {
        if (!(grid.x[i] >= x1 && grid.x[i] <= x2)) continue;
        Bracket bx = locate(ic.xs, grid.x[i]);
        const int ii = bx.ip;
        const double a = bx.w;
        const double value =
            (Q(ii, jj) * a + Q(ii + 1, jj) * (1.0 - a)) * b + (Q(ii, jj + 1) * a + Q(ii + 1, jj + 1) * (1.0 - a)) * (1.0 - b);
        target[grid.at(i, j)] = target[grid.at(i, j)] + value;
      }
    }
  } else if (ny == 1 && nx > 2) {
    for (int i = 0; i < grid.nx; ++i) {
      if (!(grid.x[i] >= x1 && grid.x[i] <= x2)) continue;
      Bracket bx = locate(ic.xs, grid.x[i]);
      const double value = Q(bx.ip, 0) * bx.w + Q(bx.ip + 1, 0) * (1.0 - bx.w);
      for (int j = 0; j < grid.ny; ++j) target[grid.at(i, j)] = target[grid.at(i, j)] + value;
    }
  } else if (nx == 1 && ny > 2) {
    for (int j = 0; j < grid.ny; ++j) {
      if (!(grid.y[j] >= y1 && grid.y[j] <= y2)) continue;
      Bracket by = locate(ic.ys, grid.y[j]);
      const double value = Q(0, by.ip) * by.w + Q(0, by.ip + 1) * (1.0 - by.w);
      for (int i = 0; i < grid.nx; ++i) target[grid.at(i, j)] = target[grid.at(i, j)] + value;
    }
  }
  // any other source shape: nothing is applied (as in Cliffs)
}

// ---- Boundary input -----------------------------------------------------------------------------------

namespace {

BoundarySide read_side(const std::string& path, int expected_points) {
  NcFile f(path, NcFile::Mode::read);
  if (f.ndims() < 3 || f.nvars() < 2)
    throw Error(path + ": a boundary file needs dimensions (pnt, uvq, tim) and variables (vals, time)");
  BoundarySide s;
  s.path = path;
  s.points = static_cast<int>(f.dim_len(0));
  const size_t ncomp = f.dim_len(1), nt = f.dim_len(2);
  if (s.points != expected_points)
    throw Error(path + ": dimension '" + f.dim_name(0) + "' is " + std::to_string(s.points) + " but the grid side has " +
                std::to_string(expected_points) + " nodes");
  if (ncomp != 3) throw Error(path + ": dimension '" + f.dim_name(1) + "' must be 3 (u, v, eta)");
  auto dims = f.var_dims(0);
  if (dims.size() != 3 || dims[0] != 2 || dims[1] != 1 || dims[2] != 0)
    throw Error(path + ": variable '" + f.var_name(0) + "' must be stored as (tim, uvq, pnt)");
  s.vals = f.read_double(0);
  s.time = f.read_double(1);
  if (s.time.size() != nt) throw Error(path + ": variable '" + f.var_name(1) + "' must have one value per record");
  for (double v : s.vals)
    if (!std::isfinite(v)) throw Error(path + ": variable '" + f.var_name(0) + "' has non-finite values");
  for (size_t k = 0; k + 1 < s.time.size(); ++k)
    if (!(s.time[k + 1] > s.time[k])) throw Error(path + ": variable '" + f.var_name(1) + "' is not increasing");
  return s;
}

}  // namespace

BoundaryInput::BoundaryInput(const std::string& base, const std::string& stem, const Grid& grid, double cuke)
    : BoundaryInput({base + "_" + stem + "_west.nc", base + "_" + stem + "_east.nc", base + "_" + stem + "_south.nc",
                     base + "_" + stem + "_north.nc"},
                    grid, cuke, base + "_" + stem + "_*.nc") {}

BoundaryInput::BoundaryInput(const std::array<std::string, 4>& side_files, const Grid& grid, double cuke,
                             const std::string& label) {
  const bool xrun = grid.nx > 2, yrun = grid.ny > 2;
  auto load = [&](int side, int points) {
    files_.push_back(side_files[static_cast<size_t>(side)]);
    return read_side(files_.back(), points);
  };
  if (xrun) {
    west_ = load(0, grid.ny);
    east_ = load(1, grid.ny);
    if (west_->time.size() != east_->time.size())
      throw Error(east_->path + ": has " + std::to_string(east_->time.size()) + " records but the west file has " +
                  std::to_string(west_->time.size()));
    time_ = west_->time;
  }
  if (yrun) {
    south_ = load(2, grid.nx);
    north_ = load(3, grid.nx);
    if (south_->time.size() != north_->time.size())
      throw Error(north_->path + ": record count differs from the south file's");
    if (xrun && south_->time.size() != time_.size())
      throw Error(south_->path + ": record count differs from the west file's");
    if (!xrun) time_ = south_->time;
  }
  if (!xrun && !yrun) throw Error("boundary input: the grid has no open side to force (nx and ny <= 2)");
  records_ = static_cast<int>(time_.size());
  // Start record: the first one whose max |eta| over all active sides reaches the still-sea threshold.
  int start = -1;
  for (int k = 0; k < records_ && start < 0; ++k)
    if (max_abs_eta(k) >= cuke) start = k;
  if (start < 0 || start == records_ - 1)
    throw Error(label + ": boundary signal below the still-sea threshold " + std::to_string(cuke) +
                (start < 0 ? " in every record" : " until the last record"));
  start_record_ = start;
  start_time_ = time_[static_cast<size_t>(start)];
  irec_ = start;
}

double BoundaryInput::max_abs_eta(int rec) const {
  double m = 0;
  for (const auto* s : {&west_, &east_, &south_, &north_}) {
    if (!*s) continue;
    for (int p = 0; p < (*s)->points; ++p) m = std::max(m, std::fabs((*s)->at(rec, 2, p)));
  }
  return m;
}

BoundaryInput::BoundaryInput(const Grid& grid, double cuke) : cuke_(cuke), streaming_(true) {
  auto side = [](int points) {
    BoundarySide s;
    s.points = points;
    return s;
  };
  if (grid.nx > 2) {
    west_ = side(grid.ny);
    east_ = side(grid.ny);
  }
  if (grid.ny > 2) {
    south_ = side(grid.nx);
    north_ = side(grid.nx);
  }
  if (!west_ && !south_) throw Error("boundary input: the grid has no open side to force (nx and ny <= 2)");
}

void BoundaryInput::append(double t, const std::vector<double>& west, const std::vector<double>& east,
                           const std::vector<double>& south, const std::vector<double>& north) {
  const std::vector<double>* data[4] = {&west, &east, &south, &north};
  std::optional<BoundarySide>* sides[4] = {&west_, &east_, &south_, &north_};
  for (int k = 0; k < 4; ++k) {
    if (!*sides[k]) continue;
    BoundarySide& s = **sides[k];
    const size_t np = static_cast<size_t>(s.points);
    if (data[k]->size() < 3 * np) throw Error("boundary input: a side record has too few points");
    const size_t at = s.vals.size();
    s.vals.resize(at + 3 * np);
    for (size_t p = 0; p < np; ++p)
      for (int c = 0; c < 3; ++c) s.vals[at + static_cast<size_t>(c) * np + p] = (*data[k])[p * 3 + c];  // [rec][c][p]
    s.time.push_back(t);
  }
  time_.push_back(t);
  ++records_;
  if (!found_start_) {
    // Records below the still-sea threshold before the start are never used: keep none of them.
    if (max_abs_eta(records_ - 1) >= cuke_) {
      found_start_ = true;
      start_record_ = irec_ = records_ - 1;
      start_time_ = t;
    } else {
      drop_records_before(records_);
    }
    return;
  }
  drop_records_before(irec_ - 1);  // interpolation needs records irec-1 and later only
}

void BoundaryInput::drop_records_before(int rec) {
  if (rec <= 0) return;
  for (auto* s : {&west_, &east_, &south_, &north_}) {
    if (!*s) continue;
    BoundarySide& b = **s;
    b.vals.erase(b.vals.begin(), b.vals.begin() + static_cast<std::ptrdiff_t>(rec) * 3 * b.points);
    b.time.erase(b.time.begin(), b.time.begin() + rec);
  }
  time_.erase(time_.begin(), time_.begin() + rec);
  records_ -= rec;
  irec_ -= rec;
  start_record_ -= rec;
}

bool BoundaryInput::advance(double t) {
  while (active_ && t >= time_[static_cast<size_t>(irec_)]) {
    if (irec_ == records_ - 1) {
      if (streaming_) throw Error("boundary input: a step past the last record received (covers() was not checked)");
      active_ = false;
      return true;
    }
    ++irec_;
  }
  return false;
}

void BoundaryInput::fill(double t, std::vector<double>& west, std::vector<double>& east, std::vector<double>& south,
                         std::vector<double>& north) const {
  if (!active_) {
    for (auto* v : {&west, &east, &south, &north}) std::fill(v->begin(), v->end(), 0.0);
    return;
  }
  const int r = irec_;
  const double w = (time_[static_cast<size_t>(r)] - t) / (time_[static_cast<size_t>(r)] - time_[static_cast<size_t>(r - 1)]);
  auto side = [&](const std::optional<BoundarySide>& s, std::vector<double>& out) {
    if (!s) return;
    for (int p = 0; p < s->points; ++p)
      for (int c = 0; c < 3; ++c)
        out[static_cast<size_t>(p) * 3 + c] = s->at(r - 1, c, p) * w + s->at(r, c, p) * (1.0 - w);
  };
  side(west_, west);
  side(east_, east);
  side(south_, south);
  side(north_, north);
}

}  // namespace scarp
