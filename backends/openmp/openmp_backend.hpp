// openmp_backend.hpp — the reference backend: the kernels/ passes run line by line (a row of the x-sweep, or a
// block of up to kLineBlock adjacent columns of the y-sweep, per OpenMP iteration), vectorised, with the lines'
// scratch in a per-thread buffer. In a y block the passes roll down the rows (front of row k+1, update of row k,
// shore of row k-1) so that each row is read from memory once; runs of land are carried, not computed.
#pragma once

#include "../backend.hpp"

namespace scarp {

class OpenMPBackend final : public Backend {
 public:
  explicit OpenMPBackend(const SweepGeometry& geometry);
  std::string name() const override { return "openmp"; }
  void upload(const State& state) override;
  void download(State& state) override;
  void adopt(State&& state) override;
  const State* host_state() const override;
  using Backend::sweep;
  void sweep(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet) override;
  void line_flags(Direction dir, std::vector<unsigned char>& wet) override;
  void read_rect(const NodeRect& r, double* values) override;
  void write_rect(const NodeRect& r, const double* values) override;
  void update_max() override;
  void update_arrival(double t, double threshold_m) override;
  void download_arrival(std::vector<double>& arrival) override;
  void upload_arrival(const std::vector<double>& arrival) override;
  void set_pass_observer(PassObserver* observer) override;
  void set_pass_timer(PassTimes* timer) override;

 private:
  static constexpr int kRowsPerBlock = 4;  // rows of the x-sweep timed and given to a thread together
  static constexpr int kLineBlock = 32;  // columns swept together in the y-sweep (4 cache lines of doubles per row:
                                        // longer vector loops, fewer row fetches; OK30 1 thread: 32 is 1.5x faster than 8)
  // Grids of at least kWideFromColumns columns sweep kWideLineBlock at a time: fewer, longer row fetches where a
  // grid row is tens of kB (wet4096 +10%); narrower grids keep 32, which shares them out better between threads
  // (OK30s, 357 columns: 64 was 5-10% slower). Only the grouping of columns changes, not a value.
  static constexpr int kWideLineBlock = 64;
  static constexpr int kWideFromColumns = 2048;
  // Scratch of one block of lines for one thread: post-front state and flag bytes, line_block_*max(nx, ny) each.
  struct LineScratch {
    RealVector c, u, v;
    std::vector<unsigned char> flags;
    std::vector<scarp_index> wide_flags;  // the flag bits as wide integers (the vectorised loops), same layout
    std::vector<unsigned char> row_bits;  // y-sweep: per row of the block, what its front pass found (kRow* bits)
  };
  // The state in the kernels' precision (State's arrays, as scarp_real). In the double build it is a State, which
  // the host reads in place (host_state) and adopt moves in.
#if defined(SCARP_REAL_FLOAT)
  struct RealState {
    RealVector dep, cel, xvel, yvel, hmax, velmax;
  };
#else
  using RealState = State;
#endif
  SweepGeometry geo_;
  int line_block_ = kLineBlock;     // columns of a y block: kLineBlock or kWideLineBlock
  RealState s_;                     // the state, owned by the backend
  RealVector arrival_;              // first-arrival time per node, s (SCARP_NOT_ARRIVED: not yet), nx*ny once used
  RealVector s1_, s2_, zeta_;       // the geometry's metrics as scarp_real (s1_: one per row if s1_per_row_)
  bool s1_per_row_ = false;         // every row's x spacing is one value: s1_ holds ny values
  std::vector<unsigned char> uniform_row_;  // per row: its x spacing is one value (front_update_simd)
  RealVector zeros_;                // curvature factor of the x-sweep (none): max(nx,ny) zeros
  RealVector force_low_, force_high_;  // float build: the sweep's forcing as scarp_real, 3*max(nx,ny) each
  std::vector<LineScratch> scratch_;  // one per OpenMP thread, allocated once
  // Per sweep direction (0: x, 1: y), the time each block of lines took in the last sweep of that direction, s
  // (index = block number, kRowsPerBlock rows or line_block_ columns): the next sweep gives each thread a
  // contiguous range of blocks of about equal cost (balanced_ranges). Only the placement of work on threads
  // depends on it; each block's result does not.
  std::vector<double> block_seconds_[2];
  // Observer mode only: grid-wide scratch (grid layout) and per-line flags, so passes can run one at a time.
  PassObserver* observer_ = nullptr;
  PassTimes* timer_ = nullptr;
  void ensure_grid_scratch();
  void ensure_arrival();
  LineScratch grid_scratch_;
  std::vector<unsigned char> line_wet_;
  void report(Direction dir, const char* pass);  // observer mode: the fields, as double, to observer_
  void sweep_pass_by_pass(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet);
  void sweep_block(const void* setup, int line0, int count, LineScratch& scratch);
  void sweep_lines(const void* setup, int line0, int count, LineScratch& scratch);
  void columns_wet(const scarp_real* cel, int line0, int count, unsigned char* wet) const;
};

}  // namespace scarp
