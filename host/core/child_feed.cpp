// child_feed.cpp — the parent-to-child interpolation, the arrival test and the side records.
#include "child_feed.hpp"

#include <algorithm>
#include <cmath>

#include "../../kernels/portable.h"
#include "interpolation.hpp"
#include "solver.hpp"

namespace scarp {

FeedInterpolation::FeedInterpolation(const std::vector<double>& x, const std::vector<double>& y,
                                     const std::vector<double>& xc, const std::vector<double>& yc) {
  Bracket b;
  b = locate(y, yc.front()); S_j_ = b.ip; S_w_ = b.w;
  b = locate(y, yc.back());  N_j_ = b.ip; N_w_ = b.w;
  b = locate(x, xc.front()); W_i_ = b.ip; W_w_ = b.w;
  b = locate(x, xc.back());  E_i_ = b.ip; E_w_ = b.w;
  for (double xp : xc) {
    b = locate(x, xp);
    SN_i_.push_back(b.ip);
    SN_w_.push_back(b.w);
  }
  for (double yp : yc) {
    b = locate(y, yp);
    WE_j_.push_back(b.ip);
    WE_w_.push_back(b.w);
  }
}

ChildFeed::ChildFeed(const std::string& name, const std::vector<double>& xc, const std::vector<double>& yc,
                     const Grid& parent, double still_sea_threshold_m, double min_flow_depth_m)
    : name_(name), parent_nx_(parent.nx), still_sea_threshold_m_(still_sea_threshold_m), min_flow_depth_m_(min_flow_depth_m), interp_(parent.x, parent.y, xc, yc) {}

bool ChildFeed::test_arrival(const State& s, const std::vector<double>& dep) {
  if (arrived_) return true;
  const NodeRect whole{interp_.i_first(), interp_.k_first(), interp_.i_last() - interp_.i_first() + 1,
                       interp_.k_last() - interp_.k_first() + 1};
  arrived_ = arrival_seen(s, dep, whole);
  return arrived_;
}

bool ChildFeed::arrival_seen(const State& s, const std::vector<double>& dep, const NodeRect& region) const {
  const double tenth = static_cast<double>(0.1f);
  const int k0 = std::max(interp_.k_first(), region.j0), k1 = std::min(interp_.k_last(), region.j0 + region.ny - 1);
  const int i0 = std::max(interp_.i_first(), region.i0), i1 = std::min(interp_.i_last(), region.i0 + region.nx - 1);
  for (int k = k0; k <= k1; ++k) {
    for (int i = i0; i <= i1; ++i) {
      const size_t n = static_cast<size_t>(k) * static_cast<size_t>(parent_nx_) + static_cast<size_t>(i);
      if (!(dep[n] > min_flow_depth_m_)) continue;
      const double c = s.cel[n];
      if (std::fabs(surface_elevation(c, dep[n])) > tenth * still_sea_threshold_m_ || (std::fabs(s.xvel[n]) + std::fabs(s.yvel[n])) * c > still_sea_threshold_m_)
        return true;
    }
  }
  return false;
}

std::vector<GlobalIndex> ChildFeed::side_nodes() const {
  std::vector<GlobalIndex> nodes;
  std::vector<double> w, e, s, n;
  interp_.sides(
      [&](int i, int k, double, double out[3]) {
        nodes.push_back(global_index(i, k, parent_nx_));
        out[0] = out[1] = out[2] = 0.0;
      },
      w, e, s, n);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

void ChildFeed::value(const State& s, const std::vector<double>& dep, int i, int k, double w, double out[3]) const {
  const size_t n = static_cast<size_t>(k) * static_cast<size_t>(parent_nx_) + static_cast<size_t>(i);
  if (dep[n] > min_flow_depth_m_) {
    const double c = s.cel[n];
    out[0] = w * s.xvel[n];
    out[1] = w * s.yvel[n];
    out[2] = w * surface_elevation(c, dep[n]);
  } else {
    out[0] = out[1] = out[2] = 0.0;
  }
}

void ChildFeed::sides(const State& s, const std::vector<double>& dep, std::vector<double>& west,
                      std::vector<double>& east, std::vector<double>& south, std::vector<double>& north) const {
  interp_.sides([&](int i, int k, double w, double out[3]) { value(s, dep, i, k, w, out); }, west, east, south, north);
}

}  // namespace scarp
