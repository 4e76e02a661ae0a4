// checkpoint.hpp — checkpoints of `scarp run` and the resumption of a run from one (docs/reliability.md,
// "Checkpoints and resume"). OUTDIR/checkpoint.nc is a NetCDF-4 file, written atomically (under a temporary name,
// fsync, rename, fsync of the directory), with everything the time loop carries: per grid its state (maxima
// included), arrival times, the engine's counters and clocks, its boundary input's cursor and records, whether its
// children's feeds have arrived, and its outputs' cursors (cadences, records written). The frames and gauge series
// written before the checkpoint stay in their output files, synced to storage before the checkpoint is written;
// a resumed run copies their first records (the checkpoint's counts) into new files and goes on, so its outputs
// are bit for bit those of a run that was never stopped.
//
// MPI runs (docs/mpi.md): the file is the one a one-process run writes (whole-grid variables). Every rank writes
// its owned block of each field as a hyperslab (parallel NetCDF-4) and reads its local rectangle (owned nodes and
// halo) back on resume, so a run may be resumed on another number of ranks; the counters are the same on every
// rank (checked when it is written), the wall-clock figures, the log's length and the gauges' records rank 0's.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "../../backends/backend.hpp"
#include "../core/block_output.hpp"
#include "../core/nest_tree.hpp"

namespace scarp::native {

// The format written (scarp_checkpoint_format); a resumed run refuses any other. 2: the input files' hashes, and
// the depth hash of depth_hash() (format 1 had neither).
constexpr int kCheckpointFormat = 2;

// An input file of the case (the grids' files, initial fields, boundary series, subfaults file) and the
// bytes_hash of its bytes when the run started: a resume refuses inputs that changed.
struct InputFile {
  std::string path;
  std::string hash;
};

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
  std::string depth_hash;              // depth_hash() of the grid's depth (walls applied): the same inputs
  NestTree::GridProgress progress;
  // Written (capture_tree): this rank's local state and first-arrival times (s, NaN where not arrived), node
  // (i, j) at nodes.at(i, j); the file gets the owned nodes. Empty until the grid started, and after
  // read_checkpoint (restore_tree reads each rank's rectangle from the file).
  OutputBlock nodes;
  State state;
  std::vector<double> arrival_s;
  OutputProgress outputs;
};

struct Checkpoint {
  std::string scarp_version;           // SCARP_VERSION of the program that wrote it
  std::string precision;               // precision_name(): a float build's state is not a double build's
  std::string case_path;               // the case file, absolute
  std::string case_hash;               // bytes_hash of the case file's bytes
  std::vector<InputFile> inputs;       // every other file the case reads
  std::string path;                    // the file read (read_checkpoint)
  double loop_seconds = 0;             // wall time in the time loop before the checkpoint, s
  double feed_seconds = 0;             // of it, feeding nested grids, s
  long log_bytes = 0;                  // length of log.txt at the checkpoint
  std::vector<GridCheckpoint> grids;   // in the tree's order
};

// OUTDIR/checkpoint.nc.
std::string checkpoint_path(const std::string& directory);
// FNV-1a (64 bits) of bytes, as 16 hexadecimal digits: the case file's and the input files' fingerprints.
std::string bytes_hash(const void* data, size_t bytes);
// The same of a file's bytes (read in pieces); throws Error naming it ("the `what`") if it cannot be read.
std::string file_hash(const std::string& path, const std::string& what = "input file");
// The case file's fingerprint; throws Error if it cannot be read.
std::string case_file_hash(const std::string& path);
// The fingerprint of a grid's depths, 16 hexadecimal digits: the sum, modulo 2^64, over every node k = j*nx + i of
// a 64-bit mix of (k, the bits of dep[k]). A sum does not depend on the order of its terms, so each rank of an MPI
// run adds its owned nodes and the ranks' sums are added: the same value as one process's, on any layout.
// depth_hash_part is one part's sum: the nodes of `part` (whole-grid indices, in a grid of `nx` columns) of the
// array `dep`, which holds the rectangle `stored` (x fastest).
std::uint64_t depth_hash_part(const std::vector<double>& dep, const NodeRect& stored, const NodeRect& part, long nx);
// The solver's grid (collective in block mode: every rank calls it).
std::string depth_hash(Solver& solver);

// Writes the checkpoint atomically: a reader (or a resumed run) finds the previous checkpoint or this one,
// whole, even if the program is killed while it writes. An MPI run: every rank calls it (each writes its owned
// blocks; rank 0 renames the file); an Error is then raised on every rank.
void write_checkpoint(const std::string& directory, Checkpoint& c);
// Reads OUTDIR/checkpoint.nc (all but the grids' states); throws Error("<file>: ...") if there is none, or it is
// not a checkpoint of this format, scarp version and precision.
Checkpoint read_checkpoint(const std::string& directory);

// The tree's part of a checkpoint: every grid's progress, depth hash, local state and arrival times (outputs,
// hashes and the case are the caller's). Collective in an MPI run.
void capture_tree(NestTree& tree, Checkpoint& c);
// Checks that the checkpoint is one of this tree (grid names, shapes and depths; its file is named in the error)
// and restores every grid: each rank reads its local rectangle of each state from the file.
void restore_tree(const Checkpoint& c, NestTree& tree);
// Throws Error naming the first input file (of `now`, the case's inputs as read now) that the checkpoint does not
// list with the same bytes.
void require_same_inputs(const Checkpoint& c, const std::vector<InputFile>& now);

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
