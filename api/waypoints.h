// Waypoints from a dense trajectory: the fewest points of a leg (a subset of its slot
// points, first and last kept) such that
// - the straight segments between them stay within a tolerance of the planned track (the
//   track between slot points is the plan's own motion, q + (v + w) t + a t^2 / 2, sampled
//   every slot / 4; distance is to the segment; since the track runs from one end of a
//   segment to the other inside that band, the segment stays as close to the track);
// - each segment can be flown at one commanded airspeed that stays within the speed step of
//   every planned airspeed along it (a new command only where the plan departs from the
//   current one by more than the step);
// - no two waypoints are closer than the chord that a turn at the airframe's limit needs to
//   stay within the tolerance: radius R = v_g^2 / a_max at the slowest planned ground speed
//   v_g of the segment, chord 2 sqrt(2 R tol - tol^2).
// The tolerance is a guarantee. The spacing comes next: a speed change ends a segment only
// once the segment is that long, so on a ramp (the plan accelerating faster than the step
// allows between two spaced waypoints) one segment commands the middle of the ramp, and the
// largest departure from the planned airspeed is measured and reported. The plan never turns
// tighter than a_max, so the tolerance alone never asks for a shorter segment; one that is
// (the ground track turns harder than a_max allows) is counted, and the formats warn.
// Greedy: from each waypoint, the farthest next one that satisfies all three. No HTTP here.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "api/plan_view.h"
#include "api/waypoint_options.h"

namespace buoyplan::api {

struct LegWaypoints {
  std::vector<std::size_t> points;     // indices into the leg's points, ascending
  std::vector<Vec2> positions;         // each waypoint's: its point, or on the segment (below)
  std::vector<double> speed_mps;       // commanded airspeed of segment s: points[s] -> [s + 1]
  double max_deviation_m = 0;          // measured, over every segment
  double min_spacing_m = 0;            // the shortest segment but a leg's last one
  double max_speed_departure_mps = 0;  // measured: planned from commanded airspeed
  int too_close = 0;                   // segments shorter than the spacing bound, less a slot
  int ramps = 0;                       // segments whose speed departure exceeds the step
};

// The leg's waypoints. speed_in_force is the airspeed already commanded when the leg starts
// (kept while it fits); nullopt makes the first segment command its own. Throws
// InvalidInput when the leg has a point with a non-finite position or velocity.
LegWaypoints leg_waypoints(const PlanLeg& leg, const Vec2& wind, double a_max,
                           const WaypointOptions& options, std::optional<double> speed_in_force);

}  // namespace buoyplan::api
