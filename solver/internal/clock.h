// The one clock of a solve: deadlines, elapsed times in progress reports and summaries.
#pragma once

#include <chrono>

namespace buoyplan::internal {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace buoyplan::internal
