// metrics.hpp — helpers shared by the regression tests: reading the benchmark text files (CRLF, NaN,
// '#' comments), linear interpolation without extrapolation, the NRMSD / MAX / runup error measures of
// data/METRICS.md, sampling a 1-D model run in space and time, the BP1/BP4 solitary-wave set-up and the
// Cliffs initial-condition files (docs/scheme.md §4).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "host/core/grid.hpp"
#include "host/core/netcdf.hpp"
#include "host/core/solver.hpp"
#include "kernels/portable.h"

namespace scarp_test {

inline const double kNaN = std::numeric_limits<double>::quiet_NaN();

inline std::string data_path(const std::string& rel) { return std::string(SCARP_DATA_DIR) + "/" + rel; }

// ------------------------------------------------------------------------------------------------------------
// Text tables

// Numeric rows of a whitespace-separated text file. CR characters are dropped, lines starting with '#' and
// blank lines are skipped, the first `skip` lines are skipped whatever they hold. "NaN" reads as NaN. A row
// keeps only as many values as it has tokens (canonical_ts.txt has 2 or 4).
inline std::vector<std::vector<double>> read_table(const std::string& path, int skip = 0) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::vector<double>> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (n++ < skip) continue;
    line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
    size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    std::string tok;
    std::vector<double> row;
    while (ss >> tok) {
      char* end = nullptr;
      double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') throw std::runtime_error(path + ": not a number: '" + tok + "'");
      row.push_back(v);
    }
    rows.push_back(row);
  }
  return rows;
}

// A series of (x, value) pairs.
struct Series {
  std::vector<double> x, v;
  size_t size() const { return x.size(); }
};

// Columns (cx, cv) of the rows that have them, optionally sorted by x (stable, so duplicated x keep their order).
inline Series columns(const std::vector<std::vector<double>>& rows, size_t cx, size_t cv, bool sort = false) {
  std::vector<std::pair<double, double>> p;
  for (const auto& r : rows)
    if (r.size() > std::max(cx, cv)) p.emplace_back(r[cx], r[cv]);
  if (sort)
    std::stable_sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Series s;
  for (const auto& q : p) {
    s.x.push_back(q.first);
    s.v.push_back(q.second);
  }
  return s;
}

// ------------------------------------------------------------------------------------------------------------
// Interpolation

// Linear interpolation of (xs, ys), xs increasing, at x. NaN outside [xs.front(), xs.back()] (no extrapolation)
// or where a bracketing value with non-zero weight is NaN.
inline double interp_linear(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.empty() || !(x >= xs.front()) || !(x <= xs.back())) return kNaN;
  size_t i = static_cast<size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  if (i == 0) i = 1;
  if (i >= xs.size()) i = xs.size() - 1;
  const double x0 = xs[i - 1], x1 = xs[i];
  const double w = (x1 - x) / (x1 - x0);  // weight of the left node
  const double a = ys[i - 1], b = ys[i];
  if (w == 1.0) return a;
  if (w == 0.0) return b;
  return a * w + b * (1.0 - w);
}

// ------------------------------------------------------------------------------------------------------------
// Error measures (data/METRICS.md §2-§4)

struct Errors {
  int n = 0;               // points compared
  int skipped_ref = 0;     // reference NaN (dry in the analytic solution)
  int skipped_model = 0;   // reference valid but model dry / outside
  double rms = kNaN;       // sqrt(mean (m - o)^2)
  double nrmsd = kNaN;     // rms / (max o - min o), METRICS §2
  double nrmsd_max = kNaN; // rms / max |o|, Cliffs' possible normaliser
  double max_err = kNaN;   // (max m - max o) / max o, METRICS §3
  double max_m = kNaN, max_o = kNaN;
};

