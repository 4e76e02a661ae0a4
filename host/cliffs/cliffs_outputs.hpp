// cliffs_outputs.hpp — Cliffs' output files with Cliffs' names, variables and layout (docs/scheme.md §9, §10.3):
// screenshots <out>_sea_{h,u,v}.nc, gauges <out>_gages.nc, max wave <out>_maxwave.nc and the feed files of
// nested grids <out>_<child>_{west,east,south,north}.nc. All netCDF classic; masked values are -1e32.
//
// MPI runs (docs/mpi.md "Output files"): parallel netCDF-C writes classic files only through PnetCDF, which Debian's
// build lacks. So in block mode (the screenshot and max-wave writers constructed with the grid's BlockExchange, on
// every rank) rank 0 alone has the file and writes it serially, receiving each rank's owned block of one variable
// at a time (for_each_block); the other ranks send theirs. Every call is then made on every rank; an error (on
// rank 0) is thrown on every rank as CollectiveError. The gauge writer stays rank 0's alone: write(t, samples)
// takes the samples the caller gathered.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "../../backends/backend.hpp"
#include "../core/block_output.hpp"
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
  // block: null = the whole grid in this process; else block mode (see the top of the file).
  CliffsScreenshotWriter(const std::string& out_prefix, const Grid& grid, long lonsub, long latsub,
                         const BlockExchange* block = nullptr);
  // Block mode: s is this rank's local state.
  void write(double t, const State& s, double celmin);
  const std::vector<std::string>& files() const { return files_; }
  // Max of the float ha array of the last record (fill included), for the log (on every rank in block mode).
  float last_max_elevation() const { return last_max_; }
  int records() const { return static_cast<int>(record_); }

 private:
  struct Out {
    NcFile file;
    int time_var = -1, data_var = -1;
  };
  // One variable of one record: the values of nodes (is_[c], js_[r]) of the kept block's positions, value(k) of
  // local index k where the node is wet, else the fill.
  template <class F>
  void fill(const KeptBlock& part, const State& s, double celmin, F value, std::vector<float>& values) const;
  const BlockExchange* block_;  // null: the whole grid in this process
  OutputBlock nodes_;           // the nodes this process writes, and where its state arrays hold them
  bool root_;                   // has the files (rank 0 in block mode)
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
  // One record from a whole-grid state s.
  void write(double t, const State& s, double celmin);
  // One gauge's record: eta (the fill where dry), u, v (unmasked) of node k of s (whichever layout its arrays have).
  struct Sample {
    double eta = 0, u = 0, v = 0;
  };
  static Sample sample(const State& s, size_t k, double celmin);
  // One record from samples[g] of every gauge g (an MPI run: gathered by the caller from the ranks owning the nodes).
  void write(double t, const std::vector<Sample>& samples);
  const std::string& file() const { return file_.path(); }

 private:
  std::vector<size_t> nodes_;
  NcFile file_;
  int time_var_ = -1, gage_var_ = -1, u_var_ = -1, v_var_ = -1;
  size_t record_ = 0;
  std::vector<double> buf_;
  std::vector<Sample> samples_;  // one record, write(t, s, celmin)
};

// Max wave: MaxE = hmax^2/g - dep and MaxV = sqrt(velmax) where hmax > celmin, else -1e32; rewritten whole.
class CliffsMaxwaveWriter {
 public:
  // block: null = the whole grid in this process; else block mode (see the top of the file).
  CliffsMaxwaveWriter(const std::string& out_prefix, const Grid& grid, const BlockExchange* block = nullptr);
  // Block mode: s and dep are this rank's local state and depth.
  void write(const State& s, const std::vector<double>& dep, double celmin);
  const std::string& file() const { return path_; }

 private:
  const BlockExchange* block_;  // null: the whole grid in this process
  OutputBlock nodes_;           // the nodes this process writes, and where its state arrays hold them
  std::vector<int> all_x_, all_y_;  // every node index along x and y (the max wave keeps them all)
  std::string path_;
  NcFile file_;                 // open on rank 0 only in block mode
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
