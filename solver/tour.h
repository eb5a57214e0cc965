// Far-apart buoys (the paper's Section V-C, long buoy distance): a visiting order, a
// cyclical loiter at every cluster with large data, transit legs between them that collect
// the small data on the way, each leg solved as problem (P).
#pragma once

#include <vector>

#include "solver/mission.h"

namespace buoyplan {

// The tour mission type (mission.h).
const MissionModule& tour_module();

// Every bad field of a tour scenario; empty when none.
BadFields validate_tour(const Scenario& scenario);

// The longest leg between loiters (start and end included), or a loiter's lap.
ResourceEstimate estimate_tour(const Scenario& scenario);

// plan.legs holds the flights in order; plan.energy_J = sum of leg energy x laps;
// plan.evaluation aggregates them (energy, bits per buoy over all legs, worst violations).
Plan solve_tour(const Scenario& scenario, const IterationCallback& progress = {});

// Buoys no farther than radius_m from some other buoy of the group (single linkage).
std::vector<std::vector<int>> clusters_of(const std::vector<Buoy>& buoys, double radius_m);

// The order of points (indices into `stops`) that least costs flight time from start to end
// in the wind, flown at the range airspeed. Exact for up to 8 stops, nearest neighbour and
// 2-opt beyond.
std::vector<int> visiting_order(const Vec2& start, const Vec2& end, const std::vector<Vec2>& stops,
                                const Vec2& wind, const Parameters& params);

}  // namespace buoyplan
