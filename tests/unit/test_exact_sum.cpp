// ExactSum (host/core/exact_sum.hpp): exact until one rounding, so the same bits in any order and any grouping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../../host/core/exact_sum.hpp"

using scarp::ExactSum;

namespace {
double sum_of(const std::vector<double>& v) {
  ExactSum s;
  for (double x : v) s.add(x);
  return s.value();
}
}  // namespace

TEST(ExactSum, RoundsOnceToNearestEven) {
  EXPECT_EQ(sum_of({}), 0.0);
  EXPECT_EQ(sum_of({1.0, 2.0, 3.5}), 6.5);
  // Ten times double(0.1) is 1.000000000000000055511151231257827...: the nearest double is 1 (a running sum
  // gives 0.9999999999999999).
  EXPECT_EQ(sum_of(std::vector<double>(10, 0.1)), 1.0);
  // 1 + 2^-53 is a tie: to even (1); a hair more rounds up.
  EXPECT_EQ(sum_of({1.0, std::ldexp(1.0, -53)}), 1.0);
  EXPECT_EQ(sum_of({1.0, std::ldexp(1.0, -53), std::ldexp(1.0, -1074)}), 1.0 + std::ldexp(1.0, -52));
  // 1 + 3 * 2^-54 = 1 + 0.75 ulp: up.
  EXPECT_EQ(sum_of({1.0, std::ldexp(3.0, -54)}), 1.0 + std::ldexp(1.0, -52));
  // Subnormals and the largest double.
  EXPECT_EQ(sum_of({std::ldexp(1.0, -1074), std::ldexp(1.0, -1074)}), std::ldexp(1.0, -1073));
  EXPECT_EQ(sum_of({1.7976931348623157e308}), 1.7976931348623157e308);
  EXPECT_TRUE(std::isinf(sum_of({1.7976931348623157e308, 1.7976931348623157e308})));
  // The ulp of 2^60 is 256: the exact 2^60 + 2 rounds to 2^60, 2^60 + 200 to 2^60 + 256 (a running sum: 2^60).
  EXPECT_EQ(sum_of({std::ldexp(1.0, 60), 1.0, 1.0}), std::ldexp(1.0, 60));
  EXPECT_EQ(sum_of({std::ldexp(1.0, 60), 100.0, 100.0}), std::ldexp(1.0, 60) + 256.0);
}

TEST(ExactSum, SameBitsInAnyOrderAndGrouping) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> size(0.0, 8.0);
  std::vector<double> v(20000);
  for (double& x : v) x = size(rng);
  const double whole = sum_of(v);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(v.begin(), v.end(), rng);
    EXPECT_EQ(sum_of(v), whole);
    // In blocks, each summed alone and the sums added (what ranks do).
    ExactSum total;
    for (size_t b = 0; b < v.size(); b += 3001) {
      ExactSum part;
      for (size_t k = b; k < std::min(v.size(), b + 3001); ++k) part.add(v[k]);
      total.add(ExactSum::from_limbs(part.limbs().data()));
    }
    EXPECT_EQ(total.value(), whole);
  }
  // Against long double on a well-conditioned sum: within one rounding of the (more precise) long double sum.
  long double ld = 0;
  for (double x : v) ld += x;
  EXPECT_NEAR(static_cast<double>(whole / static_cast<double>(ld)), 1.0, 1e-15);
}

TEST(ExactSum, IgnoresAndCountsNegativeAndNonFinite) {
  ExactSum s;
  s.add(2.0);
  s.add(-1.0);
  s.add(NAN);
  s.add(INFINITY);
  EXPECT_EQ(s.value(), 2.0);
  EXPECT_EQ(s.skipped(), 3);
}
