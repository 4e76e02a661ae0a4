// interpolation.cpp — locate() and the interpolation of a field on a source lattice onto a grid (docs/scheme.md §4.3).
#include "interpolation.hpp"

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

}  // namespace scarp