// model and ref sampled at the same points; NaN marks "dry / not available" in either.
inline Errors compare(const std::vector<double>& model, const std::vector<double>& ref) {
  Errors e;
  double s2 = 0, omin = 1e300, omax = -1e300, oabs = 0, mmax = -1e300;
  for (size_t i = 0; i < ref.size(); ++i) {
    if (std::isnan(ref[i])) {
      ++e.skipped_ref;
      continue;
    }
    if (std::isnan(model[i])) {
      ++e.skipped_model;
      continue;
    }
    ++e.n;
    const double d = model[i] - ref[i];
    s2 += d * d;
    omin = std::min(omin, ref[i]);
    omax = std::max(omax, ref[i]);
    oabs = std::max(oabs, std::fabs(ref[i]));
    mmax = std::max(mmax, model[i]);
  }
  if (e.n == 0) return e;
  e.rms = std::sqrt(s2 / e.n);
  e.nrmsd = e.rms / (omax - omin);
  e.nrmsd_max = e.rms / oabs;
  e.max_m = mmax;
  e.max_o = omax;
  e.max_err = (mmax - omax) / omax;
  return e;
}

inline std::string pct(double v, int prec = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << 100.0 * v << "%";
  return s.str();
}

inline std::string describe(const Errors& e) {
  std::ostringstream s;
  s << "NRMSD " << pct(e.nrmsd) << " (NRMSD_max " << pct(e.nrmsd_max) << "), MAX " << pct(e.max_err)
    << " [model max " << std::setprecision(5) << e.max_m << ", ref max " << e.max_o << "], n=" << e.n
    << ", skipped: ref NaN " << e.skipped_ref << ", model dry " << e.skipped_model;
  return s.str();
}

inline double rel_err(double model, double ref) { return (model - ref) / ref; }

// ------------------------------------------------------------------------------------------------------------
// Sampling a 1-D run (row 0 of the grid) in space and time

// The surface elevation of row 0 with NaN on dry nodes (c <= celmin).
inline std::vector<double> eta_row(const scarp::Grid& g, const scarp::State& s, double celmin) {
  std::vector<double> e(static_cast<size_t>(g.nx), kNaN);
  for (int i = 0; i < g.nx; ++i)
    if (s.cel[static_cast<size_t>(i)] > celmin) e[static_cast<size_t>(i)] = scarp::elevation(s, static_cast<size_t>(i));
  return e;
}

// Linear in time between two snapshots; NaN if either is NaN (dry at one of the two steps).
inline double interp_time(double a, double b, double w_b) {
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  if (w_b == 0.0) return a;
  if (w_b == 1.0) return b;
  return a * (1.0 - w_b) + b * w_b;
}

// Runs a 1-D solver with a fixed dt and collects, by linear interpolation in x (between nodes) and in time
// (between steps), the model surface elevation at requested (t, x) points. A point is NaN where a bracketing
// node with non-zero weight is dry at one of the two bracketing steps. Also tracks the run-up.
class Run1D {
 public:
  Run1D(const scarp::Grid& g, double dt, double min_flow_depth_m, double manning_n_squared, const scarp::State& init)
      : g_(g), dt_(dt), solver_(g, dt, min_flow_depth_m, manning_n_squared) {
    solver_.set_state(init);
    prev_ = eta_row(g_, init, solver_.celmin());
  }

  scarp::Solver& solver() { return solver_; }
  double time() const { return dt_ * static_cast<double>(solver_.steps()); }

  // A request: profile (fixed t, many x) or gauge (fixed x, many t). Results fill `out` (same size).
  struct Request {
    std::vector<double> t, x;  // one entry per point
    std::vector<double> out;
  };
  size_t add(const std::vector<double>& t, const std::vector<double>& x) {
    Request r{t, x, std::vector<double>(t.size(), kNaN)};
    reqs_.push_back(std::move(r));
    return reqs_.size() - 1;
  }
  const std::vector<double>& result(size_t id) const { return reqs_[id].out; }

  // Advances until time >= t_end, sampling every request point with t in (t_prev, t_now] (t = 0 from the
  // initial state).
  void run_until(double t_end) {
    if (!started_) {
      sample(0.0, 0.0, prev_, prev_, true);
      started_ = true;
    }
    while (time() < t_end - 1e-9) {
      const double t0 = time();
      solver_.step();
      const scarp::State& s = solver_.state();
      std::vector<double> now = eta_row(g_, s, solver_.celmin());
      track_runup(s);
      sample(t0, time(), prev_, now, false);
      prev_ = std::move(now);
    }
  }

  // Run-up: the highest min_flow_depth_m elevation (-dep) of a wet node at the end of any step, and the step at which
  // it was reached.
  double max_wet_ground() const { return max_wet_ground_; }
  double max_wet_ground_time() const { return max_wet_ground_t_; }

