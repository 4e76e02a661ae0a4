// exact_sum.hpp — the sum of many non-negative doubles, exact until its one final rounding: the same bits in any
// order of the terms (an MPI run's water volume, summed per block, is then the one-process run's; docs/mpi.md).
//
// Every finite double is an integer multiple of 2^-1074; the sum is kept as that integer, in 64-bit limbs wide
// enough for any double (2098 bits) and 2^64 terms more. value() rounds it once, to nearest, ties to even.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace scarp {

class ExactSum {
 public:
  static constexpr int kLimbs = 34;
  // Adds v (finite, >= 0; anything else is ignored and counted, see skipped()).
  void add(double v);
  // Adds another sum (e.g. another rank's).
  void add(const ExactSum& other);
  // The sum, rounded to the nearest double (inf if beyond the largest double).
  double value() const;
  long long skipped() const { return skipped_; }
  // The limbs, least significant first (for sending to other ranks), and a sum from them.
  const std::array<std::uint64_t, kLimbs>& limbs() const { return limbs_; }
  static ExactSum from_limbs(const std::uint64_t* limbs);

 private:
  void add_at(int limb, std::uint64_t value);  // limbs_ += value * 2^(64 limb), carried
  std::array<std::uint64_t, kLimbs> limbs_{};
  long long skipped_ = 0;
};

}  // namespace scarp
