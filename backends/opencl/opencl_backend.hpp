// opencl_backend.hpp — the kernels/ passes as OpenCL kernels, each pass grid-wide (kernels/cl/sweep.cl).
// The program is built at run time from the source embedded at build time, behind a generated prelude
// (cl_khr_fp64, FP_CONTRACT OFF). Double precision is required: a device without fp64 is refused, except in
// the float build (SCARP_REAL=float), whose kernels compute in float and need no cl_khr_fp64.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "../backend.hpp"

namespace scarp {

// "platform P, device D: name (version), memory" for every OpenCL device found ("" list if none).
std::vector<std::string> opencl_device_list();

class OpenCLBackend final : public Backend {
 public:
  // device: "" (first device with fp64; in the float build the first device), "P:D" (platform and device
  // index), or a substring of the name.
  OpenCLBackend(const SweepGeometry& geometry, const std::string& device);
  ~OpenCLBackend() override;
  std::string name() const override { return "opencl"; }
  std::string device_name() const;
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

  struct Impl;  // OpenCL objects and buffers (opencl_backend.cpp)

 private:
  std::unique_ptr<Impl> impl_;
  SweepGeometry geo_;
  PassObserver* observer_ = nullptr;
  PassTimes* timer_ = nullptr;
};

}  // namespace scarp
