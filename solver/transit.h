// One flight from start to end: problem (P) solved by SCA or by Ipopt on (P) directly.
#pragma once

#include <string>

#include "solver/mission.h"

namespace buoyplan {

// The transit mission type (mission.h).
const MissionModule& transit_module();

// Every bad field of a transit scenario ({"mission", "duration_s"}, ...); empty when none.
BadFields validate_transit(const Scenario& scenario);

// The line start -> end, or the given duration.
ResourceEstimate estimate_transit(const Scenario& scenario);

// Plans the flight. Bad input throws InvalidScenario (every field validate_transit names).
// A scenario a bound proves infeasible (loiter.h) is a Plan with status kInfeasible, the
// bound and a reason, not an exception; a flight the solver cannot make feasible without
// such a proof is a Plan with status kFailed.
// progress (optional) is called from the solving thread; returning false cancels.
Plan solve_transit(const Scenario& scenario, const IterationCallback& progress = {});

// The boundary conditions a transit mission imposes on its trajectory. An end velocity the
// mission leaves out is free but equal to the other end's: with both ends free the
// optimiser would start fast and coast to stall speed, paying with kinetic energy it was
// given (3.4 kJ of 10.6 kJ on the 600 Mbit chain flight); the SCA bound, which has no
// absolute value, would even brake at a_max from v_max.
Boundary boundary_of(const TransitMission& mission);

// What a plan checked as one flight meets: every buoy's data and the transit boundary. A
// tour's plan given back is checked so too.
Requirements flight_requirements(const Scenario& scenario, int laps = 1);

}  // namespace buoyplan
