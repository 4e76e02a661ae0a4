// netcdf.cpp — checked netCDF-C calls.
#include "netcdf.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <fstream>
#include <optional>
#include <utility>

#include <fmt/format.h>

#ifdef SCARP_WITH_MPI
#include <mpi.h>
#include <netcdf_par.h>
#endif

#include "input_checks.hpp"
#include "netcdf_classic.hpp"

namespace scarp {

void nc_check(int status, const std::string& what, const std::string& file) {
  if (status != NC_NOERR) throw Error(file + ": " + what + ": " + nc_strerror(status));
}

namespace {

// Before nc_open: throws Error("<path>: ...") if the file is a classic NetCDF file whose header is damaged
// (netCDF-C would allocate what a damaged count says) or that is shorter than its header says (netCDF-C would
// read the missing values as zeros). Other formats are left to netCDF-C (HDF5 reports its own damage).
void require_sound_classic_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return;  // nc_open says why
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  // The header is read in growing pieces until it is whole (most are a few hundred bytes).
  for (std::uint64_t piece = 1 << 16;; piece *= 4) {
    std::vector<unsigned char> bytes(static_cast<size_t>(std::min(piece, size)));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!in) return;
    const ClassicHeader h = read_classic_header(bytes.data(), bytes.size(), size);
    using Status = ClassicHeader::Status;
    if (h.status == Status::incomplete && bytes.size() < size) continue;
    if (h.status == Status::damaged || h.status == Status::incomplete)
      throw Error(fmt::format("{}: the classic NetCDF header is damaged{} (the file has {} bytes)", path,
                              h.status == Status::incomplete ? " or cut short" : "", size));
    if (h.status == Status::complete && h.data_end > size)
      throw Error(fmt::format("{}: the file is truncated: its header places data up to byte {} but the file has {} "
                              "bytes (an interrupted copy or download?)",
                              path, h.data_end, size));
    return;
  }
}

// Whether MPI is running (an MPI build, between MPI_Init and MPI_Finalize): then a parallel file can be created.
bool mpi_started() {
#ifdef SCARP_WITH_MPI
  int on = 0, off = 0;
  MPI_Initialized(&on);
  MPI_Finalized(&off);
  return on && !off;
#else
  return false;
#endif
}

}  // namespace

NcFile::NcFile(const std::string& path, Mode mode) : path_(path) {
  int id = -1;
  switch (mode) {
    case Mode::read:
      // A FIFO, a device or a NUL byte in the name is refused (nc_open names a missing file).
      if (input_file_exists(path)) require_sound_classic_file(path);
      check(nc_open(path.c_str(), NC_NOWRITE, &id), "cannot open for reading");
      break;
    case Mode::write: check(nc_open(path.c_str(), NC_WRITE, &id), "cannot open for writing"); break;
    case Mode::create_classic:
      require_replaceable_output(path);
      check(nc_create(path.c_str(), NC_CLOBBER, &id), "cannot create");
      break;
    case Mode::create_netcdf4:
      require_replaceable_output(path);
      check(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &id), "cannot create");
      break;
    case Mode::create_netcdf4_parallel:
      require_replaceable_output(path);
      if (mpi_started()) {
#ifdef SCARP_WITH_MPI
        check(nc_create_par(path.c_str(), NC_CLOBBER | NC_NETCDF4, MPI_COMM_WORLD, MPI_INFO_NULL, &id),
              "cannot create (parallel NetCDF-4)");
        parallel_ = true;
#endif
      } else {
        check(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &id), "cannot create");
      }
      break;
  }
  id_ = id;
}

NcFile::~NcFile() {
  if (id_ >= 0) nc_close(id_);
}

NcFile::NcFile(NcFile&& o) noexcept : id_(o.id_), path_(std::move(o.path_)), parallel_(o.parallel_) { o.id_ = -1; }

NcFile& NcFile::operator=(NcFile&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0) nc_close(id_);
    id_ = o.id_;
    path_ = std::move(o.path_);
    parallel_ = o.parallel_;
    o.id_ = -1;
  }
  return *this;
}

void NcFile::close() {
  if (id_ >= 0) {
    int id = id_;
    id_ = -1;
    check(nc_close(id), "cannot close");
  }
}

