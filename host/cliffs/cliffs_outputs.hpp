// cliffs_outputs.hpp — Cliffs' output files with Cliffs' names, variables and layout (docs/scheme.md §9, §10.3):
// screenshots <out>_sea_{h,u,v}.nc, gauges <out>_gages.nc, max wave <out>_maxwave.nc and the feed files of
// nested grids <out>_<child>_{west,east,south,north}.nc. All netCDF classic; masked values are -1e32.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "../../backends/backend.hpp"
#include "../core/grid.hpp"
#include "../core/child_feed.hpp"
#include "../core/netcdf.hpp"

namespace scarp {

// Rows written per NetCDF call by the screenshot and max-wave writers: their buffers hold this many rows, not the
// whole grid.
constexpr size_t kRowsPerWrite = 64;

// Screenshots: one record at t0, then every `seaout` steps; subsampled by lonsub/latsub.
class CliffsScreenshotWriter {
 public:
  CliffsScreenshotWriter(const std::string& out_prefix, const Grid& grid, long lonsub, long latsub);
  void write(double t, const State& s, double celmin);
  const std::vector<std::string>& files() const { return files_; }
  // Max of the float ha array of the last record (fill included), for the log.
  float last_max_elevation() const { return last_max_; }
  int records() const { return static_cast<int>(record_); }

 private:
  struct Out {
    NcFile file;
    int time_var = -1, data_var = -1;
  };
  const Grid& grid_;
  long lonsub_, latsub_;
  std::vector<int> is_, js_;  // sampled node indices, 0-based
  Out h_, u_, v_;
  bool has_u_, has_v_;
  size_t record_ = 0;
  std::vector<float> buf_;
  float last_max_ = 0;
  std::vector<std::string> files_;
};

// Gauges at 1-based grid indices: masked eta and (unmasked) u and v in double.
class CliffsGaugeWriter {
 public:
  CliffsGaugeWriter(const std::string& out_prefix, const Grid& grid, const std::vector<std::pair<int, int>>& gauges);
  void write(double t, const State& s, double celmin);
  const std::string& file() const { return file_.path(); }

 private:
  const Grid& grid_;
  std::vector<size_t> nodes_;
  NcFile file_;
  int time_var_ = -1, gage_var_ = -1, u_var_ = -1, v_var_ = -1;
  size_t record_ = 0;
  std::vector<double> buf_;
};

// Max wave: MaxE = hmax^2/g - dep and MaxV = sqrt(velmax) where hmax > celmin, else -1e32; rewritten whole.
class CliffsMaxwaveWriter {
 public:
  CliffsMaxwaveWriter(const std::string& out_prefix, const Grid& grid);
  void write(const State& s, const std::vector<double>& dep, double celmin);
  const std::string& file() const { return file_.path(); }

 private:
  const Grid& grid_;
  NcFile file_;
  int e_var_ = -1, v_var_ = -1;
  std::vector<float> e_, v_;
};

// The four Cliffs feed files of one child (§10.3), one record per feed.
class CliffsFeedWriter {
 public:
  CliffsFeedWriter(const std::string& out_prefix, const ChildFeed& child);
  // Files <out_prefix>_<name>_{west,east,south,north}.nc for a grid of m x l nodes.
  CliffsFeedWriter(const std::string& out_prefix, const std::string& name, int m, int l);
  void write(double t, const std::vector<double>& west, const std::vector<double>& east,
             const std::vector<double>& south, const std::vector<double>& north);
  std::vector<std::string> files() const;

 private:
  struct Side {
    NcFile file;
    int vals = -1, time = -1, points = 0;
  };
  Side sides_[4];
  size_t record_ = 0;
  std::vector<double> buf_;
};

}  // namespace scarp
