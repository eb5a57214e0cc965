// Initial paths of a transit that loiters: an entry leg, laps of a circle near the buoys,
// an exit leg. They let a flight use more time than the straight line can (a long fixed
// duration), and start data-heavy flights near their optimum instead of on a slow line.
#pragma once

#include <optional>
#include <vector>

#include "solver/plan.h"
#include "solver/schedule_lp.h"

namespace buoyplan {

// What a loiter is planned for. duration_s absent: the loiter lasts as long as its circle
// needs to collect the data (with a small margin). A loiter longer than max_slots slots is
// not tried (a slow turn at a small a_max is a huge circle: 1e-6 m/s^2 asked for 9 GB), and
// at the deadline no further circle is.
struct LoiterRequest {
  Vec2 start = Vec2::Zero(), end = Vec2::Zero();
  std::vector<Buoy> buoys;
  Vec2 wind = Vec2::Zero();
  Parameters params;
  Boundary boundary;
  std::optional<double> duration_s;
  int max_slots = SolverOptions{}.max_slots;
  Deadline deadline = kNoDeadline;
};

// The least-energy loiter over a few circle sizes (by the evaluator, with the LP schedule;
// a flight collecting all the data ranks before any that does not). Start -> a curved leg
// onto a counter-clockwise circle about the data-weighted centre of the buoys -> whole
// laps -> a curved leg off it -> end, at one ground speed, so the airspeed follows in the
// wind and a[n] comes from the airspeeds. The legs leave and arrive with the stated end
// velocities' headings, else with one heading at both ends (v[0] = v[N]), and the positions
// integrate the velocities, so that the loiter passes the evaluator. nullopt when no
// circle fits (the legs alone take longer than the duration, or no ground speed keeps the
// airspeed in [V*, V_max]).
std::optional<Trajectory> loiter_path(const LoiterRequest& request);

// The bounds that prove a fixed-duration transit infeasible, whatever the path: the data
// above T x the rate directly over a buoy (TDMA shares one slot's time between buoys), or
// the end out of reach, |end - start - wind T| > V_max T. nullopt when neither holds.
std::optional<InfeasibilityBound> infeasibility_bound(const Scenario& scenario);

}  // namespace buoyplan
