// run_log.hpp — small helpers of the run logs and summaries of both modes.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace scarp {

// The local date and time "YYYY-MM-DD hh:mm:ss" (logs, history attributes).
std::string local_time_text();
// (min, max) of the values, (0, 0) if there are none (spacing and depth ranges of the logs).
std::pair<double, double> value_range(const std::vector<double>& values);

}  // namespace scarp
