// boundary_input.cpp — a grid's boundary input: the four side files or the records fed by a parent, and their
// time stepping (docs/scheme.md §5).
#include "boundary_input.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>

#include "../../backends/error.hpp"
#include "netcdf.hpp"

namespace scarp {

namespace {

// Where a boundary file's data are: the variables vals and time, and which dimension of vals is which.
struct SideLayout {
  int vals = -1, time = -1;                                // variable ids
  int point_dim = -1, component_dim = -1, record_dim = -1;  // dimension ids
};

// Cliffs' reading: dimensions and variables by their place in the file.
SideLayout layout_by_position(const NcFile& f) {
  if (f.ndims() < 3 || f.nvars() < 2)
    throw Error(f.path() + ": a boundary file needs dimensions (pnt, uvq, tim) and variables (vals, time)");
  return {0, 1, 0, 1, 2};
}

bool named_like(const std::string& name, std::initializer_list<const char*> names) {
  std::string low = name;
  for (char& ch : low) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (const char* n : names)
    if (low == n) return true;
  return false;
}

// scarp run's reading: vals (or the only 3-D variable) and time (or the 1-D variable with standard_name time or
// axis T); the record dimension is time's, the component dimension the other one named uvq/component (else the
// one of 3 values), the point dimension the last.
SideLayout layout_by_name(const NcFile& f) {
  const std::string& path = f.path();
  SideLayout L;
  L.vals = f.find_var("vals");
  for (int v = 0; v < f.nvars() && L.vals < 0; ++v)
    if (f.var_dims(v).size() == 3) L.vals = v;
  if (L.vals < 0)
    throw Error(path + ": no variable 'vals' (nor any 3-D variable): a boundary file holds vals(time, component, "
                       "point) and time(time)");
  const std::vector<int> dims = f.var_dims(L.vals);
  const std::string vals = f.var_name(L.vals);
  if (dims.size() != 3 || dims[0] == dims[1] || dims[1] == dims[2] || dims[0] == dims[2])
    throw Error(path + ": variable '" + vals + "' must have 3 different dimensions (time, component, point)");
  L.time = f.find_var("time");
  for (int v = 0; v < f.nvars() && L.time < 0; ++v)
    if (f.var_dims(v).size() == 1 && (f.att_text(v, "standard_name") == "time" || f.att_text(v, "axis") == "T"))
      L.time = v;
  if (L.time < 0) throw Error(path + ": no variable 'time' (the record times, s, with standard_name time or axis T)");
  const std::vector<int> td = f.var_dims(L.time);
  if (td.size() != 1 || std::find(dims.begin(), dims.end(), td[0]) == dims.end())
    throw Error(path + ": variable '" + f.var_name(L.time) + "' must be 1-D along a dimension of '" + vals + "'");
  L.record_dim = td[0];
  std::vector<int> rest;
  for (int d : dims)
    if (d != L.record_dim) rest.push_back(d);
  auto component = [&](int d) {
    return named_like(f.dim_name(d), {"uvq", "uvh", "comp", "component", "components", "uveta"});
  };
  auto point = [&](int d) { return named_like(f.dim_name(d), {"pnt", "point", "points", "node", "nodes"}); };
  int c = -1;
  if (component(rest[0]) != component(rest[1]))
    c = component(rest[0]) ? 0 : 1;
  else if (point(rest[0]) != point(rest[1]))
    c = point(rest[0]) ? 1 : 0;
  else if ((f.dim_len(rest[0]) == 3) != (f.dim_len(rest[1]) == 3))
    c = f.dim_len(rest[0]) == 3 ? 0 : 1;
  if (c < 0)
    throw Error(path + ": cannot tell which dimension of '" + vals + "' ('" + f.dim_name(rest[0]) + "' or '" +
                f.dim_name(rest[1]) + "') holds the components (u, v, eta) and which the points: name them 'uvq' and "
                "'pnt'");
  L.component_dim = rest[static_cast<size_t>(c)];
  L.point_dim = rest[static_cast<size_t>(1 - c)];
  return L;
}

// vals as [record][component][point] from the file's own order of its dimensions.
std::vector<double> read_vals(const NcFile& f, const SideLayout& L) {
  const std::vector<double> raw = f.read_double(L.vals);
  const std::vector<int> dims = f.var_dims(L.vals);
  size_t stride[3] = {f.dim_len(dims[1]) * f.dim_len(dims[2]), f.dim_len(dims[2]), 1};  // of each place in the file
  auto stride_of = [&](int dim) { return stride[std::find(dims.begin(), dims.end(), dim) - dims.begin()]; };
  const size_t sr = stride_of(L.record_dim), sc = stride_of(L.component_dim), sp = stride_of(L.point_dim);
  const size_t nr = f.dim_len(L.record_dim), np = f.dim_len(L.point_dim);
  std::vector<double> out(raw.size());
  for (size_t r = 0; r < nr; ++r)
    for (size_t c = 0; c < 3; ++c)
      for (size_t p = 0; p < np; ++p) out[(r * 3 + c) * np + p] = raw[r * sr + c * sc + p * sp];
  return out;
}

BoundarySide read_side(const std::string& path, int expected_points, BoundaryLayout layout) {
  NcFile f(path, NcFile::Mode::read);
  const SideLayout L = layout == BoundaryLayout::by_position ? layout_by_position(f) : layout_by_name(f);
  BoundarySide s;
  s.path = path;
  s.points = static_cast<int>(f.dim_len(L.point_dim));
  const size_t ncomp = f.dim_len(L.component_dim), nt = f.dim_len(L.record_dim);
  if (s.points != expected_points)
    throw Error(path + ": dimension '" + f.dim_name(L.point_dim) + "' is " + std::to_string(s.points) +
                " but the grid side has " + std::to_string(expected_points) + " nodes");
  if (ncomp != 3) throw Error(path + ": dimension '" + f.dim_name(L.component_dim) + "' must be 3 (u, v, eta)");
  if (nt < 2)
    throw Error(path + ": dimension '" + f.dim_name(L.record_dim) + "' has " + std::to_string(nt) +
                " records: a boundary input needs 2 or more");
  const auto dims = f.var_dims(L.vals);  // by name, any order of the three is read
  if (layout == BoundaryLayout::by_position &&
      (dims.size() != 3 || dims[0] != L.record_dim || dims[1] != L.component_dim || dims[2] != L.point_dim))
    throw Error(path + ": variable '" + f.var_name(L.vals) + "' must be stored as (tim, uvq, pnt)");
  s.vals = read_vals(f, L);
  s.time = f.read_double(L.time);
  if (s.time.size() != nt) throw Error(path + ": variable '" + f.var_name(L.time) + "' must have one value per record");
  for (double v : s.vals)
    if (!std::isfinite(v)) throw Error(path + ": variable '" + f.var_name(L.vals) + "' has non-finite values");
  for (size_t k = 0; k + 1 < s.time.size(); ++k)
    if (!(s.time[k + 1] > s.time[k])) throw Error(path + ": variable '" + f.var_name(L.time) + "' is not increasing");
  for (double t : s.time)
    if (!std::isfinite(t)) throw Error(path + ": variable '" + f.var_name(L.time) + "' has non-finite values");
  return s;
}

}  // namespace

BoundaryInput::BoundaryInput(const std::string& base, const std::string& stem, const Grid& grid, double still_sea_threshold_m)
    : BoundaryInput({base + "_" + stem + "_west.nc", base + "_" + stem + "_east.nc", base + "_" + stem + "_south.nc",
                     base + "_" + stem + "_north.nc"},
                    grid, still_sea_threshold_m, base + "_" + stem + "_*.nc") {}

BoundaryInput::BoundaryInput(const std::array<std::string, 4>& side_files, const Grid& grid, double still_sea_threshold_m,
                             const std::string& label, BoundaryLayout layout) {
  const bool xrun = grid.nx > 2, yrun = grid.ny > 2;
  std::optional<BoundarySide>* sides[4] = {&west_, &east_, &south_, &north_};
  const bool swept[4] = {xrun, xrun, yrun, yrun};
  const char* names[4] = {"west", "east", "south", "north"};
  int first = -1;  // the first side with a file: its records are the input's
  for (int k = 0; k < 4; ++k) {
    const std::string& file = side_files[static_cast<size_t>(k)];
    if (!swept[k] || file.empty()) continue;  // not swept, or still water outside
    try {
      *sides[k] = read_side(file, k < 2 ? grid.ny : grid.nx, layout);
    } catch (const Error& e) {
      throw BoundarySideError(k, e.what());
    }
    files_.push_back(file);
    if (first < 0) {
      first = k;
      time_ = (*sides[k])->time;
    } else if ((*sides[k])->time.size() != time_.size()) {
      throw BoundarySideError(k, file + ": has " + std::to_string((*sides[k])->time.size()) + " records but the " +
                                     names[first] + " file has " + std::to_string(time_.size()));
    }
  }
  if (!xrun && !yrun) throw Error("boundary input: the grid has no open side to force (nx and ny <= 2)");
  if (first < 0) throw Error(label + ": no side of the grid has a boundary file");
  records_ = static_cast<int>(time_.size());
  // Start record: the first one whose max |eta| over all active sides reaches the still-sea threshold.
  int start = -1;
  for (int k = 0; k < records_ && start < 0; ++k)
    if (max_abs_eta(k) >= still_sea_threshold_m) start = k;
  if (start < 0 || start == records_ - 1)
    throw Error(label + ": boundary signal below the still-sea threshold " + std::to_string(still_sea_threshold_m) +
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

BoundaryInput::BoundaryInput(const Grid& grid, double still_sea_threshold_m) : still_sea_threshold_m_(still_sea_threshold_m), streaming_(true) {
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
    if (max_abs_eta(records_ - 1) >= still_sea_threshold_m_) {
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
    if (!s) {  // a side without input (or not swept): still water outside
      std::fill(out.begin(), out.end(), 0.0);
      return;
    }
    for (int p = 0; p < s->points; ++p)
      for (int c = 0; c < 3; ++c)
        out[static_cast<size_t>(p) * 3 + c] = s->at(r - 1, c, p) * w + s->at(r, c, p) * (1.0 - w);
  };
  side(west_, west);
  side(east_, east);
  side(south_, south);
  side(north_, north);
}

BoundaryInput::Progress BoundaryInput::progress() const {
  Progress p;
  p.records = records_;
  p.start_record = start_record_;
  p.irec = irec_;
  p.active = active_;
  p.found_start = found_start_;
  p.start_time = start_time_;
  if (!streaming_) return p;  // file input: the records are the files'
  p.time = time_;
  const std::optional<BoundarySide>* sides[4] = {&west_, &east_, &south_, &north_};
  for (int k = 0; k < 4; ++k)
    if (*sides[k]) p.vals[static_cast<size_t>(k)] = (*sides[k])->vals;
  return p;
}

void BoundaryInput::restore(const Progress& p) {
  const bool fits_records = streaming_ ? p.time.size() == static_cast<size_t>(p.records) : p.records == records_;
  if (!fits_records || p.irec < 0 || (p.records > 0 && p.irec >= p.records))
    throw Error("boundary input: the checkpoint's records do not fit this input");
  if (streaming_) {
    std::optional<BoundarySide>* sides[4] = {&west_, &east_, &south_, &north_};
    for (int k = 0; k < 4; ++k) {
      const std::vector<double>& v = p.vals[static_cast<size_t>(k)];
      if (!*sides[k]) {
        if (!v.empty()) throw Error("boundary input: the checkpoint forces a side this grid does not have");
        continue;
      }
      BoundarySide& b = **sides[k];
      if (v.size() != p.time.size() * 3 * static_cast<size_t>(b.points))
        throw Error("boundary input: the checkpoint's side records do not fit this grid");
      b.vals = v;
      b.time = p.time;
    }
    time_ = p.time;
    records_ = p.records;
    start_record_ = p.start_record;
    found_start_ = p.found_start;
    start_time_ = p.start_time;
  }
  irec_ = p.irec;
  active_ = p.active;
}

}  // namespace scarp