 private:
  void sample(double t0, double t1, const std::vector<double>& a, const std::vector<double>& b, bool initial) {
    for (auto& r : reqs_) {
      for (size_t k = 0; k < r.t.size(); ++k) {
        const double t = r.t[k];
        if (initial ? !(t == 0.0) : !(t > t0 && t <= t1 + 1e-12)) continue;
        const double ea = interp_linear(g_.x, a, r.x[k]);
        const double eb = interp_linear(g_.x, b, r.x[k]);
        const double wb = initial ? 1.0 : std::min(1.0, (t - t0) / (t1 - t0));
        r.out[k] = interp_time(ea, eb, wb);
      }
    }
  }
  void track_runup(const scarp::State& s) {
    for (int i = 0; i < g_.nx; ++i) {
      if (s.cel[static_cast<size_t>(i)] > solver_.celmin() && -g_.dep[static_cast<size_t>(i)] > max_wet_ground_) {
        max_wet_ground_ = -g_.dep[static_cast<size_t>(i)];
        max_wet_ground_t_ = time();
      }
    }
  }

  scarp::Grid g_;
  double dt_;
  scarp::Solver solver_;
  std::vector<double> prev_;
  std::vector<Request> reqs_;
  bool started_ = false;
  double max_wet_ground_ = -1e300, max_wet_ground_t_ = kNaN;
};

// MaxE of docs/scheme.md §8 at the leftmost node that was ever wet (hmax > celmin): the highest water level reached
// at the highest flooded node, Cliffs' run-up estimate. Returns (node index 0-based, MaxE).
inline std::pair<int, double> runup_maxe(const scarp::Grid& g, const scarp::State& s, double celmin) {
  for (int i = 0; i < g.nx; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (s.hmax[k] > celmin) return {i, (s.hmax[k] * s.hmax[k]) / SCARP_G - s.dep[k]};
  }
  return {-1, kNaN};
}

// ------------------------------------------------------------------------------------------------------------
// BP1 / BP4 solitary wave (data/bp01_analytic_beach/README.md)

constexpr double kCotBeta = 19.85;

struct Solitary {
  double H, gamma, L, X1;
};
inline Solitary solitary(double H_over_d) {
  Solitary s;
  s.H = H_over_d;
  s.gamma = std::sqrt(3.0 * H_over_d / 4.0);
  s.L = std::acosh(std::sqrt(20.0)) / s.gamma;
  s.X1 = kCotBeta + s.L;
  return s;
}

// eta = H sech^2(gamma (x - X1)), u = -sqrt(g/d) eta on the wet nodes (dep > 0); zero on land. d = 1 m.
inline scarp::State solitary_state(const scarp::Grid& g, const Solitary& w, double min_flow_depth_m) {
  std::vector<double> eta(g.size(), 0.0), u(g.size(), 0.0), v(g.size(), 0.0);
  for (int i = 0; i < g.nx; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (!(g.dep[k] > 0)) continue;
    const double ch = std::cosh(w.gamma * (g.x[k] - w.X1));
    eta[k] = w.H / (ch * ch);
    u[k] = -std::sqrt(SCARP_G / 1.0) * eta[k];
  }
  return scarp::make_state(g, eta, u, v, min_flow_depth_m);
}

// ------------------------------------------------------------------------------------------------------------
// Cliffs IC files (docs/scheme.md §4): 1-D x source, last variable read through float32, values < -1e10 -> 0,
// locate + linear weights, added only inside [xs(1) - zero, xs(n) + zero].

