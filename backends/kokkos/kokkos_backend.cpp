// kokkos_backend.cpp — thin Kokkos launcher of kernels/sweep.h.
#define SCARP_USE_KOKKOS_QUALIFIERS 1
#include "kokkos_backend.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "../error.hpp"
#include "../backend_shared.hpp"

namespace scarp {

KokkosRuntime::KokkosRuntime(int& argc, char** argv) {
  if (!Kokkos::is_initialized()) {
    Kokkos::initialize(argc, argv);
    owner_ = true;
  }
}
KokkosRuntime::~KokkosRuntime() {
  if (owner_) Kokkos::finalize();
}
bool KokkosRuntime::initialized() { return Kokkos::is_initialized(); }
std::string KokkosRuntime::description() {
  return std::string(Kokkos::DefaultExecutionSpace::name()) + " (Kokkos " + std::to_string(KOKKOS_VERSION) + ")";
}

using RealView = Kokkos::View<scarp_real*>;  // the kernels' precision (double unless SCARP_REAL=float)
using ByteView = Kokkos::View<unsigned char*>;

struct KokkosBackend::Impl {
  RealView cel, xvel, yvel, dep, hmax, velmax;  // state, nx*ny
  RealView arrival;                             // first-arrival time per node, s (SCARP_NOT_ARRIVED: not yet)
  RealView::HostMirror arrival_h;               // its host copy for download_arrival (the view itself on host spaces)
  RealView fc, fu, fv;                          // post-front scratch, grid layout
  ByteView flg, line_wet;                       // per-node flags; per swept line l (line first+l): "has a wet node"
  ByteView::HostMirror line_wet_h;              // host side of line_wet (given flags in, line_flags out)
  RealView s1, s2, zeta, zeros;                 // metrics (as SweepGeometry); zeros: x-sweep curvature
  RealView force_low, force_high;               // 3 per line
  RealView::HostMirror force_low_h, force_high_h;  // float build: host staging of the forcing as scarp_real
  RealView rect;                                // read_rect/write_rect: the packed strip (Backend's packing), grown
  RealView::HostMirror rect_h;                  // its host side
};

namespace {
RealView view_of(const char* label, const std::vector<double>& v, size_t min_size = 1) {
  RealView d(std::string(label), std::max(v.size(), min_size));
  if (!v.empty()) {
    auto h = Kokkos::create_mirror_view(d);
    for (size_t k = 0; k < v.size(); ++k) h(k) = static_cast<scarp_real>(v[k]);
    Kokkos::deep_copy(d, h);
  }
  return d;
}
void to_device(RealView d, const std::vector<double>& v) {
  auto h = Kokkos::create_mirror_view(d);
  for (size_t k = 0; k < v.size(); ++k) h(k) = static_cast<scarp_real>(v[k]);
  Kokkos::deep_copy(d, h);
}
void to_host(std::vector<double>& v, RealView d, size_t n) {
  auto h = Kokkos::create_mirror_view(d);
  Kokkos::deep_copy(h, d);
  v.resize(n);
  for (size_t k = 0; k < n; ++k) v[k] = static_cast<double>(h(k));
}
void to_host(std::vector<unsigned char>& v, ByteView d, size_t n) {
  auto h = Kokkos::create_mirror_view(d);
  Kokkos::deep_copy(h, d);
  v.resize(n);
  for (size_t k = 0; k < n; ++k) v[k] = h(k);
}
}  // namespace

KokkosBackend::KokkosBackend(const SweepGeometry& geometry) : impl_(std::make_unique<Impl>()), geo_(geometry) {
  if (!KokkosRuntime::initialized())
    throw Error("kokkos backend: Kokkos is not initialised (scarp initialises it in main; tests in their main)");
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny, longest = static_cast<size_t>(std::max(geo_.nx, geo_.ny));
  Impl& m = *impl_;
  m.cel = RealView("cel", n);
  m.xvel = RealView("xvel", n);
  m.yvel = RealView("yvel", n);
  m.dep = RealView("dep", n);
  m.hmax = RealView("hmax", n);
  m.velmax = RealView("velmax", n);
  m.fc = RealView("front_c", n);
  m.fu = RealView("front_u", n);
  m.fv = RealView("front_v", n);
  m.flg = ByteView("front_flags", n);
  m.line_wet = ByteView("line_wet", longest);
  m.line_wet_h = Kokkos::create_mirror_view(m.line_wet);
  m.arrival = RealView("arrival", n);
  Kokkos::deep_copy(m.arrival, SCARP_NOT_ARRIVED);
  m.arrival_h = Kokkos::create_mirror_view(m.arrival);
  m.s1 = view_of("s1", geo_.s1);
  m.s2 = view_of("s2", geo_.s2);
  m.zeta = view_of("zeta", geo_.zeta);
  m.zeros = RealView("zeros", longest);
  m.force_low = RealView("force_low", 3 * longest);
  m.force_high = RealView("force_high", 3 * longest);
  if (!kRealIsDouble) {
    m.force_low_h = Kokkos::create_mirror(m.force_low);
    m.force_high_h = Kokkos::create_mirror(m.force_high);
  }
}

KokkosBackend::~KokkosBackend() = default;

void KokkosBackend::upload(const State& s) {
  check_state_size(s, geo_, "kokkos");
  Impl& m = *impl_;
  to_device(m.dep, s.dep);
  to_device(m.cel, s.cel);
  to_device(m.xvel, s.xvel);
  to_device(m.yvel, s.yvel);
  to_device(m.hmax, s.hmax);
  to_device(m.velmax, s.velmax);
}

void KokkosBackend::download(State& s) {
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  Impl& m = *impl_;
  to_host(s.cel, m.cel, n);
  to_host(s.xvel, m.xvel, n);
  to_host(s.yvel, m.yvel, n);
  to_host(s.hmax, m.hmax, n);
  to_host(s.velmax, m.velmax, n);
  if (s.dep.size() != n) to_host(s.dep, m.dep, n);
}

namespace {
void report(KokkosBackend::Impl& m, const SweepGeometry& g, PassObserver* obs, Direction dir, const char* pass) {
  const size_t n = static_cast<size_t>(g.nx) * g.ny, longest = static_cast<size_t>(std::max(g.nx, g.ny));
  PassCopies c;
  to_host(c.cel, m.cel, n);
  to_host(c.xvel, m.xvel, n);
  to_host(c.yvel, m.yvel, n);
  to_host(c.hmax, m.hmax, n);
  to_host(c.velmax, m.velmax, n);
  to_host(c.front_c, m.fc, n);
  to_host(c.front_u, m.fu, n);
  to_host(c.front_v, m.fv, n);
  to_host(c.front_flags, m.flg, n);
  to_host(c.line_wet_swept, m.line_wet, longest);
  report_pass(*obs, g, dir, pass, c);
}
}  // namespace

namespace {
// Pass 0 (§14.1): wet[l] = 1 if swept line first+l has a wet node (the lines as `lines` gives them).
void flag_lines(KokkosBackend::Impl& m, const SweepLines& lines, scarp_real celmin) {
  const int first = lines.first, n = lines.n;
  const scarp_index line_step = lines.line_step, stride = lines.stride, ds_line_step = lines.ds_line_step;
  const scarp_real* cel = m.cel.data();
  unsigned char* wet = m.line_wet.data();
  Kokkos::parallel_for("scarp_line_flag", Kokkos::RangePolicy<>(0, lines.count), KOKKOS_LAMBDA(const int l) {
    scarp_line L = scarp_grid_line(first + l, line_step, stride, ds_line_step, n);
    wet[l] = static_cast<unsigned char>(scarp_line_is_wet(cel, L, celmin));
  });
}

// The given flags of the swept lines (per line index, Backend::sweep's line_wet) into the device's line_wet.
void set_line_flags(KokkosBackend::Impl& m, const SweepLines& lines, const unsigned char* given) {
  for (int l = 0; l < lines.count; ++l) m.line_wet_h(l) = given[lines.first + l] != 0;
  Kokkos::deep_copy(m.line_wet, m.line_wet_h);
}

// m.rect (and its host side) with room for the three arrays of rectangle r.
void ensure_rect(KokkosBackend::Impl& m, const NodeRect& r) {
  if (m.rect.extent(0) >= 3 * r.size()) return;
  m.rect = RealView("rect", 3 * r.size());
  m.rect_h = Kokkos::create_mirror_view(m.rect);
}

// Copies the rectangle r of cel, xvel, yvel into (pack) or out of (!pack) m.rect, packed as Backend::read_rect.
void pack_rect(KokkosBackend::Impl& m, int nx, const NodeRect& r, bool pack) {
  const long size = static_cast<long>(r.size());
  scarp_real *cel = m.cel.data(), *xvel = m.xvel.data(), *yvel = m.yvel.data(), *packed = m.rect.data();
  const int i0 = r.i0, j0 = r.j0, rnx = r.nx;
  Kokkos::parallel_for("scarp_rect", Kokkos::RangePolicy<>(0, 3 * size), KOKKOS_LAMBDA(const long p) {
    const long a = p / size, node = p % size;
    scarp_real* array = a == 0 ? cel : (a == 1 ? xvel : yvel);
    const scarp_index k = static_cast<scarp_index>(j0 + node / rnx) * nx + (i0 + node % rnx);
    if (pack)
      packed[p] = array[k];
    else
      array[k] = packed[p];
  });
  Kokkos::fence();
}
}  // namespace

void KokkosBackend::line_flags(Direction dir, std::vector<unsigned char>& wet) {
  if (!reset_line_flags(geo_, dir, wet)) return;
  Impl& m = *impl_;
  const SweepLines lines = sweep_lines(geo_, dir);
  flag_lines(m, lines, sweep_params(geo_).celmin);
  Kokkos::deep_copy(m.line_wet_h, m.line_wet);
  for (int l = 0; l < lines.count; ++l) wet[static_cast<size_t>(lines.first + l)] = m.line_wet_h(l);
}

void KokkosBackend::read_rect(const NodeRect& r, double* values) {
  check_rect(r, geo_, "kokkos");
  if (r.size() == 0) return;
  Impl& m = *impl_;
  ensure_rect(m, r);
  pack_rect(m, geo_.nx, r, true);
  Kokkos::deep_copy(m.rect_h, m.rect);
  for (size_t p = 0; p < 3 * r.size(); ++p) values[p] = static_cast<double>(m.rect_h(p));
}

void KokkosBackend::write_rect(const NodeRect& r, const double* values) {
  check_rect(r, geo_, "kokkos");
  if (r.size() == 0) return;
  Impl& m = *impl_;
  ensure_rect(m, r);
  for (size_t p = 0; p < 3 * r.size(); ++p) m.rect_h(p) = static_cast<scarp_real>(values[p]);
  Kokkos::deep_copy(m.rect, m.rect_h);
  pack_rect(m, geo_.nx, r, false);
}

// A block (geo_.block) sweeps its own lines, and runs the edge pass only at the ends that are the grid's edge.
void KokkosBackend::sweep(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet) {
  const bool along_x = (dir == Direction::x);
  if (along_x ? !geo_.xrun() : !geo_.yrun()) return;
  Impl& m = *impl_;
  const int nx = geo_.nx, ny = geo_.ny;
  const SweepLines lines = sweep_lines(geo_, dir);
  const int first = lines.first, nlines = lines.count;
  const scarp_index line_step = lines.line_step, stride = lines.stride, ds_line_step = lines.ds_line_step;
  const int n = lines.n;
  const scarp_sweep_params sp = sweep_params(geo_);
  const bool has_forcing = forcing.low && forcing.high;
  if (has_forcing) {
    const size_t lines = static_cast<size_t>(along_x ? ny : nx);
    const auto range = std::make_pair(size_t(0), 3 * lines);
#if defined(SCARP_REAL_FLOAT)
    // round into the preallocated host staging, then copy (no allocation per sweep)
    stage_forcing(forcing, lines, m.force_low_h.data(), m.force_high_h.data());
    Kokkos::deep_copy(Kokkos::subview(m.force_low, range), Kokkos::subview(m.force_low_h, range));
    Kokkos::deep_copy(Kokkos::subview(m.force_high, range), Kokkos::subview(m.force_high_h, range));
#else
    using HostConst = Kokkos::View<const double*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
    Kokkos::deep_copy(Kokkos::subview(m.force_low, range), HostConst(forcing.low, 3 * lines));
    Kokkos::deep_copy(Kokkos::subview(m.force_high, range), HostConst(forcing.high, 3 * lines));
#endif
  }
  const int along = along_x ? 0 : 1;
  const bool low_edge = geo_.low_edge(along_x), high_edge = geo_.high_edge(along_x);
  // Raw pointers into the Views: the kernels take plain arrays.
  scarp_real* cel = m.cel.data();
  scarp_real* un = along_x ? m.xvel.data() : m.yvel.data();
  scarp_real* ut = along_x ? m.yvel.data() : m.xvel.data();
  const scarp_real* dep = m.dep.data();
  const scarp_real* ds = along_x ? m.s1.data() : m.s2.data();
  const scarp_real* curv = along_x ? m.zeros.data() : m.zeta.data();
  scarp_real *fc = m.fc.data(), *fu = m.fu.data(), *fv = m.fv.data();
  unsigned char *flg = m.flg.data(), *wet = m.line_wet.data();
  const scarp_real *flow = m.force_low.data(), *fhigh = m.force_high.data();
  const long total = static_cast<long>(nlines) * n;
  PassClock clock(timer_);
  auto finished = [&](int pass) {  // after a pass: its time (with a timer) and its fields (with an observer)
    Kokkos::fence();
    clock.lap(pass);
    if (observer_ && pass != PassTimes::line_flag) report(m, geo_, observer_, dir, PassTimes::names[pass]);
  };

  if (line_wet)
    set_line_flags(m, lines, line_wet);
  else
    flag_lines(m, lines, sp.celmin);
  finished(PassTimes::line_flag);
  Kokkos::parallel_for("scarp_front", Kokkos::RangePolicy<>(0, total), KOKKOS_LAMBDA(const long i) {
    const int l = static_cast<int>(i / n), k = static_cast<int>(i % n);
    if (!wet[l]) return;
    scarp_line L = scarp_grid_line(first + l, line_step, stride, ds_line_step, n);
    scarp_front_node(cel, un, ut, dep, fc, fu, fv, flg, L, sp, k);
  });
  finished(PassTimes::front);
  Kokkos::parallel_for("scarp_update", Kokkos::RangePolicy<>(0, total), KOKKOS_LAMBDA(const long i) {
    const int l = static_cast<int>(i / n), k = static_cast<int>(i % n);
    if (!wet[l]) return;
    scarp_line L = scarp_grid_line(first + l, line_step, stride, ds_line_step, n);
    scarp_update_node(fc, fu, fv, flg, dep, ds, curv, cel, un, ut, L, sp, k);
  });
  finished(PassTimes::update);
  Kokkos::parallel_for("scarp_shore", Kokkos::RangePolicy<>(0, total), KOKKOS_LAMBDA(const long i) {
    const int l = static_cast<int>(i / n), k = static_cast<int>(i % n);
    if (!wet[l]) return;
    scarp_line L = scarp_grid_line(first + l, line_step, stride, ds_line_step, n);
    scarp_shore_node(flg, cel, un, L, k);
  });
  finished(PassTimes::shore);
  Kokkos::parallel_for("scarp_edge", Kokkos::RangePolicy<>(0, 2 * nlines), KOKKOS_LAMBDA(const int i) {
    const int l = i / 2, end = i % 2;
    if (!wet[l] || !(end ? high_edge : low_edge)) return;
    scarp_line L = scarp_grid_line(first + l, line_step, stride, ds_line_step, n);
    scarp_forcing b = {0, 0, 0};
    if (has_forcing) b = scarp_line_forcing(end ? fhigh : flow, first + l, along);
    scarp_edge_node(fc, fu, fv, flg, dep, ds, curv, cel, un, ut, L, sp, end ? n - 1 : 0, b);
  });
  finished(PassTimes::edge);
}

void KokkosBackend::update_max() {
  Impl& m = *impl_;
  const long nodes = static_cast<long>(geo_.nx) * geo_.ny;
  const scarp_real *cel = m.cel.data(), *xv = m.xvel.data(), *yv = m.yvel.data();
  scarp_real *hmax = m.hmax.data(), *vmax = m.velmax.data();
  const auto t0 = std::chrono::steady_clock::now();
  Kokkos::parallel_for("scarp_max", Kokkos::RangePolicy<>(0, nodes),
                       KOKKOS_LAMBDA(const long i) { scarp_max_node(cel, xv, yv, hmax, vmax, i); });
  Kokkos::fence();
  if (timer_) timer_->seconds[PassTimes::max] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (observer_) report(m, geo_, observer_, Direction::y, "max");
}

void KokkosBackend::update_arrival(double t, double threshold_m) {
  Impl& m = *impl_;
  const long nodes = static_cast<long>(geo_.nx) * geo_.ny;
  const scarp_real *cel = m.cel.data(), *dep = m.dep.data();
  scarp_real* arrival = m.arrival.data();
  const scarp_real celmin = static_cast<scarp_real>(geo_.celmin()), threshold = static_cast<scarp_real>(threshold_m),
                   time = static_cast<scarp_real>(t);
  Kokkos::parallel_for("scarp_arrival", Kokkos::RangePolicy<>(0, nodes), KOKKOS_LAMBDA(const long i) {
    scarp_arrival_node(cel, dep, arrival, celmin, threshold, time, i);
  });
  Kokkos::fence();
}

void KokkosBackend::download_arrival(std::vector<double>& arrival) {
  Impl& m = *impl_;
  Kokkos::deep_copy(m.arrival_h, m.arrival);
  arrival_to_host(m.arrival_h.data(), m.arrival_h.extent(0), arrival);
}

void KokkosBackend::upload_arrival(const std::vector<double>& arrival) {
  Impl& m = *impl_;
  if (arrival.size() != m.arrival_h.extent(0)) throw Error("kokkos backend: arrival array size does not match the grid");
  RealVector real;
  arrival_from_host(arrival, real);
  for (size_t k = 0; k < real.size(); ++k) m.arrival_h(k) = real[k];
  Kokkos::deep_copy(m.arrival, m.arrival_h);
}

}  // namespace scarp
