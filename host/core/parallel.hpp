// parallel.hpp — the MPI side of a run (docs/mpi.md): the job's ranks, errors that end every rank cleanly, and one
// grid's block exchange (halo strips, line flags, the gather of a whole field). Without MPI (-DSCARP_WITH_MPI=OFF,
// or a program not started by mpirun) the job is one rank and every call here is a no-op or a copy.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "../../backends/backend.hpp"
#include "../../backends/error.hpp"
#include "decomposition.hpp"

namespace scarp {

// The ranks of the job (MPI_COMM_WORLD).
namespace ranks {
// MPI_Init (from main, before anything else) when an MPI launcher started the process (mpiexec, srun: their
// environment variables); a no-op otherwise and without MPI. Safe to call more than once.
void init(int* argc, char*** argv);
// MPI_Finalize (from main at exit).
void finalize();
int rank();
int size();
inline bool is_root() { return rank() == 0; }
// Ends every rank of the job at once with exit code `code` (MPI_Abort; std::exit without MPI): for an error that
// only this rank has seen, where the others may be waiting for it.
[[noreturn]] void abort(int code);
// Blocks until every rank gets here.
void barrier();
// The same bytes on every rank: root's `text` (its length first).
void broadcast(std::string& text, int root = 0);
void broadcast(std::vector<double>& values, int root = 0);  // the same for numbers (their count first)
// Logical OR / max / sum of one value over all ranks.
bool any(bool value);
double max(double value);
long long sum(long long value);
// The smallest index over all ranks, -1 (none) counting as none: where a check of each rank's part of a field
// finds the first bad node, the first of the whole field.
long long first_index(long long index);
// Every rank's `mine` (any count) concatenated in rank order into `all`, on every rank.
void gather_values(const std::vector<double>& mine, std::vector<double>& all);
// first_index with the value this rank found at its index (any double, NaN and infinities included): every rank
// gets the first index and the value of the rank that found it (of the lowest such rank).
struct FirstBad {
  long long index = -1;  // -1: none
  double value = 0;
};
FirstBad first_bad(long long index, double value);
// The smallest and the largest of every rank's (lo, hi), taken in rank order as one scan finds them: of equal values
// (0 and -0) the lowest rank's. A rank with no values passes (+inf, -inf).
std::pair<double, double> min_max(double lo, double hi);
}  // namespace ranks

// An error every rank raised together (the same check on the same inputs, or one rank's error shared by
// collective()): main prints it once, on rank 0, and every rank exits with code 1.
struct CollectiveError : Error {
  using Error::Error;
};

// Runs `work` on every rank; if it throws Error on any rank, every rank throws CollectiveError with the message of
// the lowest such rank (so "cannot open FILE" seen by rank 3 alone ends the job with FILE named, not a hang).
// Without MPI, or on one rank, an Error passes through unchanged.
void collective(const std::function<void()>& work);

// One grid's block on this rank: its neighbours, and the communicators of its rows and columns of blocks.
class BlockExchange {
 public:
  BlockExchange(const BlockLayout& layout, int rank);
  ~BlockExchange();
  BlockExchange(const BlockExchange&) = delete;
  BlockExchange& operator=(const BlockExchange&) = delete;

  const BlockLayout& layout() const { return layout_; }
  int rank() const { return rank_; }
  const NodeRect& owned() const { return owned_; }  // whole-grid rectangles
  const NodeRect& local() const { return local_; }
  // Whether a sweep along dir crosses blocks (its lines are split): then halo and line flags are exchanged.
  bool split(Direction dir) const { return dir == Direction::x ? layout_.px > 1 : layout_.py > 1; }
  // Before a sweep along dir: the backend's halo nodes along that direction get the neighbours' owned values of
  // cel, xvel, yvel (kHaloWidth nodes, over this block's owned lines: the sweep reads nothing else).
  void exchange_halo(Direction dir, Backend& backend);
  // Pass 0 of a split sweep: wet (per local line index) becomes the OR over the blocks that share each line.
  void combine_line_flags(Direction dir, std::vector<unsigned char>& wet);
  // The whole grid's field from every rank's owned part: owned_values (owned().size() values, x fastest) on every
  // rank -> whole (nx * ny values) on every rank (root < 0) or on rank `root` only. For tests: a run never holds a
  // whole field on a rank.
  void gather(const std::vector<double>& owned_values, std::vector<double>& whole, int root = -1) const;
  // Every rank's `mine` (any count, rank order) concatenated into `all` on every rank.
  void gather_values(const std::vector<double>& mine, std::vector<double>& all) const;
  void gather_u64(const std::vector<std::uint64_t>& mine, std::vector<std::uint64_t>& all) const;  // the same
  // Bytes and messages this rank sent in halo exchanges so far (perf/).
  long long halo_bytes() const { return halo_bytes_; }
  long long halo_messages() const { return halo_messages_; }
  double exchange_seconds() const { return exchange_seconds_; }
  // Tests only (tests/mpi): halo column (row) number d = 1..kHaloWidth counted from the owned nodes is not
  // exchanged (0: none; kSkipWholeHalo: none is), the bug a test must see.
  static constexpr int kSkipWholeHalo = -1;
  static inline int planted_skipped_column = 0;

 private:
  struct Comms;
  BlockLayout layout_;
  int rank_;
  NodeRect owned_, local_;
  std::unique_ptr<Comms> comms_;
  std::vector<double> send_[2], recv_[2];  // low / high side strips
  long long halo_bytes_ = 0, halo_messages_ = 0;
  double exchange_seconds_ = 0;
};

// The block layout of a grid of nx x ny nodes in this job (docs/mpi.md): over all ranks, `wanted` ("PXxPY", the
// --decomposition) or chosen (choose_layout); none in a one-process run without a wanted layout other than 1x1.
// Every reader of a grid's inputs and its solver use it, so that all agree on each rank's block.
std::optional<BlockLayout> run_layout(int nx, int ny, const std::string& wanted, const std::string& grid_name);
// The nodes this rank holds of such a grid (BlockLayout::local; the whole grid without a layout).
NodeRect held_rect(const std::optional<BlockLayout>& layout, int nx, int ny);

// The log line of a grid split over ranks: "MPI: PXxPY blocks over N ranks, owned nodes per rank MIN .. MAX
// (largest / mean B)", "" for a grid not split.
std::string block_summary(const BlockExchange* blocks);
// This rank's halo traffic after `steps` steps that took `step_seconds`: "rank R: B halo bytes in M messages per
// step, T s in halo exchanges and line-flag reductions (P% of its steps)".
std::string exchange_summary(const BlockExchange& blocks, long steps, double step_seconds);

}  // namespace scarp
