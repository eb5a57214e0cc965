#include "solver/paths.h"

#include <algorithm>
#include <cmath>

namespace buoyplan {
void accelerations_from_airspeed(Trajectory& t) {
  t.a.resize(t.v.size() - 1);
  for (std::size_t n = 0; n + 1 < t.v.size(); ++n) t.a[n] = (t.v[n + 1] - t.v[n]) / t.slot_s;
}

int slots_for(double duration_s, double nominal_slot_s) {
  return std::max(1, static_cast<int>(std::lround(duration_s / nominal_slot_s)));
}

Trajectory straight_line(const Vec2& start, const Vec2& end, const Vec2& wind, double ground_speed,
                         double nominal_slot_s) {
  const Vec2 d = end - start;
  const double duration = d.norm() / ground_speed;
  const int slots = slots_for(duration, nominal_slot_s);
  Trajectory t;
  t.slot_s = duration / slots;
  const Vec2 air = ground_speed * d.normalized() - wind;
  for (int n = 0; n <= slots; ++n) {
    t.q.push_back(start + d * (static_cast<double>(n) / slots));
    t.v.push_back(air);
  }
  t.a.assign(slots, Vec2::Zero());
  return t;
}

// Why bend: by symmetry a straight line through a buoy is a saddle point of (P). Ipopt
// regularises at a saddle instead of following negative curvature, and a convex SCA step
// from a symmetric point stays symmetric, so neither leaves the line. Measured on the
// 600 Mbit chain flight: 629 Ipopt iterations to 13.4 kJ from the line, 37 iterations to
// 9.24 kJ from the bent line.
Trajectory bent(Trajectory line) {
  const Vec2 d = line.q.back() - line.q.front();
  const Vec2 left(-d.y() / d.norm(), d.x() / d.norm());
  const double amplitude = 0.05 * d.norm(), T = line.duration_s();
  for (int n = 0; n <= line.num_slots(); ++n) {
    const double phase = M_PI * n * line.slot_s / T;
    line.q[n] += amplitude * std::sin(phase) * left;
    line.v[n] += amplitude * M_PI / T * std::cos(phase) * left;
  }
  accelerations_from_airspeed(line);
  return line;
}

Trajectory resample(const Trajectory& t, int slots) {
  Trajectory r;
  r.slot_s = t.duration_s() / slots;
  for (int n = 0; n <= slots; ++n) {
    const double pos = std::min(n * r.slot_s / t.slot_s, static_cast<double>(t.num_slots()));
    const int i = std::min(static_cast<int>(pos), t.num_slots() - 1);
    const double f = pos - i;
    r.q.push_back((1 - f) * t.q[i] + f * t.q[i + 1]);
    r.v.push_back((1 - f) * t.v[i] + f * t.v[i + 1]);
  }
  accelerations_from_airspeed(r);
  return r;
}

Trajectory retime(const Trajectory& t, double duration_s, const Vec2& wind, double nominal_slot_s) {
  const double stretch = duration_s / t.duration_s();
  Trajectory r = resample(t, slots_for(duration_s, nominal_slot_s));
  r.slot_s *= stretch;
  for (Vec2& v : r.v) v = (v + wind) / stretch - wind;
  accelerations_from_airspeed(r);
  return r;
}

}  // namespace buoyplan
