// checkpoint.hpp — checkpoints of `scarp run` and the resumption of a run from one (docs/reliability.md,
// "Checkpoints and resume"). OUTDIR/checkpoint.nc is a NetCDF-4 file, written atomically (under a temporary name,
// fsync, rename, fsync of the directory), with everything the time loop carries: per grid its state (maxima
// included), arrival times, the engine's counters and clocks, its boundary input's cursor and records, whether its
// children's feeds have arrived, and its outputs' cursors (cadences, records written). The frames and gauge series
// written before the checkpoint stay in their output files, synced to storage before the checkpoint is written;
// a resumed run copies their first records (the checkpoint's counts) into new files and goes on, so its outputs
// are bit for bit those of a run that was never stopped.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "../../backends/backend.hpp"
#include "../core/nest_tree.hpp"

namespace scarp::native {

// The format written (scarp_checkpoint_format); a resumed run refuses any other.
constexpr int kCheckpointFormat = 1;

// What a checkpoint holds of one grid's outputs (native_run.cpp: GridOutputs).
struct OutputProgress {
  std::array<long, 4> cadence_next{};  // frames, maxima, gauges, arrival: the multiple of its interval each awaits
  double start_s = 0;                  // seconds from the run's start to the grid's start
  double volume_start = 0;             // water volume at the grid's start, m^3
  long frames = 0;                     // records in <grid>_frames.nc
  long gauge_records = 0;              // records in <grid>_gauges.nc (0 without gauges)
};

// One grid in a checkpoint.
struct GridCheckpoint {
  std::string name;
  int nx = 0, ny = 0;
  std::string depth_hash;              // values_hash of the grid's depth (walls applied): the same inputs
  NestTree::GridProgress progress;
  State state;                         // empty until the grid started
  std::vector<double> arrival_s;       // first-arrival times, s, NaN where not arrived (empty until started)
  OutputProgress outputs;
};

struct Checkpoint {
  std::string scarp_version;           // SCARP_VERSION of the program that wrote it
  std::string precision;               // precision_name(): a float build's state is not a double build's
  std::string case_path;               // the case file, absolute
  std::string case_hash;               // values_hash of the case file's bytes
  double loop_seconds = 0;             // wall time in the time loop before the checkpoint, s
  double feed_seconds = 0;             // of it, feeding nested grids, s
  long log_bytes = 0;                  // length of log.txt at the checkpoint
  std::vector<GridCheckpoint> grids;   // in the tree's order
};

// OUTDIR/checkpoint.nc.
std::string checkpoint_path(const std::string& directory);
// FNV-1a (64 bits) of bytes, as 16 hexadecimal digits: the case file's and the depths' fingerprints.
std::string bytes_hash(const void* data, size_t bytes);
std::string values_hash(const std::vector<double>& values);
// The case file's fingerprint; throws Error if it cannot be read.
std::string case_file_hash(const std::string& path);

// Writes the checkpoint atomically: a reader (or a resumed run) finds the previous checkpoint or this one,
// whole, even if the program is killed while it writes.
void write_checkpoint(const std::string& directory, const Checkpoint& c);
// Reads OUTDIR/checkpoint.nc; throws Error("<file>: ...") if there is none, or it is not a checkpoint of this
// format, scarp version and precision.
Checkpoint read_checkpoint(const std::string& directory);

// The tree's part of a checkpoint: every grid's progress, state and arrival times (outputs, hashes and the
// case are the caller's).
void capture_tree(NestTree& tree, Checkpoint& c);
// Checks that the checkpoint is one of this tree (grid names, shapes and depths; the file `path` is named in the
// error) and restores every grid (the states move from c into the tree).
void restore_tree(Checkpoint& c, const std::string& path, NestTree& tree);

// An output file of the run being resumed, for its first records: the copy taken with the checkpoint
// (snapshot_path), else OUTDIR/<name>.resume if an earlier resume left it (it stopped while copying), else
// <name>.part (a killed run) or <name> (a run stopped by a signal). Throws Error if there is none. set_aside()
// renames a file other than the checkpoint's copy to <name>.resume (the new file is written as <name>.part).
std::string earlier_output(const std::string& directory, const std::string& name);
// <name>.checkpoint in the directory: the copy of an output file taken at the last checkpoint (HDF5 files written
// after a sync may not open after a kill, so a resume copies its first records from this copy). set_aside leaves it
// in place; the next checkpoint replaces it.
std::string snapshot_path(const std::string& directory, const std::string& name);
// Copies the file `from` to snapshot_path(directory, name) atomically (temporary file, fsync, rename).
void take_snapshot(const std::string& from, const std::string& directory, const std::string& name);
bool is_snapshot(const std::string& path);
std::string set_aside(const std::string& earlier_path, const std::string& directory, const std::string& name);

}  // namespace scarp::native
