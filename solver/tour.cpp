#include "solver/tour.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <numeric>

#include "solver/cyclical.h"
#include "solver/patterns.h"
#include "solver/refine.h"
#include "solver/transit.h"

namespace buoyplan {
namespace {

using internal::seconds_since;

constexpr int kExactOrderUpTo = 8;

// Flight time from a to b at airspeed V in the wind: the ground speed along the track is
// u.w + sqrt(V^2 - |w_perp|^2).
double flight_time(const Vec2& a, const Vec2& b, const Vec2& wind, double airspeed) {
  const Vec2 d = b - a;
  const double length = d.norm();
  if (length < 1e-9) return 0;
  const Vec2 u = d / length;
  const double along = u.dot(wind), across2 = std::max(0.0, wind.squaredNorm() - along * along);
  return length / (along + std::sqrt(std::max(airspeed * airspeed - across2, 1e-9)));
}

double route_time(const Vec2& start, const Vec2& end, const std::vector<Vec2>& stops,
                  const std::vector<int>& order, const Vec2& wind, double airspeed) {
  double t = 0;
  Vec2 at = start;
  for (int i : order) t += flight_time(at, stops[i], wind, airspeed), at = stops[i];
  return t + flight_time(at, end, wind, airspeed);
}

std::vector<Buoy> pick(const std::vector<Buoy>& buoys, const std::vector<int>& indices) {
  std::vector<Buoy> out;
  for (int i : indices) out.push_back(buoys[i]);
  return out;
}

// One point of the tour: a loitered cluster, or buoys collected on the way.
struct Stop {
  std::vector<int> buoys;
  Vec2 position;
  bool loiter = false;
};

// The tour's time limit covers all its legs: each sub-solve gets what is left of it.
double remaining_s(const Scenario& sc, internal::Clock::time_point start) {
  return std::max(1e-3, sc.solver.time_limit_s - seconds_since(start));
}

bool stopped(PlanStatus s) { return s == PlanStatus::kCancelled || s == PlanStatus::kTimeLimit; }

// A transit leg a -> b collecting `buoys`, joining loiters at their laps' speed.
Plan transit_leg(const Scenario& sc, const Vec2& a, const Vec2& b, std::optional<Vec2> v_a,
                 std::optional<Vec2> v_b, std::vector<Buoy> buoys, const IterationCallback& progress,
                 double time_limit_s) {
  Scenario leg = sc;
  leg.solver.time_limit_s = time_limit_s;
  leg.type = MissionType::kTransit;
  leg.mission = TransitMission{};
  leg.mission.start = a, leg.mission.end = b;
  leg.mission.start_velocity = v_a, leg.mission.end_velocity = v_b;
  if (buoys.empty()) buoys.push_back({"none", a, 0});  // (P) needs a buoy; this one needs no data
  leg.buoys = buoys;
  Plan p = solve_transit(leg, progress);
  p.legs.push_back(Leg{"transit", p.trajectory, p.schedule, p.evaluation, buoys, 1, std::nullopt});
  return p;
}

std::vector<Stop> stops_in_order(const Scenario& sc);

}  // namespace

std::vector<std::vector<int>> clusters_of(const std::vector<Buoy>& buoys, double radius_m) {
  const int n = static_cast<int>(buoys.size());
  std::vector<int> label(n);
  std::iota(label.begin(), label.end(), 0);
  std::function<int(int)> root = [&](int i) { return label[i] == i ? i : label[i] = root(label[i]); };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((buoys[i].position - buoys[j].position).norm() <= radius_m) label[root(i)] = root(j);
  std::vector<std::vector<int>> groups;
  std::vector<int> group_of(n, -1);
  for (int i = 0; i < n; ++i) {
    int& g = group_of[root(i)];
    if (g < 0) g = static_cast<int>(groups.size()), groups.emplace_back();
    groups[g].push_back(i);
  }
  return groups;
}

std::vector<int> visiting_order(const Vec2& start, const Vec2& end, const std::vector<Vec2>& stops,
                                const Vec2& wind, const Parameters& params) {
  const double airspeed = std::max(std::pow(params.C / params.A, 0.25), min_airspeed(params, wind) + 1);
  std::vector<int> order(stops.size());
  std::iota(order.begin(), order.end(), 0);
  auto cost = [&](const std::vector<int>& o) { return route_time(start, end, stops, o, wind, airspeed); };
  if (stops.size() <= kExactOrderUpTo) {
    std::vector<int> best = order;
    do {
      if (cost(order) < cost(best)) best = order;
    } while (std::next_permutation(order.begin(), order.end()));
    return best;
  }
  // Nearest neighbour, then 2-opt until no reversal helps.
  std::vector<int> route;
  std::vector<bool> used(stops.size(), false);
  Vec2 at = start;
  for (std::size_t step = 0; step < stops.size(); ++step) {
    int next = -1;
    for (std::size_t i = 0; i < stops.size(); ++i)
      if (!used[i] && (next < 0 || flight_time(at, stops[i], wind, airspeed) < flight_time(at, stops[next], wind, airspeed)))
        next = static_cast<int>(i);
    used[next] = true, route.push_back(next), at = stops[next];
  }
  for (bool improved = true; improved;) {
    improved = false;
    for (std::size_t i = 0; i + 1 < route.size(); ++i)
      for (std::size_t j = i + 1; j < route.size(); ++j) {
        std::vector<int> candidate = route;
        std::reverse(candidate.begin() + i, candidate.begin() + j + 1);
        if (cost(candidate) < cost(route) - 1e-9) route = candidate, improved = true;
      }
  }
  return route;
}

namespace {

// The clusters of buoys, each one stop, in the order the tour visits them.
std::vector<Stop> stops_in_order(const Scenario& sc) {
  std::vector<Stop> stops;
  for (const std::vector<int>& group : clusters_of(sc.buoys, sc.tour.cluster_radius_m)) {
    Stop s{group, centroid(pick(sc.buoys, group)), false};
    for (int i : group) s.loiter = s.loiter || sc.buoys[i].data_bits >= sc.tour.loiter_bits;
    stops.push_back(s);
  }
  std::vector<Vec2> positions;
  for (const Stop& s : stops) positions.push_back(s.position);
  std::vector<Stop> ordered;
  for (int i : visiting_order(sc.tour.start, sc.tour.end, positions, sc.wind, sc.params))
    ordered.push_back(stops[i]);
  return ordered;
}

}  // namespace

// A round trip (end = start) is fine.
BadFields validate_tour(const Scenario& sc) {
  BadFields errors = validate_common(sc);
  const TourMission& m = sc.tour;
  if (!m.start.allFinite()) errors.push_back({{"mission", "start"}, "must be finite"});
  if (!m.end.allFinite()) errors.push_back({{"mission", "end"}, "must be finite"});
  if (!(std::isfinite(m.loiter_bits) && m.loiter_bits > 0))
    errors.push_back({{"mission", "loiter_bits"}, "must be a positive number"});
  if (!(std::isfinite(m.cluster_radius_m) && m.cluster_radius_m >= 0))
    errors.push_back({{"mission", "cluster_radius_m"}, "must be a number >= 0"});
  return errors;
}

ResourceEstimate estimate_tour(const Scenario& sc) {
  const std::vector<Stop> stops = stops_in_order(sc);
  // No less than the line start -> end, which the service has always counted.
  double longest = (sc.tour.end - sc.tour.start).norm();
  Vec2 at = sc.tour.start;
  for (const Stop& stop : stops) {
    if (!stop.loiter) continue;
    longest = std::max({longest, (stop.position - at).norm(),
                        reaching_lap_m(pick(sc.buoys, stop.buoys), stop.position)});
    at = stop.position;
  }
  return flight_estimate(sc, std::max(longest, (sc.tour.end - at).norm()));
}

Plan solve_tour(const Scenario& sc, const IterationCallback& progress) {
  if (BadFields errors = validate_tour(sc); !errors.empty()) throw InvalidScenario(errors);
  const auto start_clock = internal::Clock::now();
  const std::vector<Stop> stops = stops_in_order(sc);

  // Loiters first: their laps fix where and how fast the transit legs join them.
  Plan plan;
  plan.params = sc.params;
  plan.summary.method = sc.solver.method;
  plan.summary.termination = Termination::kConverged;
  Vec2 at = sc.tour.start;
  std::optional<Vec2> v_at;
  std::vector<Buoy> on_the_way;
  auto add_leg = [&](Leg leg) {
    plan.energy_J += leg.laps * leg.evaluation.energy_J;
    plan.legs.push_back(std::move(leg));
  };
  for (const Stop& stop : stops) {
    if (!stop.loiter) {
      for (int b : stop.buoys) on_the_way.push_back(sc.buoys[b]);
      continue;
    }
    if (progress && !progress(IterationSummary::of_phase("tour", static_cast<int>(plan.legs.size()),
                                                        plan.energy_J, seconds_since(start_clock)))) {
      plan.summary.termination = Termination::kCancelled;
      break;
    }
    Scenario loiter = sc;
    loiter.type = MissionType::kCyclical;
    loiter.buoys = pick(sc.buoys, stop.buoys);
    loiter.cyclical = CyclicalMission{};
    loiter.cyclical.center = stop.position;
    loiter.solver.time_limit_s = remaining_s(sc, start_clock);
    const Plan lap = solve_cyclical(loiter, progress);
    if (stopped(lap.status)) {
      plan.summary.termination = lap.summary.termination;
      break;
    }
    if (!lap.cyclical || lap.trajectory.a.empty()) {
      plan.status = PlanStatus::kInfeasible;
      plan.message = "no loiter lap for the cluster of buoy " + loiter.buoys.front().id + ": " + lap.message;
      return plan;
    }
    const Plan to_loiter = transit_leg(sc, at, lap.trajectory.q.front(), v_at, lap.trajectory.v.front(),
                                       on_the_way, progress, remaining_s(sc, start_clock));
    add_leg(to_loiter.legs.front());
    if (stopped(to_loiter.status)) {
      plan.summary.termination = to_loiter.summary.termination;
      break;
    }
    add_leg(Leg{"loiter", lap.trajectory, lap.schedule, lap.evaluation, per_lap(loiter.buoys, lap.cyclical->laps),
                lap.cyclical->laps, lap.cyclical->shape});
    at = lap.trajectory.q.front(), v_at = lap.trajectory.v.front();
    on_the_way.clear();
  }
  if (plan.summary.termination == Termination::kConverged) {
    const Plan last = transit_leg(sc, at, sc.tour.end, v_at, std::nullopt, on_the_way, progress,
                                  remaining_s(sc, start_clock));
    add_leg(last.legs.front());
    if (stopped(last.status)) plan.summary.termination = last.summary.termination;
  }

  // The plan's evaluation adds up its legs' (each from the one evaluator).
  Evaluation& total = plan.evaluation;
  total.collected_bits.assign(sc.buoys.size(), 0.0);
  total.feasible = true;
  for (const Leg& leg : plan.legs) {
    const Evaluation& e = leg.evaluation;
    total.energy_J += leg.laps * e.energy_J;
    total.lower_bound_J += leg.laps * e.lower_bound_J;
    total.duration_s += leg.laps * e.duration_s;
    total.feasible = total.feasible && e.feasible;
    for (std::size_t k = 0; k < leg.buoys.size(); ++k)
      for (std::size_t j = 0; j < sc.buoys.size(); ++j)
        if (sc.buoys[j].id == leg.buoys[k].id) total.collected_bits[j] += leg.laps * e.collected_bits[k];
    Violations& v = total.violations;
    const Violations& w = e.violations;
    for (auto [mine, theirs] : {std::pair{&v.position_dynamics_m, w.position_dynamics_m},
                                {&v.velocity_dynamics_mps, w.velocity_dynamics_mps},
                                {&v.min_airspeed_mps, w.min_airspeed_mps},
                                {&v.max_airspeed_mps, w.max_airspeed_mps},
                                {&v.max_acceleration_mps2, w.max_acceleration_mps2},
                                {&v.tdma_s, w.tdma_s}, {&v.negative_tau_s, w.negative_tau_s},
                                {&v.boundary_m, w.boundary_m}, {&v.boundary_mps, w.boundary_mps}})
      *mine = std::max(*mine, theirs);
  }
  for (std::size_t j = 0; j < sc.buoys.size(); ++j) {
    const double short_by = sc.buoys[j].data_bits - total.collected_bits[j];
    total.violations.throughput_bits = std::max(total.violations.throughput_bits, short_by);
    if (sc.buoys[j].data_bits > 0)
      total.violations.throughput_relative = std::max(total.violations.throughput_relative, short_by / sc.buoys[j].data_bits);
  }
  total.feasible = total.feasible && total.violations.throughput_relative <= Tolerances{}.throughput_relative;
  plan.summary.wall_s = seconds_since(start_clock);
  plan.status = status_of(plan.summary.termination, total.feasible);
  if (!total.feasible) plan.message = describe_violation(sc.buoys, total);
  return plan;
}

}  // namespace buoyplan
