// opencl_backend.cpp — OpenCL host code: device choice and checks, program build, buffers, launches.
#define CL_TARGET_OPENCL_VERSION 120
#include "opencl_backend.hpp"

#include <CL/cl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "../backend_shared.hpp"
#include "../error.hpp"

extern const char* const scarp_opencl_sweep_source;  // kernels/cl/sweep.cl, flattened at build time

namespace scarp {

namespace {

const char* cl_error_name(cl_int e) {
  switch (e) {
#define SCARP_CL_CASE(x) \
  case x:                \
    return #x;
    SCARP_CL_CASE(CL_SUCCESS) SCARP_CL_CASE(CL_DEVICE_NOT_FOUND) SCARP_CL_CASE(CL_DEVICE_NOT_AVAILABLE)
    SCARP_CL_CASE(CL_COMPILER_NOT_AVAILABLE) SCARP_CL_CASE(CL_MEM_OBJECT_ALLOCATION_FAILURE)
    SCARP_CL_CASE(CL_OUT_OF_RESOURCES) SCARP_CL_CASE(CL_OUT_OF_HOST_MEMORY) SCARP_CL_CASE(CL_BUILD_PROGRAM_FAILURE)
    SCARP_CL_CASE(CL_INVALID_VALUE) SCARP_CL_CASE(CL_INVALID_DEVICE_TYPE) SCARP_CL_CASE(CL_INVALID_PLATFORM)
    SCARP_CL_CASE(CL_INVALID_DEVICE) SCARP_CL_CASE(CL_INVALID_CONTEXT) SCARP_CL_CASE(CL_INVALID_QUEUE_PROPERTIES)
    SCARP_CL_CASE(CL_INVALID_COMMAND_QUEUE) SCARP_CL_CASE(CL_INVALID_MEM_OBJECT) SCARP_CL_CASE(CL_INVALID_BUILD_OPTIONS)
    SCARP_CL_CASE(CL_INVALID_PROGRAM) SCARP_CL_CASE(CL_INVALID_PROGRAM_EXECUTABLE) SCARP_CL_CASE(CL_INVALID_KERNEL_NAME)
    SCARP_CL_CASE(CL_INVALID_KERNEL) SCARP_CL_CASE(CL_INVALID_ARG_INDEX) SCARP_CL_CASE(CL_INVALID_ARG_VALUE)
    SCARP_CL_CASE(CL_INVALID_ARG_SIZE) SCARP_CL_CASE(CL_INVALID_KERNEL_ARGS) SCARP_CL_CASE(CL_INVALID_WORK_DIMENSION)
    SCARP_CL_CASE(CL_INVALID_WORK_GROUP_SIZE) SCARP_CL_CASE(CL_INVALID_WORK_ITEM_SIZE)
    SCARP_CL_CASE(CL_INVALID_GLOBAL_OFFSET) SCARP_CL_CASE(CL_INVALID_EVENT_WAIT_LIST) SCARP_CL_CASE(CL_INVALID_OPERATION)
    SCARP_CL_CASE(CL_INVALID_BUFFER_SIZE) SCARP_CL_CASE(CL_INVALID_GLOBAL_WORK_SIZE)
    case -1001:
      return "CL_PLATFORM_NOT_FOUND_KHR";
#undef SCARP_CL_CASE
    default:
      return "unknown OpenCL error";
  }
}

void check(cl_int e, const std::string& call) {
  if (e != CL_SUCCESS) throw Error("OpenCL: " + call + " failed: " + cl_error_name(e) + " (" + std::to_string(e) + ")");
}

std::string device_string(cl_device_id d, cl_device_info what) {
  size_t n = 0;
  check(clGetDeviceInfo(d, what, 0, nullptr, &n), "clGetDeviceInfo");
  std::string s(n, '\0');
  check(clGetDeviceInfo(d, what, n, s.data(), nullptr), "clGetDeviceInfo");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

template <class T>
T device_value(cl_device_id d, cl_device_info what) {
  T v{};
  check(clGetDeviceInfo(d, what, sizeof v, &v, nullptr), "clGetDeviceInfo");
  return v;
}

struct DeviceRef {
  int platform, device;
  cl_platform_id pid;
  cl_device_id did;
  std::string name;
};

std::vector<DeviceRef> all_devices() {
  std::vector<DeviceRef> out;
  cl_uint np = 0;
  if (clGetPlatformIDs(0, nullptr, &np) != CL_SUCCESS || np == 0) return out;
  std::vector<cl_platform_id> ps(np);
  check(clGetPlatformIDs(np, ps.data(), nullptr), "clGetPlatformIDs");
  for (cl_uint p = 0; p < np; ++p) {
    cl_uint nd = 0;
    if (clGetDeviceIDs(ps[p], CL_DEVICE_TYPE_ALL, 0, nullptr, &nd) != CL_SUCCESS) continue;
    std::vector<cl_device_id> ds(nd);
    check(clGetDeviceIDs(ps[p], CL_DEVICE_TYPE_ALL, nd, ds.data(), nullptr), "clGetDeviceIDs");
    for (cl_uint d = 0; d < nd; ++d)
      out.push_back({static_cast<int>(p), static_cast<int>(d), ps[p], ds[d], device_string(ds[d], CL_DEVICE_NAME)});
  }
  return out;
}

bool has_fp64(cl_device_id d) { return device_value<cl_device_fp_config>(d, CL_DEVICE_DOUBLE_FP_CONFIG) != 0; }

}  // namespace

std::vector<std::string> opencl_device_list() {
  std::vector<std::string> out;
  for (auto& d : all_devices()) {
    out.push_back("platform " + std::to_string(d.platform) + ", device " + std::to_string(d.device) + ": " + d.name +
                  " (" + device_string(d.did, CL_DEVICE_VERSION) + "), " +
                  std::to_string(device_value<cl_ulong>(d.did, CL_DEVICE_GLOBAL_MEM_SIZE) >> 20) + " MiB, fp64 " +
                  (has_fp64(d.did) ? "yes" : "no"));
  }
  return out;
}

struct OpenCLBackend::Impl {
  cl_device_id device = nullptr;
  cl_context context = nullptr;
  cl_command_queue queue = nullptr;
  cl_program program = nullptr;
  cl_kernel k_flag = nullptr, k_front = nullptr, k_update = nullptr, k_shore = nullptr, k_edge = nullptr, k_max = nullptr,
            k_arrival = nullptr;
  // Device buffers: state (nx*ny doubles each), scratch (grid layout), metrics, forcing, per-line flags.
  cl_mem cel = nullptr, xvel = nullptr, yvel = nullptr, dep = nullptr, hmax = nullptr, velmax = nullptr;
  cl_mem arrival = nullptr;  // first-arrival time per node, s (SCARP_NOT_ARRIVED: not yet), nx*ny
  cl_mem fc = nullptr, fu = nullptr, fv = nullptr, flg = nullptr, line_wet = nullptr;
  cl_mem s1 = nullptr, s2 = nullptr, zeta = nullptr, zeros = nullptr, force_low = nullptr, force_high = nullptr;
  std::string name;
  RealVector staging;                    // upload/download/report: one state array as scarp_real, nx*ny
  RealVector arrival_h;                  // download_arrival: the arrival times as stored, nx*ny
  RealVector force_low_h, force_high_h;  // float build: the sweep's forcing as scarp_real, 3*max(nx,ny)
  RealVector rect_h;                     // float build: read_rect/write_rect's strip as scarp_real, 3*size
  std::vector<unsigned char> line_wet_h;  // line flags of the swept lines on the host (given in, line_flags out)

