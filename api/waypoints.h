// Waypoints from a dense trajectory, so that an autopilot flying them (straight segments,
// corners on arcs tangent to both segments, each DO_CHANGE_SPEED reached at its own rate)
// flies what was planned:
// - bends: the fewest slot points of a leg (first and last kept) such that the straight
//   segments between them stay within a tolerance of the planned track (the plan's own
//   motion, q + (v + w) t + a t^2 / 2, sampled every slot / 4; distance is to the segment)
//   and the track turns by at most 3 degrees between two (waypoints.cpp says why): the
//   autopilot's arc at each, tangent to both segments, follows the track's own curvature;
// - speed points: on each segment, a waypoint in line with it wherever one commanded
//   airspeed can no longer stay within the speed step of every planned airspeed (a new
//   command there, at least one slot apart), where the plan's point is seen on the
//   segment. In line, they change the airspeed without bending the path, so a
//   speed change needs no turn's spacing. Where the plan changes speed by more than twice
//   the step within one slot, the departure is measured and reported, and where that is
//   faster than the autopilot's rate (flight_sim.h), counted as a ramp.
// The spacing bound is a check: no two bends should be closer than the chord that a turn at
// the airframe's limit needs to stay within the tolerance or to turn 3 degrees, R = v_g^2 /
// a_max at the slowest planned ground speed v_g of the segment, chord min(2 sqrt(2 R tol -
// tol^2), 2 R sin(1.5 deg)). The plan never turns tighter than a_max, so a shorter segment
// (the ground track turns harder) is counted, and the formats warn. No HTTP here.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "api/plan_view.h"
#include "api/waypoint_options.h"

namespace buoyplan::api {

struct LegWaypoints {
  std::vector<std::size_t> points;     // indices into the leg's points, ascending
  std::vector<Vec2> positions;         // where each waypoint is: a bend or a speed point
  std::vector<double> speed_mps;       // commanded airspeed of segment s: points[s] -> [s + 1]
  double max_deviation_m = 0;          // measured, over every segment
  double min_spacing_m = 0;            // the shortest segment but a leg's last one
  double max_speed_departure_mps = 0;  // measured: planned from commanded airspeed
  int too_close = 0;                   // bend segments shorter than the spacing bound, less a slot
  int ramps = 0;  // segments beyond the step where the plan outpaces the autopilot's rate
};

// The leg's waypoints. speed_in_force is the airspeed already commanded when the leg starts
// (kept while it fits); nullopt makes the first segment command its own. Throws
// InvalidInput when the leg has a point with a non-finite position or velocity.
LegWaypoints leg_waypoints(const PlanLeg& leg, const Vec2& wind, double a_max,
                           const WaypointOptions& options, std::optional<double> speed_in_force);

}  // namespace buoyplan::api
