// Geometry of flights before optimisation: initial paths, and moving a flight to another
// grid or duration. Every returned trajectory satisfies the velocity dynamics exactly.
#pragma once

#include "solver/plan.h"

namespace buoyplan {

// The grid of a flight of the given duration: N+1 = round(duration / nominal slot) slots,
// the slot stretched so that (N+1) * slot = duration exactly.
int slots_for(double duration_s, double nominal_slot_s);

// a[n] from the airspeeds, so that v[n+1] = v[n] + a[n] T holds exactly.
void accelerations_from_airspeed(Trajectory& t);

// Straight flight start -> end with ground speed V along the line (air velocity V u - v_w),
// a = 0. Needs start != end.
Trajectory straight_line(const Vec2& start, const Vec2& end, const Vec2& wind, double ground_speed,
                         double nominal_slot_s);

// The line bent sideways (to the left of travel) by a half sine of amplitude 5 % of its
// length: the initial path of the transit optimisers (paths.cpp says why).
Trajectory bent(Trajectory line);

// The same flight on a grid of `slots` slots: q and v interpolated in time, a from v.
Trajectory resample(const Trajectory& t, int slots);

// The same ground track flown in a new duration: positions keep their place along the
// track, ground velocities scale by old/new duration, airspeed follows in the given wind.
Trajectory retime(const Trajectory& t, double duration_s, const Vec2& wind, double nominal_slot_s);

}  // namespace buoyplan
