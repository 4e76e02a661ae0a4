// block_output.hpp — what one process writes of a grid's 2-D output fields (docs/mpi.md "Output files").
//
// In a one-process run a writer writes the whole grid from whole-grid state arrays. In an MPI run (block mode:
// the writer is given the grid's BlockExchange) each rank writes only the nodes it owns, reading them from its
// local state arrays (owned nodes plus halo); no rank ever holds a whole field. OutputBlock describes both cases,
// so that a writer has one code path:
//   - NetCDF-4 files (host/native/cf_outputs): every rank writes its owned hyperslab collectively (NcFile
//     create_netcdf4_parallel).
//   - classic files (host/cliffs/cliffs_outputs): rank 0 writes, receiving one rank's block at a time
//     (for_each_block).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "../../backends/backend.hpp"
#include "grid.hpp"

namespace scarp {

class BlockExchange;

// The nodes one process writes and where its state arrays hold them.
struct OutputBlock {
  NodeRect owned;  // the nodes this process writes, whole-grid indices
  NodeRect local;  // the nodes its state arrays hold: node (i, j) of the grid at (j - local.j0) * local.nx + (i - local.i0)
  // Index in the local state arrays of whole-grid node (i, j), which must lie in `local`.
  size_t at(int i, int j) const {
    return static_cast<size_t>(j - local.j0) * static_cast<size_t>(local.nx) + static_cast<size_t>(i - local.i0);
  }
  // Whether the state arrays hold exactly the owned nodes (a one-process run): an owned field is then the array.
  bool owned_is_local() const {
    return owned.i0 == local.i0 && owned.j0 == local.j0 && owned.nx == local.nx && owned.ny == local.ny;
  }
  // Block mode (b set): b's owned and local rectangles; else the whole grid for both.
  static OutputBlock of(const BlockExchange* b, const Grid& grid);
  // Tests only (tests/mpi/parallel_output): block mode reads the local arrays as if they began at the owned nodes
  // (the halo below and left of them forgotten), the bug the test must see.
  static inline bool planted_halo_offset_ignored = false;
};

// The part of a list of kept node indices along one axis (increasing: every node, or every n-th of a subsampled
// output) that falls in the nodes [first, first + n): the kept positions [begin, end), which are also the indices
// of those nodes along the file's (subsampled) axis.
struct KeptSpan {
  size_t begin = 0, end = 0;
  size_t count() const { return end - begin; }
};
KeptSpan kept_span(const std::vector<int>& kept, int first, int n);

// The kept nodes of one rank's owned rectangle: a hyperslab of a (y, x) field of kept nodes.
struct KeptBlock {
  KeptSpan x, y;
  size_t size() const { return x.count() * y.count(); }
  // The start and count of its hyperslab along (y, x), with a zero count (and start 0) where it holds no node:
  // netCDF refuses a start past the end even with nothing to write.
  std::vector<size_t> start() const { return size() == 0 ? std::vector<size_t>{0, 0} : std::vector<size_t>{y.begin, x.begin}; }
  std::vector<size_t> count() const { return {y.count(), x.count()}; }
};
KeptBlock kept_block(const NodeRect& owned, const std::vector<int>& kept_x, const std::vector<int>& kept_y);

// values[n] = value_at(index in the state arrays) of the kept nodes (kept_x[c], kept_y[r]) of `part`, x fastest
// (values resized to part.size()).
template <class T, class F>
void kept_values(const KeptBlock& part, const std::vector<int>& kept_x, const std::vector<int>& kept_y,
                 const OutputBlock& nodes, F value_at, std::vector<T>& values) {
  values.resize(part.size());
  size_t n = 0;
  for (size_t r = part.y.begin; r < part.y.end; ++r)
    for (size_t c = part.x.begin; c < part.x.end; ++c) values[n++] = value_at(nodes.at(kept_x[c], kept_y[r]));
}

// A serial file written in block mode (Cliffs' classic files, docs/mpi.md): for every rank r of the layout in turn,
// rank r fills `values` with its block's `counts(r)` values (fill), sends them to rank 0 (MPI_Send), and rank 0
// receives them (MPI_Recv; its own block it fills itself) and writes them (put(r, values)). Rank 0 thus holds one
// block at a time, never the whole field. Every rank calls it. An Error thrown by put on rank 0 is thrown after
// every block was received (no rank waits for ever); the other ranks return normally (callers use collective()).
// Without MPI, or with b null, it is put(0, fill()).
void for_each_block(const BlockExchange* b, const std::function<size_t(int rank)>& counts,
                    const std::function<void(std::vector<float>& values)>& fill,
                    const std::function<void(int rank, const std::vector<float>& values)>& put);

// One (y, x) field of kept nodes (of one record) into a serial file, part by part: in a one-process run (b null)
// bands of band_rows kept rows, into buf; in block mode each rank's kept block in turn (for_each_block).
// fill(part, values) sets values of the part's nodes from this process's arrays (kept_values); put(part, values)
// writes them, on rank 0 (or the one process). Every rank calls it.
using PartFill = std::function<void(const KeptBlock& part, std::vector<float>& values)>;
using PartPut = std::function<void(const KeptBlock& part, const std::vector<float>& values)>;
void write_field_in_parts(const BlockExchange* b, const std::vector<int>& kept_x, const std::vector<int>& kept_y,
                          size_t band_rows, std::vector<float>& buf, const PartFill& fill, const PartPut& put);

}  // namespace scarp
