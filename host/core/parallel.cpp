// parallel.cpp — the job's ranks and one grid's block exchange over MPI (docs/mpi.md).
#include "parallel.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <exception>

#include <fmt/format.h>

#ifdef SCARP_WITH_MPI
#include <mpi.h>
#endif

namespace scarp {

namespace ranks {
#ifdef SCARP_WITH_MPI
namespace {
bool started() {
  int on = 0, off = 0;
  MPI_Initialized(&on);
  MPI_Finalized(&off);
  return on && !off;
}
}  // namespace
// Whether an MPI launcher (mpiexec/mpirun, srun, hydra) started this process: only then is MPI initialised. A
// program started alone stays one rank without MPI_Init, which in OpenMPI would start a singleton daemon (about
// 0.1 s and a process more for every command a user or a test runs).
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}
void init(int* argc, char*** argv) {
  if (!started() && launched_by_mpi()) MPI_Init(argc, argv);
}
void finalize() {
  if (started()) MPI_Finalize();
}
int rank() {
  int r = 0;
  if (started()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int size() {
  int n = 1;
  if (started()) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
void abort(int code) {
  if (started() && size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}
void barrier() {
  if (size() > 1) MPI_Barrier(MPI_COMM_WORLD);
}
void broadcast(std::string& text, int root) {
  if (size() == 1) return;
  long long n = static_cast<long long>(text.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD);
  text.resize(static_cast<size_t>(n));
  if (n > 0) MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
}
void broadcast(std::vector<double>& values, int root) {
  if (size() == 1) return;
  long long n = static_cast<long long>(values.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD);
  values.resize(static_cast<size_t>(n));
  if (n > 0) MPI_Bcast(values.data(), static_cast<int>(n), MPI_DOUBLE, root, MPI_COMM_WORLD);
}
bool any(bool value) {
  if (size() == 1) return value;
  int v = value ? 1 : 0, r = 0;
  MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return r != 0;
}
double max(double value) {
  if (size() == 1) return value;
  double r = value;
  MPI_Allreduce(&value, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return r;
}
long long sum(long long value) {
  if (size() == 1) return value;
  long long r = value;
  MPI_Allreduce(&value, &r, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return r;
}
long long first_index(long long index) {
  if (size() == 1) return index;
  long long mine = index < 0 ? LLONG_MAX : index, first = mine;
  MPI_Allreduce(&mine, &first, 1, MPI_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
  return first == LLONG_MAX ? -1 : first;
}
#else
void init(int*, char***) {}
void finalize() {}
int rank() { return 0; }
int size() { return 1; }
void abort(int code) { std::exit(code); }
void barrier() {}
void broadcast(std::string&, int) {}
void broadcast(std::vector<double>&, int) {}
bool any(bool value) { return value; }
double max(double value) { return value; }
long long sum(long long value) { return value; }
long long first_index(long long index) { return index; }
#endif
}  // namespace ranks

void ranks::gather_values(const std::vector<double>& mine, std::vector<double>& all) {
#ifdef SCARP_WITH_MPI
  const int n = size();
  if (n > 1) {
    const int count = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<size_t>(n)), offsets(static_cast<size_t>(n), 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int r = 1; r < n; ++r) offsets[static_cast<size_t>(r)] = offsets[static_cast<size_t>(r) - 1] + counts[static_cast<size_t>(r) - 1];
    all.resize(static_cast<size_t>(offsets.back() + counts.back()));
    MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
    return;
  }
#endif
  all = mine;
}

std::string block_summary(const BlockExchange* blocks) {
  if (!blocks) return "";
  const BlockLayout& l = blocks->layout();
  size_t lo = SIZE_MAX, hi = 0;
  double total = 0;
  for (int r = 0; r < l.ranks(); ++r) {
    const size_t n = l.owned(r).size();
    lo = std::min(lo, n);
    hi = std::max(hi, n);
    total += static_cast<double>(n);
  }
  return fmt::format("MPI: {} blocks over {} ranks (halo {}), owned nodes per rank {} .. {} (largest / mean {:.3f})",
                     l.text(), l.ranks(), kHaloWidth, lo, hi, static_cast<double>(hi) / (total / l.ranks()));
}

std::string exchange_summary(const BlockExchange& b, long steps, double step_seconds) {
  const double n = steps > 0 ? static_cast<double>(steps) : 1.0;
  return fmt::format("rank {}: {:.0f} halo bytes in {:.1f} messages per step, {:.3f} s in halo exchanges and "
                     "line-flag reductions ({:.1f}% of its steps)",
                     b.rank(), static_cast<double>(b.halo_bytes()) / n, static_cast<double>(b.halo_messages()) / n,
                     b.exchange_seconds(), step_seconds > 0 ? 100 * b.exchange_seconds() / step_seconds : 0.0);
}

void collective(const std::function<void()>& work) {
  if (ranks::size() == 1) return work();
  std::string message;
  bool failed = false;
  try {
    work();
  } catch (const std::bad_alloc&) {
    failed = true;
    message = fmt::format("rank {}: out of memory", ranks::rank());
  } catch (const std::exception& e) {
    failed = true;
    message = e.what();
  }
#ifdef SCARP_WITH_MPI
  int mine = failed ? ranks::rank() : ranks::size(), first = mine;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == ranks::size()) return;
  ranks::broadcast(message, first);
  throw CollectiveError(message);
#else
  if (failed) throw Error(message);
#endif
}

#ifdef SCARP_WITH_MPI
struct BlockExchange::Comms {
  MPI_Comm row = MPI_COMM_NULL;     // the blocks of this block's row (they share the x-sweep's lines)
  MPI_Comm column = MPI_COMM_NULL;  // the blocks of its column (the y-sweep's lines)
};
#else
struct BlockExchange::Comms {};
#endif

BlockExchange::BlockExchange(const BlockLayout& layout, int rank)
    : layout_(layout), rank_(rank), owned_(layout.owned(rank)), local_(layout.local(rank)),
      comms_(std::make_unique<Comms>()) {
#ifdef SCARP_WITH_MPI
  if (layout_.ranks() > 1) {
    MPI_Comm_split(MPI_COMM_WORLD, layout_.block_y(rank), layout_.block_x(rank), &comms_->row);
    MPI_Comm_split(MPI_COMM_WORLD, layout_.block_x(rank), layout_.block_y(rank), &comms_->column);
  }
#endif
}

BlockExchange::~BlockExchange() {
#ifdef SCARP_WITH_MPI
  int off = 0;
  MPI_Finalized(&off);
  if (!off) {
    if (comms_->row != MPI_COMM_NULL) MPI_Comm_free(&comms_->row);
    if (comms_->column != MPI_COMM_NULL) MPI_Comm_free(&comms_->column);
  }
#endif
}

void BlockExchange::exchange_halo(Direction dir, Backend& backend) {
  if (!split(dir)) return;
#ifdef SCARP_WITH_MPI
  const auto t0 = std::chrono::steady_clock::now();
  const bool along_x = dir == Direction::x;
  const int bx = layout_.block_x(rank_), by = layout_.block_y(rank_);
  const int neighbour[2] = {along_x ? layout_.rank_of(bx - 1, by) : layout_.rank_of(bx, by - 1),
                            along_x ? layout_.rank_of(bx + 1, by) : layout_.rank_of(bx, by + 1)};
  // The owned part in local indices.
  const int oi = owned_.i0 - local_.i0, oj = owned_.j0 - local_.j0;
  const int h = kHaloWidth;
  // Side 0 (west/south) and 1 (east/north): the owned strip next to it (sent) and the halo beyond it (received),
  // over the owned lines only.
  NodeRect out[2], in[2];
  if (along_x) {
    out[0] = {oi, oj, h, owned_.ny};
    in[0] = {oi - h, oj, h, owned_.ny};
    out[1] = {oi + owned_.nx - h, oj, h, owned_.ny};
    in[1] = {oi + owned_.nx, oj, h, owned_.ny};
  } else {
    out[0] = {oi, oj, owned_.nx, h};
    in[0] = {oi, oj - h, owned_.nx, h};
    out[1] = {oi, oj + owned_.ny - h, owned_.nx, h};
    in[1] = {oi, oj + owned_.ny, owned_.nx, h};
  }
  MPI_Request requests[4];
  int nreq = 0;
  // Tag = the side of the receiver the data enter by: a strip sent to the high neighbour enters its low side (0).
  for (int side = 0; side < 2; ++side) {
    if (neighbour[side] < 0) continue;
    recv_[side].resize(3 * in[side].size());
    MPI_Irecv(recv_[side].data(), static_cast<int>(recv_[side].size()), MPI_DOUBLE, neighbour[side], side,
              MPI_COMM_WORLD, &requests[nreq++]);
  }
  for (int side = 0; side < 2; ++side) {
    if (neighbour[side] < 0) continue;
    send_[side].resize(3 * out[side].size());
    backend.read_rect(out[side], send_[side].data());
    MPI_Isend(send_[side].data(), static_cast<int>(send_[side].size()), MPI_DOUBLE, neighbour[side], 1 - side,
              MPI_COMM_WORLD, &requests[nreq++]);
    halo_bytes_ += static_cast<long long>(send_[side].size() * sizeof(double));
    ++halo_messages_;
  }
  MPI_Waitall(nreq, requests, MPI_STATUSES_IGNORE);
  for (int side = 0; side < 2; ++side) {
    if (neighbour[side] < 0) continue;
    if (planted_skipped_column == 0) {
      backend.write_rect(in[side], recv_[side].data());
      continue;
    }
    // The planted bug: each halo column (row) but one, as a rectangle of its own.
    for (int d = 1; d <= h; ++d) {
      if (d == planted_skipped_column || planted_skipped_column == kSkipWholeHalo) continue;
      const int across = side == 0 ? h - d : d - 1;  // its place in the strip, from the strip's low side
      NodeRect r = in[side];
      (along_x ? r.i0 : r.j0) += across;
      (along_x ? r.nx : r.ny) = 1;
      std::vector<double> part;
      for (int a = 0; a < 3; ++a)
        for (int j = 0; j < r.ny; ++j)
          for (int i = 0; i < r.nx; ++i) {
            const int si = along_x ? across : i, sj = along_x ? j : across;
            part.push_back(recv_[side][(static_cast<size_t>(a) * in[side].ny + sj) * in[side].nx + si]);
          }
      backend.write_rect(r, part.data());
    }
  }
  exchange_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
#else
  (void)backend;
#endif
}

void BlockExchange::combine_line_flags(Direction dir, std::vector<unsigned char>& wet) {
  if (!split(dir)) return;
#ifdef SCARP_WITH_MPI
  const auto t0 = std::chrono::steady_clock::now();
  // The owned lines, in local indices: rows of the x-sweep, columns of the y-sweep. The blocks of one row (x) or
  // column (y) of the layout own the same lines, in the same order.
  const bool along_x = dir == Direction::x;
  const int first = along_x ? owned_.j0 - local_.j0 : owned_.i0 - local_.i0;
  const int count = along_x ? owned_.ny : owned_.nx;
  MPI_Allreduce(MPI_IN_PLACE, wet.data() + first, count, MPI_UNSIGNED_CHAR, MPI_BOR,
                along_x ? comms_->row : comms_->column);
  exchange_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
#else
  (void)wet;
#endif
}

ranks::FirstBad ranks::first_bad(long long index, double value) {
  if (size() == 1) return {index, index >= 0 ? value : 0.0};
  std::vector<double> all;  // (index, value) per rank; indices are exact as doubles below 2^53
  gather_values({static_cast<double>(index), value}, all);
  FirstBad first;
  for (size_t r = 0; 2 * r < all.size(); ++r) {
    const auto i = static_cast<long long>(all[2 * r]);
    if (i >= 0 && (first.index < 0 || i < first.index)) first = {i, all[2 * r + 1]};
  }
  return first;
}

std::pair<double, double> ranks::min_max(double lo, double hi) {
  if (size() == 1) return {lo, hi};
  std::vector<double> all;
  gather_values({lo, hi}, all);
  double min = INFINITY, max = -INFINITY;
  for (size_t r = 0; 2 * r < all.size(); ++r) {
    if (all[2 * r] < min) min = all[2 * r];
    if (all[2 * r + 1] > max) max = all[2 * r + 1];
  }
  return {min, max};
}

void BlockExchange::gather_values(const std::vector<double>& mine, std::vector<double>& all) const {
  if (layout_.ranks() > 1) return ranks::gather_values(mine, all);
  all = mine;
}

void BlockExchange::gather_u64(const std::vector<std::uint64_t>& mine, std::vector<std::uint64_t>& all) const {
#ifdef SCARP_WITH_MPI
  const int n = layout_.ranks();
  if (n > 1) {
    all.resize(mine.size() * static_cast<size_t>(n));  // the same count on every rank
    MPI_Allgather(mine.data(), static_cast<int>(mine.size()), MPI_UINT64_T, all.data(), static_cast<int>(mine.size()),
                  MPI_UINT64_T, MPI_COMM_WORLD);
    return;
  }
#endif
  all = mine;
}

void BlockExchange::gather(const std::vector<double>& owned_values, std::vector<double>& whole, int root) const {
  const size_t nx = static_cast<size_t>(layout_.nx);
  const int n = layout_.ranks();
  std::vector<double> all;
  std::vector<int> counts(static_cast<size_t>(n)), offsets(static_cast<size_t>(n));
  size_t total = 0;
  for (int r = 0; r < n; ++r) {
    const size_t c = layout_.owned(r).size();
    if (c > static_cast<size_t>(INT_MAX)) throw Error("a block of more than 2^31 nodes cannot be gathered");
    counts[static_cast<size_t>(r)] = static_cast<int>(c);
    offsets[static_cast<size_t>(r)] = static_cast<int>(total);
    total += c;
  }
  if (total > static_cast<size_t>(INT_MAX)) throw Error("a grid of more than 2^31 nodes cannot be gathered on one rank");
#ifdef SCARP_WITH_MPI
  if (n > 1) {
    const bool here = root < 0 || rank_ == root;
    if (here) all.resize(total);
    if (root < 0)
      MPI_Allgatherv(owned_values.data(), static_cast<int>(owned_values.size()), MPI_DOUBLE, all.data(), counts.data(),
                     offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
    else
      MPI_Gatherv(owned_values.data(), static_cast<int>(owned_values.size()), MPI_DOUBLE, all.data(), counts.data(),
                  offsets.data(), MPI_DOUBLE, root, MPI_COMM_WORLD);
    if (!here) return;
  } else {
    all = owned_values;
  }
#else
  (void)root;
  all = owned_values;
#endif
  whole.resize(nx * static_cast<size_t>(layout_.ny));
  for (int r = 0; r < n; ++r) {
    const NodeRect o = layout_.owned(r);
    const double* src = all.data() + offsets[static_cast<size_t>(r)];
    for (int j = 0; j < o.ny; ++j)
      std::copy(src + static_cast<size_t>(j) * o.nx, src + static_cast<size_t>(j + 1) * o.nx,
                whole.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(o.j0 + j) * nx + o.i0));
  }
}

std::optional<BlockLayout> run_layout(int nx, int ny, const std::string& wanted, const std::string& grid_name) {
  if (ranks::size() == 1 && (wanted.empty() || wanted == "1x1")) return std::nullopt;
  return wanted.empty() ? choose_layout(nx, ny, ranks::size(), grid_name)
                        : parse_layout(wanted, nx, ny, ranks::size(), grid_name);
}

NodeRect held_rect(const std::optional<BlockLayout>& layout, int nx, int ny) {
  return layout && layout->ranks() > 1 ? layout->local(ranks::rank()) : NodeRect{0, 0, nx, ny};
}

}  // namespace scarp
