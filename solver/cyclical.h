// The paper's cyclical framework: M laps of one closed lap, each collecting Q_k / M.
// Algorithm 2 (patterns.h) finds the initial lap by LPs only; Algorithm 1 refines it by
// sca or nlp and keeps the best exact energy. M and the pattern are searched when not given;
// M on a grid of twice the nominal slot, the winner then refined at the nominal slot
// (docs/model.md, "Problem (P) and its two solvers").
#pragma once

#include "solver/mission.h"

namespace buoyplan {

// The cyclical mission type (mission.h): a plan's trajectory is one closed lap that
// collects Q_k / laps.
const MissionModule& cyclical_module();

// Every bad field of a cyclical scenario ({"mission", "laps"}, ...); empty when none.
BadFields validate_cyclical(const Scenario& scenario);

// A lap that reaches every buoy from the pattern centre, or the entry leg to it.
ResourceEstimate estimate_cyclical(const Scenario& scenario);

// Plans a cyclical mission: trajectory and schedule hold one lap (closed: q[N+1] = q[0],
// v[N+1] = v[0]); plan.energy_J = laps x the lap's exact energy; plan.cyclical tells the
// pattern, the initial lap's energy and the laps sweep. Bad input throws
// InvalidScenario; no feasible lap is a plan with status kInfeasible and a reason.
Plan solve_cyclical(const Scenario& scenario, const IterationCallback& progress = {});

// The laps M tried when the mission leaves them out: the data per lap of the buoy with the
// most data runs from about 1 Gbit down to about 100 Mbit (the paper's Section V range).
std::vector<int> laps_to_try(const std::vector<Buoy>& buoys);

}  // namespace buoyplan
