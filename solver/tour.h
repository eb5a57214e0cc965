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

// plan.legs holds the flights in order; plan.trajectory and plan.schedule are all of them
// joined (join_legs), which plan.evaluation and plan.energy_J are the evaluation of.
Plan solve_tour(const Scenario& scenario, const IterationCallback& progress = {});

// The cyclical scenario a tour loiters at a cluster by: the cluster's buoys about `center`
// (its centroid), the tour's wind, airframe and solver options.
Scenario loiter_scenario(const Scenario& tour, const std::vector<Buoy>& cluster,
                         const Vec2& center);

// A loiter's solved plan (of loiter_scenario) as a lap a tour may be given to fly there.
// nullopt when the plan has no lap.
std::optional<KnownLoiter> known_loiter(const std::vector<Buoy>& cluster, const Plan& loiter);

// The whole flight of `legs` as one trajectory and schedule (one column per buoy of `buoys`,
// matched by id; a leg's other buoys are dropped): every leg in order, a loiter's lap
// `laps` times, each leg's first point standing for the last point of the one before.
// Leg slots differ, so the flight holds its points' times (t); sets each leg's first_point.
void join_legs(const std::vector<Buoy>& buoys, std::vector<Leg>& legs, Trajectory& flight,
               Schedule& schedule);

// buoys[i] for each i of indices, in that order.
std::vector<Buoy> pick(const std::vector<Buoy>& buoys, const std::vector<int>& indices);

// Buoys no farther than radius_m from some other buoy of the group (single linkage).
std::vector<std::vector<int>> clusters_of(const std::vector<Buoy>& buoys, double radius_m);

// Flight time from a to b at airspeed V in the wind: the ground speed along the track is
// u.w + sqrt(V^2 - |w_perp|^2).
double flight_time(const Vec2& a, const Vec2& b, const Vec2& wind, double airspeed);

// The airspeed tours reckon their order at: the least power's (C/A)^(1/4), or 1 m/s above
// V* in a stronger wind.
double range_airspeed(const Parameters& params, const Vec2& wind);

// The order of points (indices into `stops`) that least costs flight time from start to end
// in the wind, flown at the range airspeed. Exact for up to exact_up_to stops (every order),
// nearest neighbour and 2-opt beyond.
inline constexpr int kExactOrderUpTo = 8;
std::vector<int> visiting_order(const Vec2& start, const Vec2& end, const std::vector<Vec2>& stops,
                                const Vec2& wind, const Parameters& params,
                                int exact_up_to = kExactOrderUpTo);

}  // namespace buoyplan