inline std::vector<double> read_cliffs_ic_1d(const std::string& path, const scarp::Grid& g) {
  scarp::NcFile f(path, scarp::NcFile::Mode::read);
  int xdim = -1, xvar = -1;
  for (int d = 0; d < f.ndims(); ++d) {
    const std::string n = f.dim_name(d).substr(0, 3);
    if (n == "xxx" || n == "lon") xdim = d;
  }
  for (int v = 0; v < f.nvars(); ++v) {
    const std::string n = f.var_name(v).substr(0, 3);
    if (n == "xxx" || n == "lon") xvar = v;
  }
  if (xdim < 0 || xvar < 0) throw std::runtime_error(path + ": no x dimension/variable");
  const std::vector<double> xs = f.read_double(xvar);
  const size_t nxs = f.dim_len(xdim);
  const int last = f.nvars() - 1;
  const std::vector<float> raw = f.read_float(last, {0, 0, 0}, {1, 1, nxs});
  std::vector<double> q(raw.size());
  for (size_t k = 0; k < raw.size(); ++k) q[k] = raw[k] < -1.0e10 ? 0.0 : static_cast<double>(raw[k]);
  const double zero = static_cast<double>(1e-21f);
  const double x1 = xs.front() - zero, x2 = xs.back() + zero;
  std::vector<double> out(g.size(), 0.0);
  const int m = static_cast<int>(xs.size());
  for (int i = 0; i < g.nx; ++i) {
    const double xp = g.x[static_cast<size_t>(i)];
    if (xp < x1 || xp > x2) continue;
    int ip = 1, ip2 = m;  // locate, 1-based as in §4.3
    while (ip + 2 <= ip2) {
      const int med = (ip + ip2) / 2;
      if (xp > xs[static_cast<size_t>(med - 1)]) ip = med; else ip2 = med;
    }
    const double w = (xs[static_cast<size_t>(ip)] - xp) / (xs[static_cast<size_t>(ip)] - xs[static_cast<size_t>(ip - 1)]);
    const double val = q[static_cast<size_t>(ip - 1)] * w + q[static_cast<size_t>(ip)] * (1.0 - w);
    for (int j = 0; j < g.ny; ++j) out[g.at(i, j)] += val;
  }
  return out;
}

// The state of a Cliffs surface-deformation IC (quake = 0): cel <- dep + I[eta], xvel = I[u] (§4.2).
inline scarp::State cliffs_ic_state(const scarp::Grid& g, const std::string& prefix, double min_flow_depth_m) {
  std::vector<double> eta = read_cliffs_ic_1d(prefix + "_h.nc", g);
  std::vector<double> u = read_cliffs_ic_1d(prefix + "_u.nc", g);
  std::vector<double> v(g.size(), 0.0);
  return scarp::make_state(g, eta, u, v, min_flow_depth_m);
}

// ------------------------------------------------------------------------------------------------------------
// Export for the validation report: when the environment variable SCARP_VALIDATION_EXPORT names a directory, a
// test writes the series it compares and the figures it asserts there (validation/analytic.py runs the test and
// plots them); otherwise nothing is written. Values with 17 significant digits, NaN as "nan".

inline bool exporting() { return std::getenv("SCARP_VALIDATION_EXPORT") != nullptr; }

inline std::ofstream export_file(const std::string& name) {
  const std::string path = std::string(std::getenv("SCARP_VALIDATION_EXPORT")) + "/" + name + ".csv";
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << std::setprecision(17);
  return f;
}

// Columns of equal length under a header line: `<name>.csv`.
inline void export_columns(const std::string& name, const std::vector<std::string>& header,
                           const std::vector<std::vector<double>>& cols) {
  if (!exporting()) return;
  std::ofstream f = export_file(name);
  for (size_t c = 0; c < header.size(); ++c) f << (c ? "," : "") << header[c];
  f << "\n";
  for (size_t r = 0; r < cols.front().size(); ++r) {
    for (size_t c = 0; c < cols.size(); ++c) f << (c ? "," : "") << cols[c][r];
    f << "\n";
  }
}

// Named figures, one "key,value" line each: `<name>.csv`.
inline void export_values(const std::string& name, const std::vector<std::pair<std::string, double>>& values) {
  if (!exporting()) return;
  std::ofstream f = export_file(name);
  f << "key,value\n";
  for (const auto& [k, v] : values) f << k << "," << v << "\n";
}

// The Errors of one comparison as named figures, keys prefixed by `tag`.
inline std::vector<std::pair<std::string, double>> error_values(const std::string& tag, const Errors& e) {
  return {{tag + "n", e.n}, {tag + "nrmsd", e.nrmsd}, {tag + "nrmsd_max", e.nrmsd_max}, {tag + "max_err", e.max_err}};
}

// ------------------------------------------------------------------------------------------------------------

struct Stopwatch {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

}  // namespace scarp_test
