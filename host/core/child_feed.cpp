// child_feed.cpp — the parent-to-child interpolation, the arrival test and the side records.
#include "child_feed.hpp"

#include <algorithm>
#include <cmath>

#include "../../backends/error.hpp"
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

bool ChildFeed::arrival_seen(const State& s, const NodeRect& held, const NodeRect& region) const {
  const double tenth = static_cast<double>(0.1f);
  const int k0 = std::max(interp_.k_first(), region.j0), k1 = std::min(interp_.k_last(), region.j0 + region.ny - 1);
  const int i0 = std::max(interp_.i_first(), region.i0), i1 = std::min(interp_.i_last(), region.i0 + region.nx - 1);
  for (int k = k0; k <= k1; ++k) {
    for (int i = i0; i <= i1; ++i) {
      const size_t n = static_cast<size_t>(k - held.j0) * static_cast<size_t>(held.nx) + static_cast<size_t>(i - held.i0);
      if (!(s.dep[n] > min_flow_depth_m_)) continue;
      const double c = s.cel[n];
      if (std::fabs(surface_elevation(c, s.dep[n])) > tenth * still_sea_threshold_m_ ||
          (std::fabs(s.xvel[n]) + std::fabs(s.yvel[n])) * c > still_sea_threshold_m_)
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

void ChildFeed::value(double c, double u, double v, double dep, double w, double out[3]) const {
  if (dep > min_flow_depth_m_) {
    out[0] = w * u;
    out[1] = w * v;
    out[2] = w * surface_elevation(c, dep);
  } else {
    out[0] = out[1] = out[2] = 0.0;
  }
}

void ChildFeed::sides(const State& at, const std::vector<GlobalIndex>& nodes, std::vector<double>& west,
                      std::vector<double>& east, std::vector<double>& south, std::vector<double>& north) const {
  interp_.sides(
      [&](int i, int k, double w, double out[3]) {
        const GlobalIndex node = global_index(i, k, parent_nx_);
        const auto it = std::lower_bound(nodes.begin(), nodes.end(), node);
        if (it == nodes.end() || *it != node) throw Error(name_ + ": a side node of the feed was not fetched");
        const size_t n = static_cast<size_t>(it - nodes.begin());
        value(at.cel[n], at.xvel[n], at.yvel[n], at.dep[n], w, out);
      },
      west, east, south, north);
}

}  // namespace scarp
