// backend.hpp — the one interface every compute backend implements (BabelStream's Stream, reduced to the
// verbs of the Cliffs time step). All calls block: when a call returns, its results are in place.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "../kernels/portable.h"

namespace scarp {

// The precision the kernels compute in (kernels/portable.h scarp_real; CMake option SCARP_REAL). The host
// interface (State, SweepGeometry, SweepForcing, PassFields) is double in every build: backends keep their own
// storage in scarp_real and convert (round to nearest) at upload and download.
constexpr bool kRealIsDouble = std::is_same_v<scarp_real, double>;
constexpr const char* precision_name() { return kRealIsDouble ? "double (float64)" : "float (float32)"; }
using RealVector = std::vector<scarp_real>;
// out[k] = in[k] rounded to scarp_real (out resized to in's size).
inline void to_real(RealVector& out, const std::vector<double>& in) {
  out.resize(in.size());
  for (size_t k = 0; k < in.size(); ++k) out[k] = static_cast<scarp_real>(in[k]);
}
inline RealVector to_real(const std::vector<double>& in) {
  RealVector out;
  to_real(out, in);
  return out;
}
// out[k] = in[k] (exact; out resized to in's size).
inline void to_double(std::vector<double>& out, const RealVector& in) {
  out.resize(in.size());
  for (size_t k = 0; k < in.size(); ++k) out[k] = static_cast<double>(in[k]);
}

// A grid that is one block of a larger grid (an MPI rank's part, host/core/decomposition.hpp, docs/mpi.md): its
// nodes are the block's own nodes plus a halo of the neighbouring blocks' nodes. The sweeps then sweep only the
// lines given here, and run the edge pass (docs/scheme.md §7.8) only at a line end that is the whole grid's edge:
// at the other ends the line goes on in the next block, and the end node is a halo node whose result is not used.
struct SweepBlock {
  int first_row = 0, last_row = -1;        // rows the x-sweep sweeps, this grid's 0-based indices (last < first: none)
  int first_column = 0, last_column = -1;  // columns the y-sweep sweeps
  bool xrun = false, yrun = false;         // the whole grid's xrun()/yrun() (its nx > 2, ny > 2)
  enum Side { west, east, south, north };
  bool edge[4] = {true, true, true, true};  // per Side: this grid's side is the whole grid's edge
};

// Geometry and fixed parameters of one grid, as the sweeps need them.
struct SweepGeometry {
  int nx = 0, ny = 0;          // nodes along x and y (x fastest in every 2-D array)
  std::vector<double> s1;      // x spacing, m: s1[j*(nx-1) + i] = distance node (i,j) -> (i+1,j); i<nx-1 (empty if nx<=2)
  std::vector<double> s2;      // y spacing, m: s2[j] = distance row j -> j+1; j<ny-1 (empty if ny<=2)
  std::vector<double> zeta;    // curvature factor of the y-sweep per row j, 1/m; ny values (empty if ny<=2)
  double dt = 0;               // time step, s
  double min_flow_depth_m = 0;  // h_min, minimal flow depth, m (> 0)
  double manning_n_squared = 0; // friction coefficient n^2
  std::optional<SweepBlock> block;  // set: this grid is a block of a larger one (lines and edges as it says)
  double celmin() const { return std::sqrt(SCARP_G * min_flow_depth_m); }  // celerity of h_min: dry at or below it, m/s
  // This geometry without its metric arrays (s1, s2, zeta), made without copying them.
  SweepGeometry scalars() const {
    SweepGeometry g;
    g.nx = nx;
    g.ny = ny;
    g.dt = dt;
    g.min_flow_depth_m = min_flow_depth_m;
    g.manning_n_squared = manning_n_squared;
    g.block = block;
    return g;
  }
  bool xrun() const { return block ? block->xrun : nx > 2; }
  bool yrun() const { return block ? block->yrun : ny > 2; }
  // Lines of each sweep (docs/scheme.md §3.1): x-sweep rows and y-sweep columns, 0-based.
  int first_row() const { return block ? block->first_row : (ny > 2 ? 1 : 0); }
  int last_row() const { return block ? block->last_row : (ny > 2 ? ny - 2 : 0); }
  int first_column() const { return block ? block->first_column : (nx > 2 ? 1 : 0); }
  int last_column() const { return block ? block->last_column : (nx > 2 ? nx - 2 : 0); }
  // Whether the edge pass runs at the low (west/south) or high (east/north) end of the lines of a sweep.
  bool low_edge(bool along_x) const { return !block || block->edge[along_x ? SweepBlock::west : SweepBlock::south]; }
  bool high_edge(bool along_x) const { return !block || block->edge[along_x ? SweepBlock::east : SweepBlock::north]; }
};

// A rectangle of a grid's nodes: columns i0 .. i0+nx-1, rows j0 .. j0+ny-1 (0-based).
struct NodeRect {
  int i0 = 0, j0 = 0, nx = 0, ny = 0;
  size_t size() const { return static_cast<size_t>(nx) * static_cast<size_t>(ny); }
};

enum class Direction;

// The lines of one sweep in the grid-wide addressing of kernels/sweep.h (scarp_grid_line): line l of the sweep
// is grid row/column first + l; its node k is at (first + l)*line_step + k*stride.
struct SweepLines {
  int first = 0;               // first line swept (row in the x-sweep, column in the y-sweep), 0-based
  int count = 0;               // lines swept
  int n = 0;                   // nodes per line
  long long line_step = 0, stride = 0, ds_line_step = 0;
  bool along_x = true;
};
SweepLines sweep_lines(const SweepGeometry& g, Direction dir);

struct State;
// Throws Error("<backend> backend: ...") unless every array of the state has nx*ny values.
void check_state_size(const State& s, const SweepGeometry& g, const char* backend);

// The host copy of the backend's arrival times: SCARP_NOT_ARRIVED becomes NaN.
void arrival_to_host(const scarp_real* arrival, size_t n, std::vector<double>& out);
// The inverse (upload_arrival): NaN becomes SCARP_NOT_ARRIVED, a time is rounded to scarp_real (exact for the
// times arrival_to_host gave).
void arrival_from_host(const std::vector<double>& in, RealVector& out);

// Per-line flags of the swept lines (index 0 = first swept line) as a vector over all line indices (nx lines
// in the y-sweep, ny in the x-sweep), 0 for lines not swept: PassFields::line_wet.
std::vector<unsigned char> line_flags_by_index(const SweepGeometry& g, Direction dir, const unsigned char* swept);

// The model state of one grid on the host. Every array has nx*ny values, node (i,j) at j*nx + i.
struct State {
  std::vector<double> dep;     // still-water depth, m: positive below datum, negative = land elevation
  std::vector<double> cel;     // celerity sqrt(g h) of the flow depth h, m/s; <= celmin means dry
  std::vector<double> xvel;    // velocity along x / east, m/s
  std::vector<double> yvel;    // velocity along y / north, m/s
  std::vector<double> hmax;    // running maximum of cel since the first step, m/s
  std::vector<double> velmax;  // running maximum of xvel^2 + yvel^2, m^2/s^2
  void resize(size_t n) {
    for (auto* a : {&dep, &cel, &xvel, &yvel, &hmax, &velmax}) a->assign(n, 0.0);
  }
};

enum class Direction { x, y };

// The start of Backend::line_flags: `wet` set to one 0 per line of the sweep (ny rows in x, nx columns in y); returns
// whether the sweep runs at all (if not, the flags stay 0).
inline bool reset_line_flags(const SweepGeometry& g, Direction dir, std::vector<unsigned char>& wet) {
  const bool along_x = dir == Direction::x;
  wet.assign(static_cast<size_t>(along_x ? g.ny : g.nx), 0);
  return along_x ? g.xrun() : g.yrun();
}

// Boundary forcing of one sweep: for every line (row j in the x-sweep, column i in the y-sweep) the
// 3-vector (u east, v north, eta) at its low end (west/south: `low`) and high end (east/north: `high`),
// index line*3 + component. Null pointers mean still water (all zero).
struct SweepForcing {
  const double* low = nullptr;
  const double* high = nullptr;
};

// Every field after one pass of a sweep, as host copies (debugging and cross-validation: --dump-dir).
// The scratch arrays have the grid's layout; they hold meaningful values only on lines swept in this
// sweep (line_wet[line] != 0; lines are rows in the x-sweep, columns in the y-sweep).
struct PassFields {
  const std::vector<double>& cel;     // celerity, m/s (nx*ny)
  const std::vector<double>& xvel;    // m/s
  const std::vector<double>& yvel;    // m/s
  const std::vector<double>& hmax;    // running max of cel, m/s
  const std::vector<double>& velmax;  // running max of speed squared, m^2/s^2
  const std::vector<double>& front_c;  // post-front celerity, m/s
  const std::vector<double>& front_u;  // post-front velocity along the sweep, m/s
  const std::vector<double>& front_v;  // post-front transverse velocity, m/s
  const std::vector<unsigned char>& front_flags;  // SCARP_FLAG_* bits (kernels/front.h)
  const std::vector<unsigned char>& line_wet;     // per line index (0..nx-1 or 0..ny-1): swept or not
};

class PassObserver {
 public:
  virtual ~PassObserver() = default;
  // pass: "front", "update", "shore", "edge" (dir = the sweep) or "max" (after both sweeps; dir = y).
  virtual void pass(Direction dir, const char* pass, const PassFields& fields) = 0;
};

// Wall time spent in each pass, accumulated over sweeps (`--profile`). With a timer set, backends run every
// pass over the whole grid and wait for it to finish before the next (so the OpenMP backend gives up its
// fused, cache-resident line loop: totals are then a little higher than in a normal run).
struct PassTimes {
  static constexpr int count = 6;
  enum { line_flag, front, update, shore, edge, max };
  static constexpr const char* names[count] = {"line flag", "front", "update", "shore", "edge", "max"};
  double seconds[count] = {};
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Copies the whole state (dep included) to the backend.
  virtual void upload(const State& state) = 0;
  // Takes the state over (dep included), as upload does; a backend that keeps its state in host memory as a State
  // moves it in instead of copying (no second copy of the grid's arrays).
  virtual void adopt(State&& state) { upload(state); }
  // The backend's own state when it lives in host memory as a State (the double build of the openmp backend),
  // current after every call; null where the state must be downloaded.
  virtual const State* host_state() const { return nullptr; }
  // Copies cel, xvel, yvel, hmax and velmax back (dep never changes during a run).
  virtual void download(State& state) = 0;
  // One 1-D sweep of every line in direction `dir` (docs/scheme.md §7/§14).
  void sweep(Direction dir, const SweepForcing& forcing) { sweep(dir, forcing, nullptr); }
  // The same with the line flags of pass 0 given: line_wet[line] (per line index, as line_flags gives them)
  // replaces the backend's own test of each swept line (a block's lines, whose flag is combined over every block
  // that shares the line). Null: the backend tests the lines itself.
  virtual void sweep(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet) = 0;
  // Pass 0 alone (§14.1): wet[line] = 1 if a node of swept line `line` is wet (c > celmin), 0 if not or if the
  // line is not swept; one value per line index (ny rows in the x-sweep, nx columns in the y-sweep).
  virtual void line_flags(Direction dir, std::vector<unsigned char>& wet) = 0;
  // The halo exchange of a block: cel, xvel and yvel of the nodes of `r` copied out of (read_rect) or into
  // (write_rect) the backend, packed as values[(a * r.ny + j) * r.nx + i] for array a = 0 cel, 1 xvel, 2 yvel and
  // node (r.i0 + i, r.j0 + j); 3 * r.size() values. Only these nodes move (a device backend copies the strip).
  virtual void read_rect(const NodeRect& r, double* values) = 0;
  virtual void write_rect(const NodeRect& r, const double* values) = 0;
  // Max-wave tracking after both sweeps (docs/scheme.md §8).
  virtual void update_max() = 0;
  // First arrival (kernels/sweep.h scarp_arrival_node): every node not yet arrived that is wet with |eta| above
  // threshold_m gets the time t (s). The times stay on the backend (none arrived at construction), so a check
  // costs no copy of the state to the host.
  virtual void update_arrival(double t, double threshold_m) = 0;
  // The arrival times, s, NaN where not arrived; nx*ny values, node (i,j) at j*nx + i.
  virtual void download_arrival(std::vector<double>& arrival) = 0;
  // Sets the arrival times as download_arrival gives them (a run resumed from a checkpoint); nx*ny values.
  virtual void upload_arrival(const std::vector<double>& arrival) = 0;
  // With an observer, sweeps run pass by pass over the whole grid and report every field after every pass
  // (slow; for tracing a divergence between backends). Null switches it off.
  virtual void set_pass_observer(PassObserver* observer) = 0;
  // With a timer, every pass's wall time is added to it (see PassTimes). Null switches it off.
  virtual void set_pass_timer(PassTimes* timer) = 0;
};

// Options of backend construction.
struct BackendOptions {
  // The device a device backend runs on (`--device`): "" = its default; for OpenCL the first device with fp64
  // (float build: the first device), "P:D" indices or a part of the device's name. The host backends (openmp,
  // kokkos Serial) have one device and refuse any other choice.
  std::string device;
  // The block layout of every grid in an MPI run (`--decomposition PXxPY`, host/core/decomposition.hpp); "" = the
  // layout with the shortest cuts, chosen per grid. Read by the host (the solver), not by the backends.
  std::string decomposition;
};

// Backends compiled into this binary, reference first.
std::vector<std::string> available_backends();
// Makes a backend by name ("openmp", ...); throws Error naming the choices.
std::unique_ptr<Backend> make_backend(const std::string& name, const SweepGeometry& geometry,
                                      const BackendOptions& options = {});

}  // namespace scarp
