// Fleets (issue 26): several aircraft share the buoys, each within its battery. The search
// assigns groups of buoys to aircraft and prices every candidate assignment by exact tour
// solves (solver/tour.h), one per aircraft. Those solves are the expensive part, and they
// are independent: the search hands each round's tours at once to a TourSolver, which the
// command line runs one after another and the service fans out as child jobs to every
// worker (docs/model.md, "Fleets").
#pragma once

#include <functional>
#include <vector>

#include "solver/mission.h"

namespace buoyplan {

// The fleet mission type (mission.h).
const MissionModule& fleet_module();

// Every bad field of a fleet scenario ({"mission", "uavs", "1", "battery_J"}, ...).
BadFields validate_fleet(const Scenario& scenario);

// The largest one aircraft's tour of every buoy could be: a tour estimate of all of them.
ResourceEstimate estimate_fleet(const Scenario& scenario);

// Solves tour scenarios and returns their plans in the same order; a tour that was stopped
// or failed is a plan that says so. Called with every tour of one round of the search at
// once, so that they can run in parallel. It must be deterministic in its input (the same
// tour, the same plan: a search re-run after a lost worker then finds the same fleet plan).
using TourSolver = std::function<std::vector<Plan>(const std::vector<Scenario>& tours)>;

// One tour after another in this process, by the tour solver, each stopping when progress
// asks (the command line's, and the fleet module's solve).
TourSolver sequential_tours(const IterationCallback& progress);

// The tour scenario of one aircraft collecting `buoys` (a subset of the scenario's): its
// airframe (without its battery, which the fleet's part holds), start and end, the fleet's
// loiter_bits and cluster_radius_m, the scenario's wind and solver options. The same
// aircraft and buoys give the same scenario.
Scenario aircraft_tour(const Scenario& fleet, std::size_t uav, const std::vector<Buoy>& buoys);

// The fleet plan: plan.fleet holds every aircraft's part, plan.evaluation the fleet's
// totals from the parts' evaluations (evaluate_fleet). Progress reports phase "fleet", the
// tours solved so far as the iteration, and the best fleet energy found.
Plan solve_fleet(const Scenario& scenario, const TourSolver& tours,
                 const IterationCallback& progress = {});

// The one evaluator, aircraft by aircraft: each part's plan re-evaluated against its tour
// scenario (its plan's evaluation and energy replaced by that), and the fleet's totals:
// energies and lower bounds summed, each buoy's bits from the aircraft that serves it (0
// when none does), the worst of every violation, the makespan as the duration; feasible when
// every part is, within its battery, and every buoy is served.
Evaluation evaluate_fleet(const Scenario& scenario, std::vector<FleetPart>& parts);

}  // namespace buoyplan
