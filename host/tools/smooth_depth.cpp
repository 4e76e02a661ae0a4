// smooth_depth.cpp — depth_ssl's open-water and coastline passes (docs/scheme.md §11.1).
#include "smooth_depth.hpp"

#include <cmath>
#include <cstddef>

namespace scarp {

namespace {

// One grid line: nodes start, start + stride, ..., (length nodes) of the depth array.
struct Line {
  double* depth;  // first node of the line
  size_t stride;  // distance between consecutive nodes of the line, in array elements
  int length;     // nodes in the line
  double& operator[](int k) const { return depth[static_cast<size_t>(k) * stride]; }
};

// Scratch arrays of one line, reused from line to line.
struct LineScratch {
  std::vector<double> q;   // sqrt(depth) on wet nodes, m^(1/2); 0 on land (never used there)
  std::vector<char> wet;   // 1 where depth >= depmin
  void fit(int length) {
    q.resize(static_cast<size_t>(length));
    wet.resize(static_cast<size_t>(length));
  }
};

// Open water, one line (§11.1 step 1). Returns the number of nodes whose value changed.
long open_water_line(const Line& line, double alpha, double depmin, LineScratch& s) {
  s.fit(line.length);
  for (int k = 0; k < line.length; ++k) {
    s.wet[k] = !(line[k] < depmin);
    s.q[k] = s.wet[k] ? std::sqrt(line[k]) : 0.0;
  }
  long adjusted = 0;
  for (int k = 1; k + 1 < line.length; ++k) {
    if (!(s.wet[k - 1] && s.wet[k] && s.wet[k + 1])) continue;
    if (s.q[k + 1] / s.q[k] > alpha || s.q[k - 1] / s.q[k] > alpha) {
      s.q[k] = (s.q[k - 1] + s.q[k + 1]) / 2.0;  // uses the updated q[k-1] (Gauss-Seidel)
      const double smoothed = s.q[k] * s.q[k];
      adjusted += smoothed != line[k];  // a re-adjustment to the same value is not a change
      line[k] = smoothed;
    }
  }
  return adjusted;
}

// Coastline, one line (§11.1 step 2). Returns the number of nodes whose value changed.
long coastline_line(const Line& line, double alpha_squared, double depmin, LineScratch& s) {
  s.fit(line.length);
  for (int k = 0; k < line.length; ++k) s.wet[k] = !(line[k] < depmin);  // fixed for the whole line
  long adjusted = 0;
  for (int k = 1; k + 1 < line.length; ++k) {
    if (!s.wet[k] || s.wet[k - 1] == s.wet[k + 1]) continue;  // needs exactly one dry neighbour
    const double D = s.wet[k - 1] ? line[k - 1] : line[k + 1];  // depth of the wet neighbour (current value)
    if (D / line[k] > alpha_squared) {
      const double limited = D / alpha_squared;
      adjusted += limited != line[k];  // D/(D/alpha^2) can exceed alpha^2 by rounding: not a change
      line[k] = limited;
    }
  }
  return adjusted;
}

}  // namespace

SmoothingReport smooth_depth(std::vector<double>& depth, int nx, int ny, const SmoothingOptions& o,
                             const std::function<void(SmoothingStage, const SmoothingPass&)>& on_pass) {
  const double alpha_squared = o.ratio * o.ratio;
  LineScratch scratch;
  // One pass of a stage: every column (stride nx, ny nodes), then every row (stride 1, nx nodes).
  auto pass = [&](int number, auto&& line_rule) {
    SmoothingPass p;
    p.number = number;
    for (int i = 0; i < nx; ++i)
      p.column_adjustments += line_rule(Line{depth.data() + i, static_cast<size_t>(nx), ny});
    for (int j = 0; j < ny; ++j)
      p.row_adjustments += line_rule(Line{depth.data() + static_cast<size_t>(j) * nx, 1, nx});
    return p;
  };
  auto stage = [&](SmoothingStage which, std::vector<SmoothingPass>& passes, auto&& line_rule) {
    for (int n = 1; n <= o.max_passes; ++n) {
      passes.push_back(pass(n, line_rule));
      if (on_pass) on_pass(which, passes.back());
      if (passes.back().adjustments() == 0) break;
    }
  };
  SmoothingReport report;
  stage(SmoothingStage::open_water, report.open_water,
        [&](const Line& line) { return open_water_line(line, o.ratio, o.min_depth, scratch); });
  stage(SmoothingStage::coastline, report.coastline,
        [&](const Line& line) { return coastline_line(line, alpha_squared, o.min_depth, scratch); });
  return report;
}

}  // namespace scarp
