#include "solver/resources.h"

#include <algorithm>
#include <cmath>

namespace buoyplan {
namespace {

// Bytes per variable of one nlp solve, all told: the KKT matrix of (P) has some 20 entries
// per variable, MUMPS fills it in several times over, and Ipopt keeps a dozen vectors.
constexpr double kBytesPerVariable = 2000;
constexpr double kVariablesPerSlot = 8;  // q, v, a, s+, s- ... besides one tau per buoy

}  // namespace

ResourceEstimate flight_estimate(const Scenario& s, double distance_m,
                                 std::optional<double> duration_s) {
  ResourceEstimate e;
  e.buoys = static_cast<int>(s.buoys.size());
  for (const Buoy& b : s.buoys) e.data_bits += b.data_bits;
  e.best_rate = rate_at_squared_distance(s.params, 0.0);
  e.data_s = e.best_rate > 0 ? e.data_bits / e.best_rate : 0;
  e.distance_m = distance_m;
  if (duration_s) {
    e.flight_s = *duration_s;
    e.slots_field = {"mission", "duration_s"};
  } else {
    e.flight_s = std::max(e.data_s, distance_m / (s.params.v_max + s.wind.norm()));
    e.slots_field = {"buoys"};
  }
  e.slots = std::ceil(e.flight_s / s.params.slot_s);
  e.memory_bytes = e.slots * (kVariablesPerSlot + e.buoys) * kBytesPerVariable;
  return e;
}

double reaching_lap_m(const std::vector<Buoy>& buoys, const Vec2& center) {
  double farthest = 0;
  for (const Buoy& b : buoys) farthest = std::max(farthest, (b.position - center).norm());
  return 2 * M_PI * farthest;
}

}  // namespace buoyplan
