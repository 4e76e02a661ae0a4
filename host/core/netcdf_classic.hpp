// netcdf_classic.hpp — the size a classic NetCDF file (CDF-1, CDF-2 or CDF-5) must have, from its header. netCDF-C
// reads the data missing from a truncated classic file as zeros or fill values without an error; comparing the
// file's size with the end of its last value, as the header places it, finds such a file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace scarp {

// What the first `n` bytes of a file say as a classic header.
struct ClassicHeader {
  enum class Status {
    not_classic,  // no "CDF" magic with version 1, 2 or 5: another format (netCDF-C decides)
    incomplete,   // the header runs past the n bytes
    damaged,      // a tag, type or dimension id that no classic header holds, a count larger than the file, or a
                  // name longer than NC_MAX_NAME (256) characters
    streaming,    // numrecs unknown (a file being written): the data's end cannot be told
    complete,     // data_end is known
  };
  Status status = Status::not_classic;
  // The offset just past the last byte of data the header describes: the end of the last fixed-size variable or,
  // with records, of the last record variable's value in the last record.
  std::uint64_t data_end = 0;
};
// `file_size` bounds every count (each element of a list takes at least one byte of the file); netCDF-C allocates
// what a count says before it reads the elements, so a damaged count is refused before nc_open sees it.
ClassicHeader read_classic_header(const unsigned char* bytes, std::size_t n, std::uint64_t file_size);

}  // namespace scarp
