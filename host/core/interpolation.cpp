// interpolation.cpp — locate() and the interpolation of a field on a source lattice onto a grid (docs/scheme.md §4.3).
#include "interpolation.hpp"

#include <algorithm>
#include <climits>

namespace scarp {

namespace {
const double kCoordTolerance = static_cast<double>(1e-21f);  // acceptance window of a source lattice (Cliffs' zero)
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

// The one walk over the held nodes that I[q] sets, for add_interpolated and source_box: node(i, j, ii, a, jj, b)
// for a node of the 2-D case (source columns ii, ii+1 with weight a, rows jj, jj+1 with b); line_x(i, ii, a) for
// a column of a 1-row source, line_y(j, jj, b) for a row of a 1-column source.
template <class Node, class LineX, class LineY>
void walk_interpolation(const InitialConditions& ic, const Grid& grid, Node node, LineX line_x, LineY line_y) {
  const int nx = static_cast<int>(ic.xs.size()), ny = static_cast<int>(ic.ys.size());
  const double x1 = ic.xs.front() - kCoordTolerance, x2 = ic.xs.back() + kCoordTolerance;
  const double y1 = ic.ys.front() - kCoordTolerance, y2 = ic.ys.back() + kCoordTolerance;
  const NodeRect h = grid.held();
  if (nx > 2 && ny > 2) {
    for (int j = h.j0; j < h.j0 + h.ny; ++j) {
      if (!(grid.y[j] >= y1 && grid.y[j] <= y2)) continue;
      const Bracket by = locate(ic.ys, grid.y[j]);
      for (int i = h.i0; i < h.i0 + h.nx; ++i) {
        if (!(grid.x[i] >= x1 && grid.x[i] <= x2)) continue;
        const Bracket bx = locate(ic.xs, grid.x[i]);
        node(i, j, bx.ip, bx.w, by.ip, by.w);
      }
    }
  } else if (ny == 1 && nx > 2) {
    for (int i = h.i0; i < h.i0 + h.nx; ++i) {
      if (!(grid.x[i] >= x1 && grid.x[i] <= x2)) continue;
      const Bracket bx = locate(ic.xs, grid.x[i]);
      line_x(i, bx.ip, bx.w);
    }
  } else if (nx == 1 && ny > 2) {
    for (int j = h.j0; j < h.j0 + h.ny; ++j) {
      if (!(grid.y[j] >= y1 && grid.y[j] <= y2)) continue;
      const Bracket by = locate(ic.ys, grid.y[j]);
      line_y(j, by.ip, by.w);
    }
  }
  // any other source shape: nothing is applied (as in Cliffs)
}

void add_interpolated(const InitialConditions& ic, const std::vector<double>& q, const Grid& grid,
                      std::vector<double>& target, double sign, const NodeRect* box) {
  const NodeRect b = box ? *box : NodeRect{0, 0, static_cast<int>(ic.xs.size()), static_cast<int>(ic.ys.size())};
  auto Q = [&](int i, int j) {
    return sign * q[static_cast<size_t>(j - b.j0) * static_cast<size_t>(b.nx) + static_cast<size_t>(i - b.i0)];
  };
  const NodeRect h = grid.held();
  auto add = [&](int i, int j, double value) { target[grid.held_at(i, j)] = target[grid.held_at(i, j)] + value; };
  walk_interpolation(
      ic, grid,
      [&](int i, int j, int ii, double a, int jj, double w) {
        add(i, j, (Q(ii, jj) * a + Q(ii + 1, jj) * (1.0 - a)) * w + (Q(ii, jj + 1) * a + Q(ii + 1, jj + 1) * (1.0 - a)) * (1.0 - w));
      },
      [&](int i, int ii, double a) {
        const double value = Q(ii, 0) * a + Q(ii + 1, 0) * (1.0 - a);
        for (int j = h.j0; j < h.j0 + h.ny; ++j) add(i, j, value);
      },
      [&](int j, int jj, double w) {
        const double value = Q(0, jj) * w + Q(0, jj + 1) * (1.0 - w);
        for (int i = h.i0; i < h.i0 + h.nx; ++i) add(i, j, value);
      });
}

NodeRect source_box(const InitialConditions& ic, const Grid& grid) {
  int i0 = INT_MAX, i1 = -1, j0 = INT_MAX, j1 = -1;  // inclusive; none yet
  auto cover = [&](int ii, int ni, int jj, int nj) {
    i0 = std::min(i0, ii);
    i1 = std::max(i1, ii + ni - 1);
    j0 = std::min(j0, jj);
    j1 = std::max(j1, jj + nj - 1);
  };
  walk_interpolation(
      ic, grid, [&](int, int, int ii, double, int jj, double) { cover(ii, 2, jj, 2); },
      [&](int, int ii, double) { cover(ii, 2, 0, 1); }, [&](int, int jj, double) { cover(0, 1, jj, 2); });
  if (i1 < 0) return NodeRect{};
  return NodeRect{i0, j0, i1 - i0 + 1, j1 - j0 + 1};
}

}  // namespace scarp
