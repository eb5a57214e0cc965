// Golden-section search for the least of a unimodal function on an interval.
#pragma once

#include <cmath>
#include <utility>

namespace buoyplan {

inline const double kGoldenRatioConjugate = 0.5 * (std::sqrt(5.0) - 1.0);  // 1 / phi

// Each step compares f at the interval's two golden points, computed afresh from its ends
// (so no round-off drifts between steps), and drops the part beyond the worse one. Stops
// after max_steps, or once the interval is no wider than min_relative_width times its upper
// end. Returns the final interval. f is asked for both points every step, one of them the
// point the last step kept, recomputed: an f too costly to evaluate twice must answer it
// from memory.
template <class F>
std::pair<double, double> golden_section(F f, double a, double b, int max_steps,
                                         double min_relative_width = 0) {
  for (int i = 0; i < max_steps && b - a > min_relative_width * b; ++i) {
    const double x1 = b - kGoldenRatioConjugate * (b - a);
    const double x2 = a + kGoldenRatioConjugate * (b - a);
    if (f(x1) < f(x2))
      b = x2;
    else
      a = x1;
  }
  return {a, b};
}

}  // namespace buoyplan
