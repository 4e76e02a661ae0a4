// boundary_input.cpp — a grid's boundary input: the four side files or the records fed by a parent, and their
// time stepping (docs/scheme.md §5).
#include "boundary_input.hpp"

#include <algorithm>
#include <cmath>

#include "../../backends/error.hpp"
#include "netcdf.hpp"

namespace scarp {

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
  if (nt < 2)
    throw Error(path + ": dimension '" + f.dim_name(2) + "' has " + std::to_string(nt) +
                " records: a boundary input needs 2 or more");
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
  for (double t : s.time)
    if (!std::isfinite(t)) throw Error(path + ": variable '" + f.var_name(1) + "' has non-finite values");
  return s;
}

}  // namespace

BoundaryInput::BoundaryInput(const std::string& base, const std::string& stem, const Grid& grid, double still_sea_threshold_m)
    : BoundaryInput({base + "_" + stem + "_west.nc", base + "_" + stem + "_east.nc", base + "_" + stem + "_south.nc",
                     base + "_" + stem + "_north.nc"},
                    grid, still_sea_threshold_m, base + "_" + stem + "_*.nc") {}

BoundaryInput::BoundaryInput(const std::array<std::string, 4>& side_files, const Grid& grid, double still_sea_threshold_m,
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
