// netcdf_classic.hpp — the size a classic NetCDF file (CDF-1, CDF-2 or CDF-5) must have, from its header. netCDF-C
// reads the data missing from a truncated classic file as zeros or fill values without an error; comparing the
// file's size with the end of its last value, as the header places it, finds such a file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace scarp {

// The offset just past the last byte of data that the header at `bytes` (the first `n` bytes of the file)
// describes: the end of the last fixed-size variable or, with records, of the last record variable's value in
// the last record. Empty if the bytes are not a classic header, the header runs past `n` bytes, or the file is
// being streamed (numrecs unknown).
std::optional<std::uint64_t> classic_data_end(const unsigned char* bytes, std::size_t n);

}  // namespace scarp
