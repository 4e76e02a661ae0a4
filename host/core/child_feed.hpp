// child_feed.hpp — how a parent grid feeds a nested grid (docs/scheme.md §10.1): the interpolation from the parent's
// lattice onto the child's boundary nodes, the arrival test, and the four side records. The engine (nest_tree.hpp)
// uses it for children run in the same process and for Cliffs' feed files alike; `scarp boundary-from-sea` uses
// the interpolation alone.
#pragma once

#include <string>
#include <vector>

#include "../../backends/backend.hpp"
#include "decomposition.hpp"
#include "grid.hpp"

namespace scarp {

// The interpolation of docs/scheme.md §10.1 from a parent lattice (x, y) onto the boundary nodes of a child
// lattice (xc, yc) inside it: the brackets and weights of locate() per side, and the two-stage bilinear
// interpolation (across the side between two parent lines, then along the side). Shared by the feed of a
// nested grid (ChildFeed, with its static land mask) and by `scarp boundary-from-sea` (sea-state files, no mask).
class FeedInterpolation {
 public:
  FeedInterpolation(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& xc,
                    const std::vector<double>& yc);
  int m() const { return static_cast<int>(SN_i_.size()); }  // child nodes along x (south/north side points)
  int l() const { return static_cast<int>(WE_j_.size()); }  // child nodes along y (west/east side points)
  // The parent block covering the child, 0-based and inclusive: columns i_first..i_last, rows k_first..k_last.
  int i_first() const { return SN_i_.front(); }
  int i_last() const { return SN_i_.back() + 1; }
  int k_first() const { return WE_j_.front(); }
  int k_last() const { return WE_j_.back() + 1; }

  // The four sides' (u, v, eta) per child boundary node: west/east l values, south/north m values, [p*3 + c].
  // value(i, k, w, out) writes the three components of parent node (i, k) (0-based), each multiplied by w.
  template <class NodeValue>
  void sides(const NodeValue& value, std::vector<double>& west, std::vector<double>& east,
             std::vector<double>& south, std::vector<double>& north) const;

 private:
  int S_j_, N_j_, W_i_, E_i_;       // parent row/column left of the child's south, north, west, east side
  double S_w_, N_w_, W_w_, E_w_;    // their locate() weights
  std::vector<int> SN_i_, WE_j_;    // per child column p (m) / row q (l): parent column / row bracket
  std::vector<double> SN_w_, WE_w_; // their weights
};

template <class NodeValue>
void FeedInterpolation::sides(const NodeValue& value, std::vector<double>& west, std::vector<double>& east,
                              std::vector<double>& south, std::vector<double>& north) const {
  double a[3], b[3];
  // West/east: a column value per parent row, then interpolation along the child's rows.
  auto column_side = [&](int ic, double wc, std::vector<double>& out) {
    const int k0 = k_first(), k1 = k_last();
    std::vector<double> col(static_cast<size_t>(k1 - k0 + 1) * 3);
    for (int k = k0; k <= k1; ++k) {
      value(ic, k, wc, a);
      value(ic + 1, k, 1.0 - wc, b);
      for (int c = 0; c < 3; ++c) col[static_cast<size_t>(k - k0) * 3 + c] = a[c] + b[c];
    }
    out.resize(WE_j_.size() * 3);
    for (size_t q = 0; q < WE_j_.size(); ++q) {
      const size_t r = static_cast<size_t>(WE_j_[q] - k0);
      for (int c = 0; c < 3; ++c)
        out[q * 3 + c] = col[r * 3 + c] * WE_w_[q] + col[(r + 1) * 3 + c] * (1.0 - WE_w_[q]);
    }
  };
  // South/north: a row value per parent column, then interpolation along the child's columns.
  auto row_side = [&](int kr, double wr, std::vector<double>& out) {
    const int i0 = i_first(), i1 = i_last();
    std::vector<double> row(static_cast<size_t>(i1 - i0 + 1) * 3);
    for (int i = i0; i <= i1; ++i) {
      value(i, kr, wr, a);
      value(i, kr + 1, 1.0 - wr, b);
      for (int c = 0; c < 3; ++c) row[static_cast<size_t>(i - i0) * 3 + c] = a[c] + b[c];
    }
    out.resize(SN_i_.size() * 3);
    for (size_t p = 0; p < SN_i_.size(); ++p) {
      const size_t r = static_cast<size_t>(SN_i_[p] - i0);
      for (int c = 0; c < 3; ++c)
        out[p * 3 + c] = row[r * 3 + c] * SN_w_[p] + row[(r + 1) * 3 + c] * (1.0 - SN_w_[p]);
    }
  };
  column_side(W_i_, W_w_, west);
  column_side(E_i_, E_w_, east);
  row_side(S_j_, S_w_, south);
  row_side(N_j_, N_w_, north);
}

// One child grid fed by its parent (docs/scheme.md §10.1): the interpolation set-up, the arrival test and the
// four side records.
class ChildFeed {
 public:
  // The child's lattice xc, yc must lie inside the parent's (nesting_problem, nesting.hpp, checks it).
  ChildFeed(const std::string& name, const std::vector<double>& xc, const std::vector<double>& yc, const Grid& parent,
            double still_sea_threshold_m, double min_flow_depth_m);
  const std::string& name() const { return name_; }
  bool arrived() const { return arrived_; }
  // A run resumed from a checkpoint: whether the wave had arrived (arrived() then).
  void restore_arrived(bool arrived) { arrived_ = arrived; }
  // The arrival test over the parent nodes inside `region` (owned nodes: the whole grid in one process, a rank's
  // block in an MPI run) of the parent's state `s` of the nodes `held` (x fastest, dep included): whether one of
  // them shows the wave. The test over the whole footprint is the OR of it over a partition (the caller's), and
  // then set_arrived() records the answer.
  bool arrival_seen(const State& s, const NodeRect& held, const NodeRect& region) const;
  void set_arrived() { arrived_ = true; }
  // The parent nodes sides() reads (whole-grid indices, ascending, each once).
  std::vector<GlobalIndex> side_nodes() const;
  // The four sides' (u, v, eta) per child boundary node: west/east l values, south/north m values, [p*3 + c], from
  // the parent's values at side_nodes() (`at`: cel, xvel, yvel and dep, one value per listed node, Solver::state_at).
  void sides(const State& at, const std::vector<GlobalIndex>& nodes, std::vector<double>& west,
             std::vector<double>& east, std::vector<double>& south, std::vector<double>& north) const;
  int m() const { return interp_.m(); }
  int l() const { return interp_.l(); }

 private:
  // The weighted (u, v, eta) of a parent node with cel c, velocities u, v and depth dep (0 on land).
  void value(double c, double u, double v, double dep, double w, double out[3]) const;
  std::string name_;
  int parent_nx_;  // the parent's nodes along x
  double still_sea_threshold_m_, min_flow_depth_m_;
  FeedInterpolation interp_;
  bool arrived_ = false;
};

}  // namespace scarp
