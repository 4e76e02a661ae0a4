// run_log.cpp — see run_log.hpp.
#include "run_log.hpp"

#include <algorithm>
#include <ctime>

namespace scarp {

std::string local_time_text() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return buf;
}

std::pair<double, double> value_range(const std::vector<double>& values) {
  if (values.empty()) return {0, 0};
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return {*lo, *hi};
}

}  // namespace scarp
