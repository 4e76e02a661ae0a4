// cf_outputs.hpp — the outputs of `scarp run`: CF-1.8 NetCDF-4 files (zlib-compressed) that open in xarray,
// ncview, QGIS and Panoply without options. Per grid <name>:
//   <name>_frames.nc   sea-state frames eta, u, v (time, y, x) and the mass balance water_volume(time)
//   <name>_maxima.nc   max_elevation, max_inundation_depth (on land), max_speed, arrival_time, depth (y, x)
//   <name>_gauges.nc   gauge time series eta, u, v (station, time), CF discrete sampling geometry "timeSeries"
// Values where the node is dry (frames, gauges) or was never wet (maxima) are NaN, declared as _FillValue.
// Time is a coordinate in "seconds since <event start>".
//
// MPI runs (docs/mpi.md "Output files"): the frames and maxima writers have a block mode. Every rank constructs the
// writer with its grid's BlockExchange and the same arguments, the file is created and written by all ranks
// together (parallel NetCDF-4), and each rank writes the nodes it owns from its local state (owned + halo): no rank
// holds a whole field. The file is the one a one-process run writes (same metadata, chunking, compression and
// values). Every call (write, copy_records, sync, close) is then made on every rank. The gauges file is written by
// rank 0 alone, from samples the caller gathers (CfGaugesWriter::write(t, samples)).
#pragma once

#include <string>
#include <vector>

#include "../../backends/backend.hpp"
#include "../core/block_output.hpp"
#include "../core/grid.hpp"
#include "../core/fault_source.hpp"
#include "../core/netcdf.hpp"
#include "case_file.hpp"

namespace scarp::native {

// What every output file of a run shares.
struct CfContext {
  std::string event_start;  // model time 0, "YYYY-MM-DD hh:mm:ss" UTC
  std::string title;        // the case's title
  std::string history;      // "<date> scarp run <case>"
  std::string case_file;    // the case file
  int deflate_level = 4;    // 0 = off
  std::string time_units() const { return "seconds since " + event_start; }
};

// The context of the outputs of `scarp COMMAND` on case c (its history line names the command).
CfContext cf_context(const Case& c, const std::string& command);

// `scarp deform`'s <grid>_deformation.nc: uz, ux, uy, the horizontal-displacement term, the bottom uplift and the
// sea-surface uplift of a source on the grid's own coordinates (double; the uplifts hold float32 values).
void write_deformation_file(const std::string& path, const Grid& grid, const GridDeformation& d, const CfContext& cf);

// Sea-state frames of one grid, subsampled; one record at the start and at every frame step.
class CfFramesWriter {
 public:
  // variables: of "eta", "u", "v". subsample_x/y >= 1 (forced to 1 along an axis of <= 2 nodes).
  // block: null = the whole grid in this process; else block mode (this rank's block, see the top of the file).
  CfFramesWriter(const std::string& path, const Grid& grid, const std::vector<std::string>& variables,
                 long subsample_x, long subsample_y, const CfContext& cf, const BlockExchange* block = nullptr);
  // One record: the fields at model time t (s) masked where cel <= celmin, and the water volume (m^3, or m^2
  // per metre of width on a grid of one row or column). Block mode: s is this rank's local state, and
  // water_volume the whole grid's, the same on every rank (rank 0 writes it).
  void write(double t, const State& s, double celmin, double water_volume);
  // A resumed run: the first n records of the frames file `earlier` (written by this case before its checkpoint)
  // become this file's first records. Throws Error if it has fewer or another layout. Block mode: every rank
  // reads its own part of `earlier` (opened read-only by every rank) and writes it.
  void copy_records(const std::string& earlier, size_t n);
  void sync() { file_.sync(); }
  void close() { file_.close(); }
  size_t records() const { return record_; }