int NcFile::ndims() const {
  int n = 0;
  check(nc_inq_ndims(id_, &n), "cannot count dimensions");
  return n;
}
int NcFile::nvars() const {
  int n = 0;
  check(nc_inq_nvars(id_, &n), "cannot count variables");
  return n;
}
std::string NcFile::dim_name(int dimid) const {
  char name[NC_MAX_NAME + 1] = {0};
  check(nc_inq_dimname(id_, dimid, name), "cannot read the name of dimension " + std::to_string(dimid + 1));
  return name;
}
size_t NcFile::dim_len(int dimid) const {
  size_t len = 0;
  check(nc_inq_dimlen(id_, dimid, &len), "cannot read the length of dimension " + std::to_string(dimid + 1));
  return len;
}
int NcFile::find_dim(const std::string& name) const {
  int id = -1;
  return nc_inq_dimid(id_, name.c_str(), &id) == NC_NOERR ? id : -1;
}
int NcFile::find_var(const std::string& name) const {
  int id = -1;
  return nc_inq_varid(id_, name.c_str(), &id) == NC_NOERR ? id : -1;
}
std::string NcFile::var_name(int varid) const {
  char name[NC_MAX_NAME + 1] = {0};
  check(nc_inq_varname(id_, varid, name), "cannot read the name of variable " + std::to_string(varid + 1));
  return name;
}
nc_type NcFile::var_type(int varid) const {
  nc_type t = NC_NAT;
  check(nc_inq_vartype(id_, varid, &t), "cannot read the type of variable '" + var_name(varid) + "'");
  return t;
}
std::vector<int> NcFile::var_dims(int varid) const {
  int nd = 0;
  check(nc_inq_varndims(id_, varid, &nd), "cannot read the rank of variable '" + var_name(varid) + "'");
  std::vector<int> dims(static_cast<size_t>(nd));
  if (nd > 0) check(nc_inq_vardimid(id_, varid, dims.data()), "cannot read the dimensions of '" + var_name(varid) + "'");
  return dims;
}
bool NcFile::has_att(int varid, const std::string& name) const {
  size_t len = 0;
  return nc_inq_attlen(id_, varid, name.c_str(), &len) == NC_NOERR;
}
std::vector<double> NcFile::att_numbers(int varid, const std::string& name) const {
  size_t len = 0;
  nc_type t = NC_NAT;
  if (nc_inq_att(id_, varid, name.c_str(), &t, &len) != NC_NOERR || t == NC_CHAR || t == NC_STRING) return {};
  std::vector<double> v(len);
  if (len > 0) check(nc_get_att_double(id_, varid, name.c_str(), v.data()), "cannot read attribute '" + name + "'");
  return v;
}
std::string NcFile::att_text(int varid, const std::string& name) const {
  size_t len = 0;
  nc_type t = NC_NAT;
  if (nc_inq_att(id_, varid, name.c_str(), &t, &len) != NC_NOERR || t != NC_CHAR) return "";
  std::string s(len, '\0');
  check(nc_get_att_text(id_, varid, name.c_str(), s.data()), "cannot read attribute '" + name + "'");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

size_t value_count(const std::vector<size_t>& shape) {
  size_t n = 1;
  for (size_t v : shape) n = (v != 0 && n > SIZE_MAX / v) ? SIZE_MAX : n * v;
  return n;
}

std::string NcFile::reading(int varid) const {
  std::string shape;
  for (int d : var_dims(varid)) shape += (shape.empty() ? "" : " x ") + std::to_string(dim_len(d));
  return path_ + ": reading variable '" + var_name(varid) + "' (" + shape + " values)";
}

std::vector<double> NcFile::read_double(int varid) const {
  std::vector<size_t> count;
  for (int d : var_dims(varid)) count.push_back(dim_len(d));
  return read_double(varid, std::vector<size_t>(count.size(), 0), count);
}
std::vector<float> NcFile::read_float(int varid) const {
  std::vector<size_t> count;
  for (int d : var_dims(varid)) count.push_back(dim_len(d));
  return read_float(varid, std::vector<size_t>(count.size(), 0), count);
}
std::vector<double> NcFile::read_double(int varid, const std::vector<size_t>& start,
                                        const std::vector<size_t>& count) const {
  std::vector<double> v(checked_allocation_size(value_count(count), sizeof(double), reading(varid)));
  if (!v.empty())
    check(nc_get_vara_double(id_, varid, start.data(), count.data(), v.data()),
          "cannot read variable '" + var_name(varid) + "'");
  return v;
}
std::vector<float> NcFile::read_float(int varid, const std::vector<size_t>& start,
                                      const std::vector<size_t>& count) const {
  std::vector<float> v(checked_allocation_size(value_count(count), sizeof(float), reading(varid)));
  if (!v.empty())
    check(nc_get_vara_float(id_, varid, start.data(), count.data(), v.data()),
          "cannot read variable '" + var_name(varid) + "'");
  return v;
}

int NcFile::def_dim(const std::string& name, size_t len) {
  int id = -1;
  check(nc_def_dim(id_, name.c_str(), len == 0 ? NC_UNLIMITED : len, &id), "cannot define dimension '" + name + "'");
  return id;
}
int NcFile::def_var(const std::string& name, nc_type type, const std::vector<int>& dims) {
  int id = -1;
  check(nc_def_var(id_, name.c_str(), type, static_cast<int>(dims.size()), dims.data(), &id),
        "cannot define variable '" + name + "'");
  return id;
}
void NcFile::put_att(int varid, const std::string& name, const std::string& text) {
  check(nc_put_att_text(id_, varid, name.c_str(), text.size(), text.c_str()), "cannot write attribute '" + name + "'");
}
void NcFile::put_att(int varid, const std::string& name, nc_type type, const std::vector<double>& values) {
  check(nc_put_att_double(id_, varid, name.c_str(), type, values.size(), values.data()),
        "cannot write attribute '" + name + "'");
}
void NcFile::def_var_deflate(int varid, int level) {
  check(nc_def_var_deflate(id_, varid, 1, 1, level), "cannot set compression of '" + var_name(varid) + "'");
}
void NcFile::def_var_chunking(int varid, const std::vector<size_t>& chunks) {
  check(nc_def_var_chunking(id_, varid, NC_CHUNKED, chunks.data()), "cannot set chunking of '" + var_name(varid) + "'");
}
void NcFile::def_var_fill(int varid, double value) {
  const std::string what = "cannot set _FillValue of '" + var_name(varid) + "'";
  if (var_type(varid) == NC_FLOAT) {
    const float f = static_cast<float>(value);
    check(nc_def_var_fill(id_, varid, 0, &f), what);
  } else {
    check(nc_def_var_fill(id_, varid, 0, &value), what);
  }
}
void NcFile::enddef() { check(nc_enddef(id_), "cannot leave define mode"); }
void NcFile::set_collective_access() {
  if (!parallel_) return;
#ifdef SCARP_WITH_MPI
  for (int v = 0; v < nvars(); ++v)
    check(nc_var_par_access(id_, v, NC_COLLECTIVE), "cannot make access to '" + var_name(v) + "' collective");
#endif
}
void NcFile::redef() { check(nc_redef(id_), "cannot enter define mode"); }
void NcFile::sync() { check(nc_sync(id_), "cannot sync"); }
// A zero-count write (a rank with no node of a parallel file's hyperslab) may pass an empty vector's data(), which
// may be null: netCDF-C is given a valid pointer all the same.
void NcFile::write_double(int varid, const std::vector<size_t>& start, const std::vector<size_t>& count,
                          const double* data) {
  const double none = 0;
  check(nc_put_vara_double(id_, varid, start.data(), count.data(), data ? data : &none),
        "cannot write '" + var_name(varid) + "'");
}
void NcFile::write_float(int varid, const std::vector<size_t>& start, const std::vector<size_t>& count,
                         const float* data) {
  const float none = 0;
  check(nc_put_vara_float(id_, varid, start.data(), count.data(), data ? data : &none),
        "cannot write '" + var_name(varid) + "'");
}

void NcFile::write_int(int varid, const std::vector<size_t>& start, const std::vector<size_t>& count,
                       const int* data) {
  check(nc_put_vara_int(id_, varid, start.data(), count.data(), data), "cannot write '" + var_name(varid) + "'");
}
void NcFile::write_strings(int varid, size_t start, const std::vector<std::string>& values) {
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  const size_t count = values.size();
  check(nc_put_vara_string(id_, varid, &start, &count, p.data()), "cannot write '" + var_name(varid) + "'");
}

int find_by_prefix(const NcFile& f, bool dims, std::initializer_list<const char*> prefixes) {
  const int n = dims ? f.ndims() : f.nvars();
  for (int id = 0; id < n; ++id) {
    std::string name = dims ? f.dim_name(id) : f.var_name(id);
    for (const char* p : prefixes)
      if (name.compare(0, 3, p) == 0) return id;
  }
  return -1;
}

void require_coordinate_values(const std::vector<double>& values, const std::string& file, const std::string& name) {
  if (values.empty())
    throw Error(file + ": coordinate '" + name + "' has no values (its dimension has length 0): a grid needs a node");
  if (values.size() > static_cast<size_t>(INT_MAX))
    throw Error(file + ": coordinate '" + name + "' has " + std::to_string(values.size()) +
                " values: a grid has at most 2^31 - 1 nodes along an axis");
}

std::vector<double> read_coordinate(const NcFile& f, std::initializer_list<const char*> prefixes, size_t n,
                                    const std::string& what) {
  int id = find_by_prefix(f, false, prefixes);
  if (id < 0) throw Error(f.path() + ": no " + what + " variable");
  auto v = f.read_double(id);
  require_coordinate_values(v, f.path(), f.var_name(id));
  if (v.size() != n)
    throw Error(f.path() + ": " + what + " variable '" + f.var_name(id) + "' has " + std::to_string(v.size()) +
                " values, expected " + std::to_string(n));
  for (size_t k = 0; k + 1 < v.size(); ++k)
    if (!(v[k + 1] > v[k]))
      throw Error(f.path() + ": " + what + " variable '" + f.var_name(id) + "' is not strictly increasing");
  return v;
}

}  // namespace scarp
