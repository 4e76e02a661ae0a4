// cliffs_params.cpp — the parameter-file reader. Each value line is read like a Fortran list-directed read:
// the first token is the value and the rest of the line is a comment; file-name lines are taken whole.
#include "cliffs_params.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "../../backends/error.hpp"
#include "../core/input_checks.hpp"

namespace scarp {

namespace {

class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    if (input_file_exists(path)) in_.open(path);  // a FIFO would block the open
    if (!in_) throw Error(path + ": cannot open the parameter file");
  }

  // The next `count` values of a list-directed read: tokens separated by blanks or commas, taken across
  // lines if one line has too few; the rest of the last line (a '/' or anything after the values) is ignored.
  std::vector<std::string> tokens(size_t count, const std::string& field) {
    std::vector<std::string> out;
    std::string line;
    while (out.size() < count) {
      if (!next(line)) throw Error(where() + ": missing value for '" + field + "' (file ends)");
      size_t pos = 0;
      while (out.size() < count) {
        size_t b = line.find_first_not_of(" \t\r,", pos);
        if (b == std::string::npos || line[b] == '/') break;
        size_t e = line.find_first_of(" \t\r,/", b);
        out.push_back(line.substr(b, e == std::string::npos ? std::string::npos : e - b));
        if (e == std::string::npos || line[e] == '/') break;
        pos = e;
      }
      if (!out.empty() && line.find('/') != std::string::npos && out.size() < count)
        throw Error(where() + ": '" + field + "' needs " + std::to_string(count) + " values");
    }
    return out;
  }
  std::string token(const std::string& field) { return tokens(1, field)[0]; }
  // Next line taken whole, trailing blanks trimmed (file-name lines).
  std::string whole(const std::string& field) {
    std::string line;
    if (!next(line)) throw Error(where() + ": missing line for '" + field + "' (file ends)");
    size_t e = line.find_last_not_of(" \t\r");
    line = (e == std::string::npos) ? "" : line.substr(0, e + 1);
    size_t b = line.find_first_not_of(" \t");
    line = (b == std::string::npos) ? "" : line.substr(b);
    if (line.empty()) throw Error(where() + ": empty file name for '" + field + "'");
    return line;
  }
  long integer(const std::string& field) { return to_integer(token(field), field); }
  long to_integer(const std::string& t, const std::string& field) const {
    errno = 0;
    char* end = nullptr;
    long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || end != t.c_str() + t.size() || errno)  // the whole token (a NUL byte would end c_str())
      throw Error(where() + ": '" + field + "' must be an integer, found '" + printable(t) + "'");
    return v;
  }
  double real(const std::string& field) {
    std::string t = token(field);
    for (char& ch : t)
      if (ch == 'd' || ch == 'D') ch = 'e';  // Fortran double-precision exponent
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || errno)
      throw Error(where() + ": '" + field + "' must be a number, found '" + printable(t) + "'");
    if (!std::isfinite(v)) throw Error(where() + ": '" + field + "' must be a finite number, found '" + t + "'");
    return v;
  }
  std::string where() const { return path_ + ":" + std::to_string(line_no_); }

 private:
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_no_;
    return true;
  }
  std::string path_;
  std::ifstream in_;
  int line_no_ = 0;
};

}  // namespace

std::string CliffsParams::master_stem() const {
  size_t slash = master_grid.find_last_of('/');
  std::string base = slash == std::string::npos ? master_grid : master_grid.substr(slash + 1);
  size_t nc = base.find(".nc");
  return nc == std::string::npos ? base : base.substr(0, nc);
}

std::string cliffs_child_name(const std::string& line) {
  size_t nc = line.find(".nc");
  return nc == std::string::npos ? line : line.substr(0, nc);
}

CliffsParams read_cliffs_params(const std::string& path) {
  CliffsParams p;
  p.file = path;
  size_t slash = path.find_last_of('/');
  p.indir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  LineReader r(path);
  auto positive = [&](long v, const std::string& field) {
    if (v < 1) throw Error(r.where() + ": '" + field + "' must be >= 1, found " + std::to_string(v));
    return v;
  };
  p.coord_flag = static_cast<int>(r.integer("coordinate flag"));
  p.master_grid = r.whole("master grid file");
  long nests = r.integer("number of nested grids");
  if (nests < 0 || nests > 99)
    throw Error(r.where() + ": 'number of nested grids' must be 0..99, found " + std::to_string(nests));
  for (long k = 0; k < nests; ++k) p.children.push_back(r.whole("nested grid file " + std::to_string(k + 1)));
  p.still_sea_threshold_m = r.real("still-sea threshold");
  p.min_flow_depth_m = r.real("minimal flow depth");
  if (!(p.min_flow_depth_m > 0))
    throw Error(r.where() + ": 'minimal flow depth' (h_min) must be > 0, found " + std::to_string(p.min_flow_depth_m));
  p.manning_n_squared = r.real("friction coefficient");
  if (p.manning_n_squared < 0) throw Error(r.where() + ": 'friction coefficient' must be >= 0");
  p.itopo = static_cast<int>(r.integer("topo flag"));
  p.dwall = r.real("wall depth");
  p.dt = r.real("time step");
  if (!(p.dt > 0)) throw Error(r.where() + ": 'time step' must be > 0, found " + std::to_string(p.dt));
  p.steps_total = r.integer("total number of steps");
  if (p.steps_total < 0) throw Error(r.where() + ": 'total number of steps' must be >= 0");
  if (static_cast<double>(p.steps_total) > kMaxSteps)
    throw Error(r.where() + ": 'total number of steps' must be at most 2^53 = " +
                std::to_string(static_cast<long>(kMaxSteps)) + ", found " + std::to_string(p.steps_total));
  p.quake = static_cast<int>(r.integer("bottom-deformation flag"));
  p.freeze_flag = static_cast<int>(r.integer("stop-when-forcing-ends flag"));
  p.seaout = positive(r.integer("steps between screenshots"), "steps between screenshots");
  p.lonsub = positive(r.integer("screenshot subsampling in x"), "screenshot subsampling in x");
  p.latsub = positive(r.integer("screenshot subsampling in y"), "screenshot subsampling in y");
  p.bndout = positive(r.integer("steps between nested-grid feeds"), "steps between nested-grid feeds");
  p.maxout = positive(r.integer("steps between maxwave updates"), "steps between maxwave updates");
  long ngages = r.integer("number of gauges");
  if (ngages < 0) throw Error(r.where() + ": 'number of gauges' must be >= 0");
  if (ngages >= 1) {
    p.gout = positive(r.integer("steps between gauge records"), "steps between gauge records");
    for (long k = 0; k < ngages; ++k) {
      std::string field = "gauge " + std::to_string(k + 1) + " I J";
      auto t = r.tokens(2, field);
      p.gauges.emplace_back(static_cast<int>(r.to_integer(t[0], field)), static_cast<int>(r.to_integer(t[1], field)));
    }
  }
  return p;
}

std::pair<std::string, std::string> split_at_last_slash(const std::string& s) {
  const size_t k = s.find_last_of('/');
  if (k == std::string::npos) return {"", s};
  return {s.substr(0, k + 1), s.substr(k + 1)};
}

}  // namespace scarp
