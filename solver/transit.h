// One flight from start to end: problem (P) solved by SCA or by Ipopt on (P) directly.
#pragma once

#include <string>

#include "solver/plan.h"

namespace buoyplan {

// Empty when the scenario makes sense; else "<field>: <what is wrong>", where field is a
// dotted path such as "params.v_max", "buoys.2.data_bits" or "mission.duration_s".
std::string validate(const Scenario& scenario);

// Plans the flight. Bad input throws std::invalid_argument (message as validate()).
// An infeasible scenario is a Plan with status kInfeasible and a reason, not an exception.
// progress (optional) is called from the solving thread; returning false cancels.
Plan solve_transit(const Scenario& scenario, const IterationCallback& progress = {});

// The boundary conditions a transit mission imposes on its trajectory. An end velocity the
// mission leaves out is free but equal to the other end's: with both ends free the
// optimiser would start fast and coast to stall speed, paying with kinetic energy it was
// given (3.4 kJ of 10.6 kJ on the 600 Mbit chain flight); the SCA bound, which has no
// absolute value, would even brake at a_max from v_max.
Boundary boundary_of(const TransitMission& mission);

}  // namespace buoyplan
