// The paper's cyclical framework: M laps of one closed lap, each collecting Q_k / M.
// Algorithm 2 (patterns.h) finds the initial lap by LPs only; Algorithm 1 refines it by
// sca or nlp and keeps the best exact energy. M and the pattern are searched when not given.
#pragma once

#include "solver/plan.h"

namespace buoyplan {

// Empty when the cyclical scenario makes sense; else "<dotted.field>: <what is wrong>".
std::string validate_cyclical(const Scenario& scenario);

// Plans a cyclical mission: trajectory and schedule hold one lap (closed: q[N+1] = q[0],
// v[N+1] = v[0]); plan.energy_J = laps x the lap's exact energy; plan.cyclical tells the
// pattern, the initial lap's energy and the laps sweep. Bad input throws
// std::invalid_argument; no feasible lap is a plan with status kInfeasible and a reason.
Plan solve_cyclical(const Scenario& scenario, const IterationCallback& progress = {});

// The laps M tried when the mission leaves them out: the data per lap of the buoy with the
// most data runs from about 1 Gbit down to about 100 Mbit (the paper's Section V range).
std::vector<int> laps_to_try(const std::vector<Buoy>& buoys);

}  // namespace buoyplan
