// block_output.cpp — the owned blocks the output writers write (docs/mpi.md "Output files").
#include "block_output.hpp"

#include <algorithm>
#include <climits>
#include <optional>

#include "../../backends/error.hpp"
#include "parallel.hpp"

#ifdef SCARP_WITH_MPI
#include <mpi.h>
#endif

namespace scarp {

OutputBlock OutputBlock::of(const BlockExchange* b, const Grid& grid) {
  if (b && planted_halo_offset_ignored) return {b->owned(), {b->owned().i0, b->owned().j0, b->local().nx, b->local().ny}};
  if (b) return {b->owned(), b->local()};
  const NodeRect whole{0, 0, grid.nx, grid.ny};
  return {whole, whole};
}

KeptSpan kept_span(const std::vector<int>& kept, int first, int n) {
  const auto lo = std::lower_bound(kept.begin(), kept.end(), first);
  const auto hi = std::lower_bound(lo, kept.end(), first + n);
  return {static_cast<size_t>(lo - kept.begin()), static_cast<size_t>(hi - kept.begin())};
}

KeptBlock kept_block(const NodeRect& owned, const std::vector<int>& kept_x, const std::vector<int>& kept_y) {
  return {kept_span(kept_x, owned.i0, owned.nx), kept_span(kept_y, owned.j0, owned.ny)};
}

void for_each_block(const BlockExchange* b, const std::function<size_t(int rank)>& counts,
                    const std::function<void(std::vector<float>& values)>& fill,
                    const std::function<void(int rank, const std::vector<float>& values)>& put) {
  std::vector<float> values;
  const int n = b ? b->layout().ranks() : 1;
  if (n == 1) {
    values.resize(counts(0));
    fill(values);
    put(0, values);
    return;
  }
#ifdef SCARP_WITH_MPI
  constexpr int kTag = 7301;  // any tag: the blocks of one call are the only messages from r to 0 in flight
  const int me = b->rank();
  if (me != 0) {
    values.resize(counts(me));
    if (values.size() > static_cast<size_t>(INT_MAX)) throw Error("a block of more than 2^31 values cannot be sent");
    fill(values);
    MPI_Send(values.data(), static_cast<int>(values.size()), MPI_FLOAT, 0, kTag, MPI_COMM_WORLD);
    return;
  }
  std::optional<Error> failed;  // the first write error; the remaining blocks are received all the same
  for (int r = 0; r < n; ++r) {
    values.resize(counts(r));
    if (r == 0)
      fill(values);
    else
      MPI_Recv(values.data(), static_cast<int>(values.size()), MPI_FLOAT, r, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (failed) continue;
    try {
      put(r, values);
    } catch (const Error& e) {
      failed = e;
    }
  }
  if (failed) throw *failed;
#else
  throw Error("block output over several ranks needs the MPI build");
#endif
}

void write_field_in_parts(const BlockExchange* b, const std::vector<int>& kept_x, const std::vector<int>& kept_y,
                          size_t band_rows, std::vector<float>& buf, const PartFill& fill, const PartPut& put) {
  if (!b) {
    for (size_t r0 = 0; r0 < kept_y.size(); r0 += band_rows) {
      const KeptBlock band{{0, kept_x.size()}, {r0, std::min(kept_y.size(), r0 + band_rows)}};
      fill(band, buf);
      put(band, buf);
    }
    return;
  }
  auto part_of = [&](int rank) { return kept_block(b->layout().owned(rank), kept_x, kept_y); };
  for_each_block(
      b, [&](int rank) { return part_of(rank).size(); },
      [&](std::vector<float>& values) { fill(part_of(b->rank()), values); },
      [&](int rank, const std::vector<float>& values) { put(part_of(rank), values); });
}

}  // namespace scarp
