// kokkos_backend.hpp — the kernels/ passes as Kokkos parallel_for over (line, node), each pass grid-wide.
// Written to the API shared by Kokkos 3.4 and 4.x (Views, RangePolicy, fence), so a user's own
// OpenMP/CUDA/HIP Kokkos build works unchanged. Kokkos must be initialised by the caller (KokkosRuntime).
#pragma once

#include <memory>
#include <string>

#include "../backend.hpp"

namespace scarp {

// Initialises Kokkos for the life of the process section that holds it (main, the test main); a no-op when
// Kokkos is already initialised. Never constructed by a backend.
class KokkosRuntime {
 public:
  KokkosRuntime(int& argc, char** argv);
  ~KokkosRuntime();
  KokkosRuntime(const KokkosRuntime&) = delete;
  KokkosRuntime& operator=(const KokkosRuntime&) = delete;
  static bool initialized();
  static std::string description();  // execution space and concurrency

 private:
  bool owner_ = false;
};

class KokkosBackend final : public Backend {
 public:
  explicit KokkosBackend(const SweepGeometry& geometry);
  ~KokkosBackend() override;
  std::string name() const override { return "kokkos"; }
  void upload(const State& state) override;
  void download(State& state) override;
  using Backend::sweep;
  void sweep(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet) override;
  void line_flags(Direction dir, std::vector<unsigned char>& wet) override;
  void read_rect(const NodeRect& r, double* values) override;
  void write_rect(const NodeRect& r, const double* values) override;
  void update_max() override;
  void update_arrival(double t, double threshold_m) override;
  void download_arrival(std::vector<double>& arrival) override;
  void upload_arrival(const std::vector<double>& arrival) override;
  void set_pass_observer(PassObserver* observer) override { observer_ = observer; }
  void set_pass_timer(PassTimes* timer) override { timer_ = timer; }
  struct Impl;  // Views (kokkos_backend.cpp)

 private:
  std::unique_ptr<Impl> impl_;
  SweepGeometry geo_;
  PassObserver* observer_ = nullptr;
  PassTimes* timer_ = nullptr;
};

}  // namespace scarp