 private:
  // The (y, x) hyperslab of this process's kept nodes in record `record`.
  std::vector<size_t> frame_start(size_t record) const;
  std::vector<size_t> frame_count() const { return {1, kept_.y.count(), kept_.x.count()}; }
  std::vector<int> is_, js_;  // node indices kept along x and y, 0-based
  OutputBlock block_;         // the nodes this process writes, and where its state arrays hold them
  KeptBlock kept_;            // its part of the kept nodes: positions in is_ and js_
  bool root_ = true;          // writes the 1-D variables (time, water_volume, coordinates): rank 0 in block mode
  NcFile file_;
  int time_var_ = -1, volume_var_ = -1;
  int eta_var_ = -1, u_var_ = -1, v_var_ = -1;  // -1 when not written
  size_t record_ = 0;
  std::vector<float> buf_;  // this process's part of one frame (kept_.size() values, x fastest)
};

// The maxima of one grid (docs/scheme.md §8), rewritten whole at each call.
class CfMaximaWriter {
 public:
  // block: null = the whole grid in this process; else block mode (see the top of the file).
  CfMaximaWriter(const std::string& path, const Grid& grid, double arrival_threshold_m, const CfContext& cf,
                 const BlockExchange* block = nullptr);
  // arrival_s: the first-arrival time of every node, s, NaN where not arrived (Backend::download_arrival).
  // Block mode: s and arrival_s are this rank's local state and arrival times (local-rectangle layout).
  void write(const State& s, double celmin, const std::vector<double>& arrival_s);
  void sync() { file_.sync(); }
  void close() { file_.close(); }

 private:
  // The owned nodes' values, x fastest: buf[n] = value_at(local index) (buf resized to the owned size).
  template <class T, class F>
  void owned_values(std::vector<T>& buf, F value_at) const;
  // The (y, x) hyperslab of the owned nodes.
  std::vector<size_t> owned_start() const { return {static_cast<size_t>(block_.owned.j0), static_cast<size_t>(block_.owned.i0)}; }
  std::vector<size_t> owned_count() const { return {static_cast<size_t>(block_.owned.ny), static_cast<size_t>(block_.owned.nx)}; }
  OutputBlock block_;  // the nodes this process writes, and where its state arrays hold them
  bool root_ = true;   // writes the coordinates: rank 0 in block mode
  NcFile file_;
  int elevation_var_ = -1, inundation_var_ = -1, speed_var_ = -1, arrival_var_ = -1;
  std::vector<float> buf_;            // one field of the owned nodes (owned.ny x owned.nx)
  std::vector<double> arrival_buf_;   // the owned arrival times, in block mode (a one-process run writes its array)
};

// A gauge placed at a node of the grid.
struct GaugeNode {
  std::string name;
  int i = 0, j = 0;                  // node, 0-based
  double requested_x = NAN, requested_y = NAN;  // where the case asked for it (NaN: placed by indices)
  double depth_m = NAN;              // the still-water depth at the node, m (as the run starts)
};

// One gauge's record: eta, u, v at its node, NaN where the node is dry.
struct GaugeSample {
  double eta = NAN, u = NAN, v = NAN;
};
// The record of a gauge at node k of the state arrays of s (whichever layout they have): what the gauges file holds.
GaugeSample gauge_sample(const State& s, size_t k, double celmin);

// Gauge time series of one grid. Records are kept in memory and written in blocks (a record every step would
// cost a NetCDF call per variable per step): at every kTimeChunk records, sync() and close().
// An MPI run: rank 0 alone writes the file, serially, from the samples the caller gathers (write(t, samples)).
class CfGaugesWriter {
 public:
  CfGaugesWriter(const std::string& path, const Grid& grid, const std::vector<GaugeNode>& gauges, const CfContext& cf);
  // One record from a whole-grid state s.
  void write(double t, const State& s, double celmin);
  // One record from samples[g] of every gauge g (gauge_sample at its node, by whichever rank owns the node).
  void write(double t, const std::vector<GaugeSample>& samples);
  // A resumed run: the first n records of the gauges file `earlier`, as CfFramesWriter::copy_records.
  void copy_records(const std::string& earlier, size_t n);
  size_t records() const { return written_ + pending_time_.size(); }
  void sync() {
    flush();
    file_.sync();
  }
  void close() {
    flush();
    file_.close();
  }

 private:
  void flush();  // writes the pending records
  std::vector<size_t> nodes_;  // node index j*nx + i of each gauge
  NcFile file_;
  int time_var_ = -1, eta_var_ = -1, u_var_ = -1, v_var_ = -1;
  size_t written_ = 0;                 // records in the file
  std::vector<double> pending_time_;   // model times of the records not yet written, s
  std::vector<double> pending_[3];     // eta, u, v of those records: [record * stations + gauge], NaN where dry
  std::vector<double> block_;          // one variable's pending records as (station, time), time fastest
  std::vector<GaugeSample> samples_;   // one record, write(t, s, celmin)
};

}  // namespace scarp::native