  ~Impl() {
    for (cl_mem m : {cel, xvel, yvel, dep, hmax, velmax, arrival, fc, fu, fv, flg, line_wet, s1, s2, zeta, zeros,
                     force_low, force_high})
      if (m) clReleaseMemObject(m);
    for (cl_kernel k : {k_flag, k_front, k_update, k_shore, k_edge, k_max, k_arrival})
      if (k) clReleaseKernel(k);
    if (program) clReleaseProgram(program);
    if (queue) clReleaseCommandQueue(queue);
    if (context) clReleaseContext(context);
  }

  cl_mem buffer(size_t bytes, const void* init = nullptr) {
    cl_int e = CL_SUCCESS;
    if (bytes == 0) bytes = 8;  // OpenCL refuses zero-size buffers; a dummy stands in for an unused array
    cl_mem m = clCreateBuffer(context, CL_MEM_READ_WRITE | (init ? CL_MEM_COPY_HOST_PTR : 0), bytes,
                              const_cast<void*>(init), &e);
    check(e, "clCreateBuffer (" + std::to_string(bytes) + " bytes)");
    if (!init) {
      const unsigned char zero = 0;
      check(clEnqueueFillBuffer(queue, m, &zero, 1, 0, bytes, 0, nullptr, nullptr), "clEnqueueFillBuffer");
    }
    return m;
  }
  void write(cl_mem m, const void* p, size_t bytes) {
    check(clEnqueueWriteBuffer(queue, m, CL_TRUE, 0, bytes, p, 0, nullptr, nullptr), "clEnqueueWriteBuffer");
  }
  void read(cl_mem m, void* p, size_t bytes) {
    check(clEnqueueReadBuffer(queue, m, CL_TRUE, 0, bytes, p, 0, nullptr, nullptr), "clEnqueueReadBuffer");
  }
  // A host array of doubles to a scarp_real buffer (rounded through `staging` in the float build).
  void write_real(cl_mem m, const std::vector<double>& v) {
#if defined(SCARP_REAL_FLOAT)
    for (size_t k = 0; k < v.size(); ++k) staging[k] = static_cast<scarp_real>(v[k]);
    write(m, staging.data(), v.size() * sizeof(scarp_real));
#else
    write(m, v.data(), v.size() * sizeof(scarp_real));
#endif
  }
  // A scarp_real buffer of n values to a host array of doubles (resized to n).
  void read_real(cl_mem m, std::vector<double>& v, size_t n) {
    v.resize(n);
#if defined(SCARP_REAL_FLOAT)
    read(m, staging.data(), n * sizeof(scarp_real));
    for (size_t k = 0; k < n; ++k) v[k] = static_cast<double>(staging[k]);
#else
    read(m, v.data(), n * sizeof(scarp_real));
#endif
  }
  cl_kernel kernel(const char* name) {
    cl_int e = CL_SUCCESS;
    cl_kernel k = clCreateKernel(program, name, &e);
    check(e, std::string("clCreateKernel ") + name);
    return k;
  }
};

namespace {

// Sets the arguments of a kernel in order; each argument is a cl_mem, int, cl_long or scarp_real.
template <class... A>
void set_args(cl_kernel k, const char* name, A... args) {
  cl_uint i = 0;
  auto one = [&](auto v) {
    check(clSetKernelArg(k, i, sizeof v, &v), std::string("clSetKernelArg ") + std::to_string(i) + " of " + name);
    ++i;
  };
  (one(args), ...);
}

// An empty range (a block with no line to sweep) launches nothing: OpenCL refuses a zero global size.
void launch(cl_command_queue q, cl_kernel k, const char* name, size_t g0, size_t g1 = 0) {
  if (g0 == 0) return;
  size_t global[2] = {g0, g1};
  check(clEnqueueNDRangeKernel(q, k, g1 ? 2 : 1, nullptr, global, nullptr, 0, nullptr, nullptr),
        std::string("clEnqueueNDRangeKernel ") + name);
}

// This process's rank among the ranks of an MPI job on its node (OpenMPI, Slurm, MPICH / Intel MPI set it in the
// environment), 0 outside one.
int local_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_RANK", "SLURM_LOCALID", "MPI_LOCALRANKID", "PMI_LOCAL_RANK"})
    if (const char* v = std::getenv(name)) return std::max(0, std::atoi(v));
  return 0;
}

}  // namespace

OpenCLBackend::OpenCLBackend(const SweepGeometry& geometry, const std::string& spec)
    : impl_(std::make_unique<Impl>()), geo_(geometry) {
  auto devices = all_devices();
  if (devices.empty()) throw Error("OpenCL: no platform or device found (is an ICD such as pocl-opencl-icd installed?)");
  const DeviceRef* chosen = nullptr;
  int P = -1, D = -1;
  if (spec.empty()) {
    // One device per rank of an MPI job on a node: the local rank's turn among the usable devices (rank 0, and a
    // run without MPI, gets the first).
    std::vector<const DeviceRef*> usable;
    for (auto& d : devices)
      if (!kRealIsDouble || has_fp64(d.did)) usable.push_back(&d);
    if (usable.empty()) throw Error("OpenCL: no device supports double precision (cl_khr_fp64); scarp needs it");
    chosen = usable[static_cast<size_t>(local_rank()) % usable.size()];
  } else if (std::sscanf(spec.c_str(), "%d:%d", &P, &D) == 2) {
    for (auto& d : devices)
      if (d.platform == P && d.device == D) chosen = &d;
    if (!chosen) throw Error("OpenCL: no device " + spec + " (see `scarp info` for the list)");
  } else {
    for (auto& d : devices)
      if (d.name.find(spec) != std::string::npos) {
        chosen = &d;
        break;
      }
    if (!chosen) throw Error("OpenCL: no device whose name contains '" + spec + "' (see `scarp info`)");
  }
  Impl& m = *impl_;
  m.device = chosen->did;
  m.name = chosen->name;
  if (kRealIsDouble && !has_fp64(m.device))
    throw Error("OpenCL: device '" + m.name + "' has no double precision (cl_khr_fp64)");
  const size_t nodes = static_cast<size_t>(geo_.nx) * geo_.ny;
  const cl_ulong need = nodes * (9 * sizeof(scarp_real) + 1);
  const cl_ulong have = device_value<cl_ulong>(m.device, CL_DEVICE_GLOBAL_MEM_SIZE);
  const cl_ulong max_alloc = device_value<cl_ulong>(m.device, CL_DEVICE_MAX_MEM_ALLOC_SIZE);
  if (need > have || nodes * sizeof(scarp_real) > max_alloc)
    throw Error("OpenCL: device '" + m.name + "' has " + std::to_string(have >> 20) + " MiB (largest buffer " +
                std::to_string(max_alloc >> 20) + " MiB); this grid needs " + std::to_string(need >> 20) + " MiB");

  cl_int e = CL_SUCCESS;
  m.context = clCreateContext(nullptr, 1, &m.device, nullptr, nullptr, &e);
  check(e, "clCreateContext");
  m.queue = clCreateCommandQueue(m.context, m.device, 0, &e);
  check(e, "clCreateCommandQueue");

  // The generated prelude, then the flattened kernels/cl/sweep.cl. The float build needs no cl_khr_fp64 and
  // asks for correctly rounded float division and square root where the device has them (OpenCL's default
  // float / and sqrt may be off by ulps), so that it computes what the host backends compute.
#if defined(SCARP_REAL_FLOAT)
  const std::string prelude =
      "#define SCARP_REAL_FLOAT 1\n"
      "#pragma OPENCL FP_CONTRACT OFF\n"
      "#define SCARP_OPENCL 1\n";
  const bool exact_div_sqrt =
      (device_value<cl_device_fp_config>(m.device, CL_DEVICE_SINGLE_FP_CONFIG) & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) != 0;
  const std::string options = exact_div_sqrt ? "-cl-std=CL1.2 -cl-fp32-correctly-rounded-divide-sqrt" : "-cl-std=CL1.2";
#else
  const std::string prelude =
      "#pragma OPENCL EXTENSION cl_khr_fp64 : enable\n"
      "#pragma OPENCL FP_CONTRACT OFF\n"
      "#define SCARP_OPENCL 1\n";
  const std::string options = "-cl-std=CL1.2";
#endif
  const char* sources[2] = {prelude.c_str(), scarp_opencl_sweep_source};
  m.program = clCreateProgramWithSource(m.context, 2, sources, nullptr, &e);
  check(e, "clCreateProgramWithSource");
  e = clBuildProgram(m.program, 1, &m.device, options.c_str(), nullptr, nullptr);
  if (e != CL_SUCCESS) {
    size_t n = 0;
    clGetProgramBuildInfo(m.program, m.device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &n);
    std::string log(n, '\0');
    clGetProgramBuildInfo(m.program, m.device, CL_PROGRAM_BUILD_LOG, n, log.data(), nullptr);
    throw Error("OpenCL: building kernels/cl/sweep.cl for '" + m.name + "' failed (" + cl_error_name(e) +
                "); build log:\n" + log);
  }
  m.k_flag = m.kernel("scarp_cl_line_flag");
  m.k_front = m.kernel("scarp_cl_front");
  m.k_update = m.kernel("scarp_cl_update");
  m.k_shore = m.kernel("scarp_cl_shore");
  m.k_edge = m.kernel("scarp_cl_edge");
  m.k_max = m.kernel("scarp_cl_max");
  m.k_arrival = m.kernel("scarp_cl_arrival");

  const size_t bytes = nodes * sizeof(scarp_real);
  const size_t longest = static_cast<size_t>(std::max(geo_.nx, geo_.ny));
  for (cl_mem* b : {&m.cel, &m.xvel, &m.yvel, &m.dep, &m.hmax, &m.velmax, &m.fc, &m.fu, &m.fv}) *b = m.buffer(bytes);
  m.flg = m.buffer(nodes);
  m.line_wet = m.buffer(longest);
  m.line_wet_h.assign(longest, 0);
  {
    const RealVector none(nodes, SCARP_NOT_ARRIVED);
    m.arrival = m.buffer(bytes, none.data());
  }
  const RealVector s1 = to_real(geo_.s1), s2 = to_real(geo_.s2), zeta = to_real(geo_.zeta);
  m.s1 = m.buffer(s1.size() * sizeof(scarp_real), s1.empty() ? nullptr : s1.data());
  m.s2 = m.buffer(s2.size() * sizeof(scarp_real), s2.empty() ? nullptr : s2.data());
  m.zeta = m.buffer(zeta.size() * sizeof(scarp_real), zeta.empty() ? nullptr : zeta.data());
  m.zeros = m.buffer(longest * sizeof(scarp_real));
  m.force_low = m.buffer(3 * longest * sizeof(scarp_real));
  m.force_high = m.buffer(3 * longest * sizeof(scarp_real));
  if (!kRealIsDouble) {
    m.staging.assign(nodes, 0);
    m.force_low_h.assign(3 * longest, 0);
    m.force_high_h.assign(3 * longest, 0);
  }
  check(clFinish(m.queue), "clFinish");
}

OpenCLBackend::~OpenCLBackend() = default;

std::string OpenCLBackend::device_name() const { return impl_->name; }

void OpenCLBackend::upload(const State& s) {
  check_state_size(s, geo_, "opencl");
  Impl& m = *impl_;
  m.write_real(m.dep, s.dep);
  m.write_real(m.cel, s.cel);
  m.write_real(m.xvel, s.xvel);
  m.write_real(m.yvel, s.yvel);
  m.write_real(m.hmax, s.hmax);
  m.write_real(m.velmax, s.velmax);
}

void OpenCLBackend::download(State& s) {
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  Impl& m = *impl_;
  m.read_real(m.cel, s.cel, n);
  m.read_real(m.xvel, s.xvel, n);
  m.read_real(m.yvel, s.yvel, n);
  m.read_real(m.hmax, s.hmax, n);
  m.read_real(m.velmax, s.velmax, n);
  if (s.dep.size() != n) m.read_real(m.dep, s.dep, n);
}

namespace {
// Host copies of everything, for a pass observer.
void report(OpenCLBackend::Impl& m, const SweepGeometry& g, PassObserver* obs, Direction dir, const char* pass) {
  const size_t n = static_cast<size_t>(g.nx) * g.ny, longest = static_cast<size_t>(std::max(g.nx, g.ny));
  PassCopies c;
  m.read_real(m.cel, c.cel, n);
  m.read_real(m.xvel, c.xvel, n);
  m.read_real(m.yvel, c.yvel, n);
  m.read_real(m.hmax, c.hmax, n);
  m.read_real(m.velmax, c.velmax, n);
  m.read_real(m.fc, c.front_c, n);
  m.read_real(m.fu, c.front_u, n);
  m.read_real(m.fv, c.front_v, n);
  c.front_flags.resize(n);
  m.read(m.flg, c.front_flags.data(), n);
  c.line_wet_swept.resize(longest);
  m.read(m.line_wet, c.line_wet_swept.data(), longest);
  report_pass(*obs, g, dir, pass, c);
}
}  // namespace

namespace {
// Pass 0 (§14.1) into the device's line_wet: flag l = 1 if swept line first+l has a wet node.
void flag_lines(OpenCLBackend::Impl& m, const SweepLines& lines, scarp_real celmin) {
  const cl_long line_step = lines.line_step, stride = lines.stride, ds_line_step = lines.ds_line_step;
  set_args(m.k_flag, "scarp_cl_line_flag", m.cel, m.line_wet, lines.first, lines.count, line_step, stride,
           ds_line_step, lines.n, celmin);
  launch(m.queue, m.k_flag, "scarp_cl_line_flag", static_cast<size_t>(lines.count));
}

// One array's part of read_rect / write_rect: the rectangle r of buffer `b` (a grid of nx columns of
// scarp_real) to or from `host` (r.nx * r.ny values, rows of r.nx). Only the rectangle's rows move.
void copy_rect(OpenCLBackend::Impl& m, cl_mem b, int nx, const NodeRect& r, scarp_real* host, bool read) {
  const size_t w = sizeof(scarp_real);
  const size_t origin[3] = {static_cast<size_t>(r.i0) * w, static_cast<size_t>(r.j0), 0};
  const size_t host_origin[3] = {0, 0, 0};
  const size_t region[3] = {static_cast<size_t>(r.nx) * w, static_cast<size_t>(r.ny), 1};
  const size_t pitch = static_cast<size_t>(nx) * w, host_pitch = static_cast<size_t>(r.nx) * w;
  if (read)
    check(clEnqueueReadBufferRect(m.queue, b, CL_TRUE, origin, host_origin, region, pitch, 0, host_pitch, 0, host, 0,
                                  nullptr, nullptr),
          "clEnqueueReadBufferRect");
  else
    check(clEnqueueWriteBufferRect(m.queue, b, CL_TRUE, origin, host_origin, region, pitch, 0, host_pitch, 0, host, 0,
                                   nullptr, nullptr),
          "clEnqueueWriteBufferRect");
}

// read_rect (read) / write_rect (!read) of cel, xvel, yvel, packed as Backend::read_rect. The double build copies
// straight to or from `values`; the float build through m.rect_h, rounding on the way in.
void transfer_rect(OpenCLBackend::Impl& m, int nx, const NodeRect& r, double* values, bool read) {
  if (r.size() == 0) return;  // OpenCL refuses an empty region
  const cl_mem arrays[3] = {m.cel, m.xvel, m.yvel};
#if defined(SCARP_REAL_FLOAT)
  m.rect_h.resize(3 * r.size());
  if (!read)
    for (size_t p = 0; p < m.rect_h.size(); ++p) m.rect_h[p] = static_cast<scarp_real>(values[p]);
  for (int a = 0; a < 3; ++a) copy_rect(m, arrays[a], nx, r, m.rect_h.data() + a * r.size(), read);
  if (read)
    for (size_t p = 0; p < m.rect_h.size(); ++p) values[p] = static_cast<double>(m.rect_h[p]);
#else
  for (int a = 0; a < 3; ++a) copy_rect(m, arrays[a], nx, r, values + a * r.size(), read);
#endif
}
}  // namespace

void OpenCLBackend::line_flags(Direction dir, std::vector<unsigned char>& wet) {
  if (!reset_line_flags(geo_, dir, wet)) return;
  Impl& m = *impl_;
  const SweepLines lines = sweep_lines(geo_, dir);
  if (lines.count <= 0) return;
  flag_lines(m, lines, sweep_params(geo_).celmin);
  m.read(m.line_wet, wet.data() + lines.first, static_cast<size_t>(lines.count));
}

void OpenCLBackend::read_rect(const NodeRect& r, double* values) {
  check_rect(r, geo_, "opencl");
  transfer_rect(*impl_, geo_.nx, r, values, true);
}

void OpenCLBackend::write_rect(const NodeRect& r, const double* values) {
  check_rect(r, geo_, "opencl");
  transfer_rect(*impl_, geo_.nx, r, const_cast<double*>(values), false);
}

// A block (geo_.block) sweeps its own lines, and runs the edge pass only at the ends that are the grid's edge.
void OpenCLBackend::sweep(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet) {
  const bool along_x = (dir == Direction::x);
  if (along_x ? !geo_.xrun() : !geo_.yrun()) return;
  Impl& m = *impl_;
  const int nx = geo_.nx, ny = geo_.ny;
  const SweepLines lines = sweep_lines(geo_, dir);
  const int first = lines.first, nlines = lines.count;
  const cl_long line_step = lines.line_step, stride = lines.stride, ds_line_step = lines.ds_line_step;
  const int n = lines.n;
  const scarp_sweep_params sp = sweep_params(geo_);
  const scarp_real dt = sp.dt, celmin = sp.celmin, min_flow_depth_m = sp.min_flow_depth_m,
                   manning_n_squared = sp.manning_n_squared;
  cl_mem un = along_x ? m.xvel : m.yvel, ut = along_x ? m.yvel : m.xvel;
  cl_mem ds = along_x ? m.s1 : m.s2, curv = along_x ? m.zeros : m.zeta;
  const int has_forcing = (forcing.low && forcing.high) ? 1 : 0;
  if (has_forcing) {
    const size_t lines = static_cast<size_t>(along_x ? ny : nx);
#if defined(SCARP_REAL_FLOAT)
    stage_forcing(forcing, lines, m.force_low_h.data(), m.force_high_h.data());
    m.write(m.force_low, m.force_low_h.data(), 3 * lines * sizeof(scarp_real));
    m.write(m.force_high, m.force_high_h.data(), 3 * lines * sizeof(scarp_real));
#else
    m.write(m.force_low, forcing.low, 3 * lines * sizeof(double));
    m.write(m.force_high, forcing.high, 3 * lines * sizeof(double));
#endif
  }
  const int along = along_x ? 0 : 1;
  const int low_edge = geo_.low_edge(along_x) ? 1 : 0, high_edge = geo_.high_edge(along_x) ? 1 : 0;
  PassClock clock(timer_);
  auto finished = [&](int pass) {  // after a pass: its time (with a timer) and its fields (with an observer)
    if (timer_) check(clFinish(m.queue), std::string("clFinish after ") + PassTimes::names[pass]);
    clock.lap(pass);
    if (observer_ && pass != PassTimes::line_flag) report(m, geo_, observer_, dir, PassTimes::names[pass]);
  };

  if (line_wet) {  // the given flags (a block's, combined over the blocks of each line) replace pass 0
    for (int l = 0; l < nlines; ++l) m.line_wet_h[static_cast<size_t>(l)] = line_wet[first + l] != 0;
    if (nlines > 0) m.write(m.line_wet, m.line_wet_h.data(), static_cast<size_t>(nlines));
  } else {
    flag_lines(m, lines, celmin);
  }
  finished(PassTimes::line_flag);
  set_args(m.k_front, "scarp_cl_front", m.cel, un, ut, m.dep, m.fc, m.fu, m.fv, m.flg, m.line_wet, first, nlines,
           line_step, stride, ds_line_step, n, dt, celmin, min_flow_depth_m, manning_n_squared);
  launch(m.queue, m.k_front, "scarp_cl_front", static_cast<size_t>(nlines), static_cast<size_t>(n));
  finished(PassTimes::front);
  set_args(m.k_update, "scarp_cl_update", m.fc, m.fu, m.fv, m.flg, m.dep, ds, curv, m.cel, un, ut, m.line_wet, first,
           nlines, line_step, stride, ds_line_step, n, dt, celmin, min_flow_depth_m, manning_n_squared);
  launch(m.queue, m.k_update, "scarp_cl_update", static_cast<size_t>(nlines), static_cast<size_t>(n));
  finished(PassTimes::update);
  set_args(m.k_shore, "scarp_cl_shore", m.flg, m.cel, un, m.line_wet, first, nlines, line_step, stride, ds_line_step, n);
  launch(m.queue, m.k_shore, "scarp_cl_shore", static_cast<size_t>(nlines), static_cast<size_t>(n));
  finished(PassTimes::shore);
  set_args(m.k_edge, "scarp_cl_edge", m.fc, m.fu, m.fv, m.flg, m.dep, ds, curv, m.cel, un, ut, m.line_wet, m.force_low,
           m.force_high, has_forcing, along, low_edge, high_edge, first, nlines, line_step, stride, ds_line_step, n, dt,
           celmin, min_flow_depth_m, manning_n_squared);
  launch(m.queue, m.k_edge, "scarp_cl_edge", static_cast<size_t>(nlines), 2);
  check(clFinish(m.queue), "clFinish after the sweep");
  finished(PassTimes::edge);
}

void OpenCLBackend::update_max() {
  Impl& m = *impl_;
  const cl_long nodes = static_cast<cl_long>(geo_.nx) * geo_.ny;
  const auto t0 = std::chrono::steady_clock::now();
  set_args(m.k_max, "scarp_cl_max", m.cel, m.xvel, m.yvel, m.hmax, m.velmax, nodes);
  launch(m.queue, m.k_max, "scarp_cl_max", static_cast<size_t>(nodes));
  check(clFinish(m.queue), "clFinish after max");
  if (timer_) timer_->seconds[PassTimes::max] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (observer_) report(m, geo_, observer_, Direction::y, "max");
}

void OpenCLBackend::update_arrival(double t, double threshold_m) {
  Impl& m = *impl_;
  const cl_long nodes = static_cast<cl_long>(geo_.nx) * geo_.ny;
  const scarp_real celmin = static_cast<scarp_real>(geo_.celmin()), threshold = static_cast<scarp_real>(threshold_m),
                   time = static_cast<scarp_real>(t);
  set_args(m.k_arrival, "scarp_cl_arrival", m.cel, m.dep, m.arrival, celmin, threshold, time, nodes);
  launch(m.queue, m.k_arrival, "scarp_cl_arrival", static_cast<size_t>(nodes));
  check(clFinish(m.queue), "clFinish after the arrival check");
}

void OpenCLBackend::download_arrival(std::vector<double>& arrival) {
  Impl& m = *impl_;
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  m.arrival_h.resize(n);
  m.read(m.arrival, m.arrival_h.data(), n * sizeof(scarp_real));
  arrival_to_host(m.arrival_h.data(), n, arrival);
}

void OpenCLBackend::upload_arrival(const std::vector<double>& arrival) {
  Impl& m = *impl_;
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  if (arrival.size() != n) throw Error("opencl backend: arrival array size does not match the grid");
  arrival_from_host(arrival, m.arrival_h);
  m.write(m.arrival, m.arrival_h.data(), n * sizeof(scarp_real));
}

}  // namespace scarp
