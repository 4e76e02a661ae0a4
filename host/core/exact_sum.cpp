// exact_sum.cpp — an order-independent sum of non-negative doubles (exact_sum.hpp).
#include "exact_sum.hpp"

#include <cmath>
#include <cstring>

namespace scarp {

void ExactSum::add_at(int limb, std::uint64_t value) {
  for (int k = limb; k < kLimbs && value != 0; ++k) {
    const std::uint64_t before = limbs_[static_cast<size_t>(k)];
    limbs_[static_cast<size_t>(k)] = before + value;
    value = limbs_[static_cast<size_t>(k)] < before ? 1 : 0;  // the carry
  }
}

void ExactSum::add(double v) {
  if (!(v >= 0) || !std::isfinite(v)) {
    ++skipped_;
    return;
  }
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  // v = mantissa * 2^(shift - 1074): subnormals (biased 0) have shift 0, normals the hidden bit and shift biased - 1.
  int shift = 0;
  if (biased > 0) {
    mantissa |= std::uint64_t{1} << 52;
    shift = biased - 1;
  }
  if (mantissa == 0) return;
  const int limb = shift / 64, offset = shift % 64;
  add_at(limb, mantissa << offset);
  if (offset > 11) add_at(limb + 1, mantissa >> (64 - offset));  // the bits that did not fit (53 + offset > 64)
}

void ExactSum::add(const ExactSum& other) {
  for (int k = 0; k < kLimbs; ++k) add_at(k, other.limbs_[static_cast<size_t>(k)]);
  skipped_ += other.skipped_;
}

ExactSum ExactSum::from_limbs(const std::uint64_t* limbs) {
  ExactSum s;
  for (int k = 0; k < kLimbs; ++k) s.limbs_[static_cast<size_t>(k)] = limbs[k];
  return s;
}

double ExactSum::value() const {
  auto bit = [&](int p) { return p >= 0 && ((limbs_[static_cast<size_t>(p / 64)] >> (p % 64)) & 1) != 0; };
  int top = kLimbs * 64 - 1;  // the highest set bit
  while (top >= 0 && !bit(top)) --top;
  if (top < 0) return 0.0;
  if (top < 53) {  // fewer than 54 bits: exact as a double times 2^-1074
    std::uint64_t m = limbs_[0];
    return std::ldexp(static_cast<double>(m), -1074);
  }
  // The 53 bits from the top, then round to nearest, ties to even, on the bits below.
  std::uint64_t m = 0;
  for (int p = top; p > top - 53; --p) m = (m << 1) | (bit(p) ? 1 : 0);
  const int low = top - 53;  // the first bit below the kept ones
  const bool half = bit(low);
  bool rest = false;
  for (int p = low - 1; p >= 0 && !rest; --p) rest = bit(p);
  if (half && (rest || (m & 1))) ++m;  // may carry to 2^53: still exact as a double
  return std::ldexp(static_cast<double>(m), top - 52 - 1074);
}

}  // namespace scarp
