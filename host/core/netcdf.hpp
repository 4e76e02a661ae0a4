// netcdf.hpp — a thin RAII wrapper over netCDF-C. Every call is checked; a failure throws scarp::Error
// with the library message, what was being done and the file name.
//
// Parallel NetCDF-4 (MPI runs, docs/mpi.md "Output files"): a file created with Mode::create_netcdf4_parallel is
// created by every rank of MPI_COMM_WORLD together (nc_create_par); every define-mode call must then be made on
// every rank with the same arguments, and every write is collective (set_collective_access): each rank calls it,
// a rank with nothing to write with a zero count. Without MPI (or before MPI_Init) that mode is create_netcdf4.
#pragma once

#include <netcdf.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "../../backends/error.hpp"

namespace scarp {

// Throws Error("<file>: <what>: <nc_strerror>") unless status == NC_NOERR.
void nc_check(int status, const std::string& what, const std::string& file);

class NcFile {
 public:
  enum class Mode { read, create_classic, create_netcdf4, write, create_netcdf4_parallel };
  NcFile() = default;
  NcFile(const std::string& path, Mode mode);
  ~NcFile();
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;
  NcFile(NcFile&& o) noexcept;
  NcFile& operator=(NcFile&& o) noexcept;

  bool is_open() const { return id_ >= 0; }
  // Whether the file was opened by every rank together (create_netcdf4_parallel in an MPI run).
  bool parallel() const { return parallel_; }
  int id() const { return id_; }
  const std::string& path() const { return path_; }
  void close();
  void check(int status, const std::string& what) const { nc_check(status, what, path_); }

  // Reading.
  int ndims() const;
  int nvars() const;
  std::string dim_name(int dimid) const;
  size_t dim_len(int dimid) const;
  int find_dim(const std::string& name) const;  // -1 if absent
  int find_var(const std::string& name) const;  // -1 if absent
  std::string var_name(int varid) const;
  nc_type var_type(int varid) const;
  std::vector<int> var_dims(int varid) const;
  std::string att_text(int varid, const std::string& name) const;  // "" if absent
  bool has_att(int varid, const std::string& name) const;
  // A numeric attribute's values converted to double; empty if absent or not numeric.
  std::vector<double> att_numbers(int varid, const std::string& name) const;
  std::vector<double> read_double(int varid) const;  // whole variable, converted to double
  std::vector<float> read_float(int varid) const;    // whole variable, converted to float
  std::vector<double> read_double(int varid, const std::vector<size_t>& start,
                                  const std::vector<size_t>& count) const;
  std::vector<float> read_float(int varid, const std::vector<size_t>& start,
                                const std::vector<size_t>& count) const;

  // Writing (define mode).
  int def_dim(const std::string& name, size_t len);  // len 0 = unlimited
  int def_var(const std::string& name, nc_type type, const std::vector<int>& dims);
  void put_att(int varid, const std::string& name, const std::string& text);
  void put_att(int varid, const std::string& name, nc_type type, const std::vector<double>& values);
  // NetCDF-4 only (define mode): zlib compression with the shuffle filter, level 1..9.
  void def_var_deflate(int varid, int level);
  // NetCDF-4 only (define mode): chunk sizes, one per dimension of the variable.
  void def_var_chunking(int varid, const std::vector<size_t>& chunks);
  // NetCDF-4 only (define mode): the _FillValue attribute, in the variable's own type (float or double).
  void def_var_fill(int varid, double value);
  void enddef();
  // A parallel file (data mode): every variable's reads and writes become collective (nc_var_par_access
  // NC_COLLECTIVE: compressed variables and records of an unlimited dimension need it). No-op on a serial file.
  void set_collective_access();
  void redef();
  void sync();
  void write_double(int varid, const std::vector<size_t>& start, const std::vector<size_t>& count,
                    const double* data);
  void write_float(int varid, const std::vector<size_t>& start, const std::vector<size_t>& count,
                   const float* data);
  void write_int(int varid, const std::vector<size_t>& start, const std::vector<size_t>& count, const int* data);
  // NC_STRING variables (NetCDF-4): values[k] goes to element start[0] + k of a 1-D variable.
  void write_strings(int varid, size_t start, const std::vector<std::string>& values);

 private:
  // "<file>: reading variable '<name>' (<shape> values)", for the size check before a read.
  std::string reading(int varid) const;
  int id_ = -1;
  std::string path_;
  bool parallel_ = false;
};

// The number of values of a variable of this shape, saturated at SIZE_MAX (declared dimensions may multiply past
// it; checked_allocation_size then refuses it).
size_t value_count(const std::vector<size_t>& shape);

// The id of the first dimension (dims) or variable whose name starts (first three characters) with one of the
// prefixes, -1 if none: how Cliffs and its tools find coordinates in initial-condition and sea-state files.
int find_by_prefix(const NcFile& f, bool dims, std::initializer_list<const char*> prefixes);

// Throws Error("<file>: coordinate '<name>' has no values ...") if `values` is empty (a dimension of length 0,
// such as an unlimited dimension without records) or holds more than INT_MAX values (node indices are int):
// every coordinate reader calls it first.
void require_coordinate_values(const std::vector<double>& values, const std::string& file, const std::string& name);

// The coordinate variable found by prefix: n values, strictly increasing (`what` names it in the error).
std::vector<double> read_coordinate(const NcFile& f, std::initializer_list<const char*> prefixes, size_t n,
                                    const std::string& what);

}  // namespace scarp
