// netcdf_classic.cpp — walking a classic NetCDF header (the format specification of netCDF-C's documentation,
// "The NetCDF Classic Format"), every count bounded by the bytes there are.
#include "netcdf_classic.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace scarp {

namespace {

constexpr std::uint64_t kSaturated = UINT64_MAX;

std::uint64_t add(std::uint64_t a, std::uint64_t b) { return a > kSaturated - b ? kSaturated : a + b; }
std::uint64_t mul(std::uint64_t a, std::uint64_t b) { return (b != 0 && a > kSaturated / b) ? kSaturated : a * b; }

// Big-endian reads that stop (ok = false) at the end of the bytes; `damaged` marks what no classic header holds.
struct Cursor {
  const unsigned char* p;
  std::size_t n;
  std::uint64_t file_size;
  std::size_t at = 0;
  bool ok = true;
  bool damaged = false;
  void damage() {
    damaged = true;
    fail();
  }
  std::uint64_t number(int width) {
    if (!ok || n - at < static_cast<std::size_t>(width)) return fail();
    std::uint64_t v = 0;
    for (int k = 0; k < width; ++k) v = (v << 8) | p[at + static_cast<std::size_t>(k)];
    at += static_cast<std::size_t>(width);
    return v;
  }
  void skip(std::uint64_t bytes) {
    if (!ok || bytes > n - at)
      fail();
    else
      at += static_cast<std::size_t>(bytes);
  }
  std::uint64_t fail() {
    ok = false;
    return 0;
  }
};

std::uint64_t padded(std::uint64_t bytes) { return add(bytes, 3) & ~std::uint64_t{3}; }

// Bytes of one value of an external type; 0 for an unknown type.
std::uint64_t type_size(std::uint64_t type) {
  switch (type) {
    case 1: case 2: case 7: return 1;  // byte, char, ubyte
    case 3: case 8: return 2;          // short, ushort
    case 4: case 5: case 9: return 4;  // int, float, uint
    case 6: case 10: case 11: return 8;  // double, int64, uint64
    default: return 0;
  }
}

struct Format {
  int count_width;   // NON_NEG: 4 bytes, 8 in CDF-5
  int offset_width;  // OFFSET (a variable's begin): 4 bytes in CDF-1, else 8
};

// NC_MAX_NAME of netcdf.h: netCDF-C opens a classic file with a longer name, then copies the name into the
// caller's NC_MAX_NAME + 1 buffer (nc_inq_dimname, nc_inq_varname, nc_inq_attname): a stack overflow.
constexpr std::uint64_t kMaxName = 256;

void skip_name(Cursor& c, const Format& f) {
  const std::uint64_t length = c.number(f.count_width);
  if (length > kMaxName) c.damage();
  c.skip(padded(length));
}

// A list's tag and element count; false for an absent list (tag and count 0).
bool list_header(Cursor& c, const Format& f, std::uint64_t tag, std::uint64_t& count) {
  const std::uint64_t t = c.number(4);
  count = c.number(f.count_width);
  if (!c.ok || (t == 0 && count == 0)) return false;
  if (t != tag || count > c.file_size) c.damage();  // every element takes at least one byte
  return c.ok;
}

void skip_attributes(Cursor& c, const Format& f) {
  std::uint64_t count = 0;
  if (!list_header(c, f, 0x0C, count)) return;
  for (std::uint64_t k = 0; k < count && c.ok; ++k) {
    skip_name(c, f);
    const std::uint64_t size = type_size(c.number(4));
    if (size == 0 && c.ok) c.damage();
    const std::uint64_t bytes = padded(mul(c.number(f.count_width), size));
    if (bytes > c.file_size) c.damage();
    c.skip(bytes);
  }
}

struct Variable {
  std::uint64_t bytes = 0;  // of the whole variable, or of one record of a record variable
  std::uint64_t begin = 0;
  bool record = false;
};

void read_variables(Cursor& c, const Format& f, const std::vector<std::uint64_t>& dims, std::vector<Variable>& vars) {
  std::uint64_t count = 0;
  if (!list_header(c, f, 0x0B, count)) return;
  for (std::uint64_t k = 0; k < count && c.ok; ++k) {
    skip_name(c, f);
    const std::uint64_t rank = c.number(f.count_width);
    if (rank > c.file_size) c.damage();
    Variable v;
    std::uint64_t values = 1;
    for (std::uint64_t d = 0; d < rank && c.ok; ++d) {
      const std::uint64_t id = c.number(f.count_width);
      if (c.ok && id >= dims.size()) c.damage();
      if (!c.ok) return;
      if (d == 0 && dims[id] == 0)
        v.record = true;
      else
        values = mul(values, dims[id]);
    }
    skip_attributes(c, f);
    const std::uint64_t size = type_size(c.number(4));
    c.number(f.count_width);  // vsize: recomputed here, as netCDF-C does (it overflows for large variables)
    v.begin = c.number(f.offset_width);
    if (size == 0 && c.ok) c.damage();
    v.bytes = mul(values, size);
    vars.push_back(v);
  }
}

// The end of the data the variables describe (netCDF-C pads each record variable's slab to 4 bytes, except
// when there is only one record variable).
std::uint64_t data_end(const std::vector<Variable>& vars, std::uint64_t numrecs, std::uint64_t header_end) {
  const auto records = std::count_if(vars.begin(), vars.end(), [](const Variable& v) { return v.record; });
  std::uint64_t recsize = 0;
  for (const Variable& v : vars)
    if (v.record) recsize = add(recsize, records == 1 ? v.bytes : padded(v.bytes));
  std::uint64_t end = header_end;
  for (const Variable& v : vars) {
    if (!v.record)
      end = std::max(end, add(v.begin, v.bytes));
    else if (numrecs > 0 && v.bytes > 0)
      end = std::max(end, add(add(v.begin, mul(numrecs - 1, recsize)), v.bytes));
  }
  return end;
}

}  // namespace

ClassicHeader read_classic_header(const unsigned char* bytes, std::size_t n, std::uint64_t file_size) {
  using Status = ClassicHeader::Status;
  ClassicHeader h;
  if (n < 4 || bytes[0] != 'C' || bytes[1] != 'D' || bytes[2] != 'F') return h;
  const int version = bytes[3];
  if (version != 1 && version != 2 && version != 5) return h;
  const Format f{version == 5 ? 8 : 4, version == 1 ? 4 : 8};
  Cursor c{bytes, n, file_size};
  c.skip(4);
  const std::uint64_t numrecs = c.number(f.count_width);
  const bool streaming = numrecs == (version == 5 ? UINT64_MAX : 0xFFFFFFFFu);
  std::vector<std::uint64_t> dims;
  std::uint64_t ndims = 0;
  if (list_header(c, f, 0x0A, ndims))
    for (std::uint64_t k = 0; k < ndims && c.ok; ++k) {
      skip_name(c, f);
      dims.push_back(c.number(f.count_width));
    }
  skip_attributes(c, f);
  std::vector<Variable> vars;
  if (c.ok) read_variables(c, f, dims, vars);
  if (!c.ok) {
    h.status = c.damaged ? Status::damaged : Status::incomplete;
    return h;
  }
  h.status = streaming ? Status::streaming : Status::complete;
  if (!streaming) h.data_end = data_end(vars, numrecs, c.at);
  return h;
}

}  // namespace scarp
