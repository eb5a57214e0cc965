#include "solver/tour.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <numeric>
#include <set>

#include "solver/cyclical.h"
#include "solver/evaluate.h"
#include "solver/patterns.h"
#include "solver/progress.h"
#include "solver/refine.h"
#include "solver/transit.h"

namespace buoyplan {
namespace {

using internal::seconds_since;

double route_time(const Vec2& start, const Vec2& end, const std::vector<Vec2>& stops,
                  const std::vector<int>& order, const Vec2& wind, double airspeed) {
  double t = 0;
  Vec2 at = start;
  for (int i : order) t += flight_time(at, stops[i], wind, airspeed), at = stops[i];
  return t + flight_time(at, end, wind, airspeed);
}

// One point of the tour: a loitered cluster, or buoys collected on the way.
struct Stop {
  std::vector<int> buoys;
  Vec2 position;
  bool loiter = false;
};

// A transit leg to every loitered stop, its loiter, and the leg to the end.
std::size_t legs_of(const std::vector<Stop>& stops) {
  return 1 + 2 * std::count_if(stops.begin(), stops.end(), [](const Stop& s) { return s.loiter; });
}

bool stopped(PlanStatus s) { return s == PlanStatus::kCancelled || s == PlanStatus::kTimeLimit; }

// A transit leg a -> b collecting `buoys`, joining loiters at their laps' speed.
Plan transit_leg(const Scenario& sc, const Vec2& a, const Vec2& b, std::optional<Vec2> v_a,
                 std::optional<Vec2> v_b, std::vector<Buoy> buoys,
                 const IterationCallback& progress, double time_limit_s) {
  Scenario leg = sc;
  leg.solver.time_limit_s = time_limit_s;
  TransitMission& transit = leg.mission.emplace<TransitMission>();
  transit.start = a, transit.end = b;
  transit.start_velocity = v_a, transit.end_velocity = v_b;
  if (buoys.empty()) buoys.push_back({"none", a, 0});  // (P) needs a buoy; this one needs no data
  leg.buoys = buoys;
  Plan p = solve_transit(leg, progress);
  p.legs.push_back(Leg{"transit", p.trajectory, p.schedule, p.evaluation, buoys, 1, std::nullopt});
  return p;
}

std::vector<Stop> stops_in_order(const Scenario& sc);

}  // namespace

std::vector<Buoy> pick(const std::vector<Buoy>& buoys, const std::vector<int>& indices) {
  std::vector<Buoy> out;
  for (int i : indices) out.push_back(buoys[i]);
  return out;
}

double flight_time(const Vec2& a, const Vec2& b, const Vec2& wind, double airspeed) {
  const Vec2 d = b - a;
  const double length = d.norm();
  if (length < 1e-9) return 0;
  const Vec2 u = d / length;
  const double along = u.dot(wind), across2 = std::max(0.0, wind.squaredNorm() - along * along);
  return length / (along + std::sqrt(std::max(airspeed * airspeed - across2, 1e-9)));
}

double range_airspeed(const Parameters& params, const Vec2& wind) {
  return std::max(std::pow(params.C / params.A, 0.25), min_airspeed(params, wind) + 1);
}

std::vector<std::vector<int>> clusters_of(const std::vector<Buoy>& buoys, double radius_m) {
  const int n = static_cast<int>(buoys.size());
  std::vector<int> label(n);
  std::iota(label.begin(), label.end(), 0);
  std::function<int(int)> root = [&](int i) {
    return label[i] == i ? i : label[i] = root(label[i]);
  };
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
                                const Vec2& wind, const Parameters& params, int exact_up_to) {
  const double airspeed = range_airspeed(params, wind);
  std::vector<int> order(stops.size());
  std::iota(order.begin(), order.end(), 0);
  auto cost = [&](const std::vector<int>& o) {
    return route_time(start, end, stops, o, wind, airspeed);
  };
  if (static_cast<int>(stops.size()) <= exact_up_to) {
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
      if (!used[i] && (next < 0 || flight_time(at, stops[i], wind, airspeed) <
                                       flight_time(at, stops[next], wind, airspeed)))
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
  const TourMission& m = std::get<TourMission>(sc.mission);
  std::vector<Stop> stops;
  for (const std::vector<int>& group : clusters_of(sc.buoys, m.cluster_radius_m)) {
    Stop s{group, centroid(pick(sc.buoys, group)), false};
    double data_bits = 0;
    for (int i : group) data_bits += sc.buoys[i].data_bits;
    // A cluster's data is collected in one place: what it holds together decides.
    s.loiter = data_bits >= m.loiter_bits;
    stops.push_back(s);
  }
  std::vector<Vec2> positions;
  for (const Stop& s : stops) positions.push_back(s.position);
  std::vector<Stop> ordered;
  for (int i : visiting_order(m.start, m.end, positions, sc.wind, sc.params))
    ordered.push_back(stops[i]);
  return ordered;
}

}  // namespace

namespace {

// A given lap is flown as it is, and the evaluator judges the tour that flies it; here only
// what would make it no lap: buoys the scenario lacks, shapes that do not fit, a lap that
// does not close or is longer than the grid allows.
BadFields known_loiter_problems(const Scenario& sc, const KnownLoiter& known) {
  BadFields errors;
  std::set<std::string> seen;
  for (std::size_t k = 0; k < known.buoys.size(); ++k) {
    const std::string& id = known.buoys[k];
    const bool in_scenario = std::any_of(sc.buoys.begin(), sc.buoys.end(),
                                         [&](const Buoy& b) { return b.id == id; });
    if (!in_scenario || !seen.insert(id).second)
      errors.push_back({{"buoys", std::to_string(k)}, "must name a buoy of the scenario, once"});
  }
  if (known.buoys.empty()) errors.push_back({{"buoys"}, "must name the cluster's buoys"});
  if (known.laps < 1) errors.push_back({{"laps"}, "must be an integer >= 1"});
  const Trajectory& lap = known.lap;
  if (const std::string unfit = check_shapes(lap, known.schedule, known.buoys.size());
      !unfit.empty())
    errors.push_back({{"trajectory"}, unfit});
  else if (!lap.uniform() || lap.num_slots() > sc.solver.max_slots)
    errors.push_back({{"trajectory"}, "must be one lap of equal slots, at most solver.max_slots"});
  else if ((lap.q.back() - lap.q.front()).norm() > 1e-3 ||
           (lap.v.back() - lap.v.front()).norm() > 1e-3)
    errors.push_back({{"trajectory"}, "must be a closed lap: its last point its first"});
  return errors;
}

}  // namespace

// A round trip (end = start) is fine.
BadFields validate_tour(const Scenario& sc) {
  BadFields errors = validate_common(sc);
  const TourMission& m = std::get<TourMission>(sc.mission);
  if (!is_position(m.start)) errors.push_back({{"mission", "start"}, kPositionRule});
  if (!is_position(m.end)) errors.push_back({{"mission", "end"}, kPositionRule});
  if (!(std::isfinite(m.loiter_bits) && m.loiter_bits > 0))
    errors.push_back({{"mission", "loiter_bits"}, "must be a positive number"});
  if (!(std::isfinite(m.cluster_radius_m) && m.cluster_radius_m >= 0))
    errors.push_back({{"mission", "cluster_radius_m"}, "must be a number >= 0"});
  for (std::size_t i = 0; i < m.loiters.size(); ++i) {
    BadFields own = known_loiter_problems(sc, m.loiters[i]);
    for (BadField& e : own) e.field.insert(e.field.begin(), {"mission", "loiters", std::to_string(i)});
    errors.insert(errors.end(), own.begin(), own.end());
  }
  return errors;
}

namespace {

// A tour's plan is checked as one flight, from the tour's start to its end. Its end
// velocity is not tied to its start's, as a free transit's is: the legs tie them to the
// first and the last loiter's, which differ.
Requirements tour_requirements(const Scenario& sc, int laps) {
  const TourMission& m = std::get<TourMission>(sc.mission);
  Scenario flight = sc;
  TransitMission& transit = flight.mission.emplace<TransitMission>();
  transit.start = m.start, transit.end = m.end;
  Requirements need = flight_requirements(flight, laps);
  need.boundary.same_end_velocity = false;
  return need;
}

}  // namespace

const MissionModule& tour_module() {
  static const MissionModule module{mission_index<TourMission>(),
                                    "tour",
                                    validate_tour,
                                    estimate_tour,
                                    solve_tour,
                                    tour_requirements,
                                    no_stated_laps,
                                    no_entry};
  return module;
}

ResourceEstimate estimate_tour(const Scenario& sc) {
  const std::vector<Stop> stops = stops_in_order(sc);
  // No less than the line start -> end, which the service has always counted.
  const TourMission& m = std::get<TourMission>(sc.mission);
  double longest = (m.end - m.start).norm();
  Vec2 at = m.start;
  for (const Stop& stop : stops) {
    if (!stop.loiter) continue;
    longest = std::max({longest, (stop.position - at).norm(),
                        reaching_lap_m(pick(sc.buoys, stop.buoys), stop.position)});
    at = stop.position;
  }
  return flight_estimate(sc, std::max(longest, (m.end - at).norm()));
}

namespace {

Vec2 tour_end(const Scenario& sc) { return std::get<TourMission>(sc.mission).end; }

// The closed lap flown from its point n on: the same slots in turn, so the same energy,
// bits and dynamics (q[N+1] = q[0] again).
void start_lap_at(Trajectory& lap, Schedule& schedule, int n) {
  const int slots = lap.num_slots();
  const auto turn = [&](std::vector<Vec2>& points) {
    points.pop_back();
    std::rotate(points.begin(), points.begin() + n, points.end());
    points.push_back(points.front());
  };
  turn(lap.q);
  turn(lap.v);
  std::rotate(lap.a.begin(), lap.a.begin() + n, lap.a.end());
  Eigen::MatrixXd tau(slots, schedule.tau.cols());
  for (int m = 0; m < slots; ++m) tau.row(m) = schedule.tau.row((m + n) % slots);
  schedule.tau = std::move(tau);
}

// The transit legs join a loiter's lap where it begins: there the aircraft must fly the
// lap's airspeed. A lap begun heading away from where the tour comes from and goes to turns
// a short leg into a reversal that (P) may not find (700 m from a lap heading 70 degrees
// off: Ipopt reported the leg infeasible). The lap is begun at its point heading most
// nearly along both.
void join_where_heading(Plan& lap, const Vec2& from, const Vec2& to) {
  Trajectory& t = lap.trajectory;
  const Vec2 along = from.normalized() + to.normalized();
  if (along.norm() < 1e-9 || t.num_slots() == 0) return;
  int best = 0;
  for (int n = 1; n < t.num_slots(); ++n)
    if (t.v[n].normalized().dot(along) > t.v[best].normalized().dot(along)) best = n;
  start_lap_at(t, lap.schedule, best);
}

// A tour flown leg by leg. Loiters come first at every loitered stop: their laps fix where
// and how fast the transit legs join them.
class TourFlight {
 public:
  TourFlight(const Scenario& sc, const IterationCallback& progress, std::size_t legs)
      : sc_(sc),
        mission_(std::get<TourMission>(sc.mission)),
        progress_(progress),
        legs_(legs),
        start_clock_(internal::Clock::now()),
        at_(mission_.start) {
    plan_.params = sc.params;
    plan_.summary.method = sc.solver.method;
    plan_.summary.termination = Termination::kConverged;
  }

  // The buoys of a stop that is not loitered are collected by the next transit leg.
  void collect_on_the_way(const Stop& stop) {
    for (int b : stop.buoys) on_the_way_.push_back(sc_.buoys[b]);
  }

  // The transit leg to the stop's loiter, then the loiter. False when the tour ends here:
  // cancelled, out of time, or no lap for the cluster (the plan then says so).
  bool visit(const Stop& stop, const Vec2& next) {
    if (progress_ && !progress_(IterationSummary::of_phase("tour", 0, IterationSummary::kUnknown,
                                                           elapsed_s()))) {
      plan_.summary.termination = Termination::kCancelled;
      return false;
    }
    const std::vector<Buoy> cluster = pick(sc_.buoys, stop.buoys);
    Plan lap = loiter_at(cluster, stop.position);  // the leg after the one to it
    if (stopped(lap.status)) return stop_with(lap);
    if (!lap.cyclical || lap.trajectory.a.empty()) {
      plan_.status = PlanStatus::kFailed;
      plan_.message =
          "no loiter lap for the cluster of buoy " + cluster.front().id + ": " + lap.message;
      no_lap_ = true;
      return false;
    }
    join_where_heading(lap, stop.position - at_, next - stop.position);
    Boundary closed;
    closed.closed = true;
    lap.evaluation = evaluate(per_lap(cluster, lap.cyclical->laps), sc_.wind, sc_.params, closed,
                              lap.trajectory, lap.schedule);
    const Plan to_loiter = transit_to(lap.trajectory.q.front(), lap.trajectory.v.front());
    if (stopped(to_loiter.status)) return stop_with(to_loiter);
    const int laps = lap.cyclical->laps;
    add_leg(Leg{"loiter", lap.trajectory, lap.schedule, lap.evaluation, per_lap(cluster, laps),
                laps, lap.cyclical->shape});
    at_ = lap.trajectory.q.front(), v_at_ = lap.trajectory.v.front();
    on_the_way_.clear();
    return true;
  }

  // From a loiter it arrives at its own airspeed, heading for the end. Left free, the end
  // velocity is tied to the start's (transit.h): it came home heading as it left the lap.
  void fly_home() {
    if (no_lap_ || plan_.summary.termination != Termination::kConverged) return;
    std::optional<Vec2> arrive;
    const Vec2 way = mission_.end - at_;
    if (v_at_ && way.norm() > 1e-6) arrive = v_at_->norm() * way.normalized();
    const Plan last = transit_to(mission_.end, arrive);
    if (stopped(last.status)) plan_.summary.termination = last.summary.termination;
  }

  // The plan: its legs joined into one flight, which the one evaluator judges whole.
  Plan finish() {
    join_legs(sc_.buoys, plan_.legs, plan_.trajectory, plan_.schedule);
    const Requirements need = tour_requirements(sc_, 1);
    // Not evaluable (a stopped leg's numbers are not finite): no figures, and it says why.
    const std::string unfit = check_shapes(plan_.trajectory, plan_.schedule, need.buoys.size());
    if (unfit.empty()) {
      plan_.evaluation = evaluate(need.buoys, sc_.wind, sc_.params, need.boundary, plan_.trajectory,
                                  plan_.schedule);
      plan_.energy_J = plan_.evaluation.energy_J;
    }
    plan_.summary.wall_s = elapsed_s();
    if (no_lap_) return std::move(plan_);
    plan_.status = status_of(plan_.summary.termination, plan_.evaluation.feasible);
    if (!unfit.empty())
      plan_.message = "the legs make no flight to evaluate: " + unfit;
    else if (!plan_.evaluation.feasible)
      plan_.message = describe_violation(sc_.buoys, plan_.evaluation);
    return std::move(plan_);
  }

 private:
  double elapsed_s() const { return seconds_since(start_clock_); }
  // The tour's time limit covers all its legs: each sub-solve gets what is left of it.
  double remaining_s() const { return std::max(1e-3, sc_.solver.time_limit_s - elapsed_s()); }

  // The cluster's lap: the one the mission gives for exactly these buoys, or solved.
  Plan loiter_at(const std::vector<Buoy>& cluster, const Vec2& center) const {
    if (std::optional<Plan> given = given_loiter(cluster)) return std::move(*given);
    Scenario loiter = loiter_scenario(sc_, cluster, center);
    loiter.solver.time_limit_s = remaining_s();
    return solve_cyclical(loiter, leg_progress(plan_.legs.size() + 2));
  }

  // The mission's known lap for the cluster, its schedule's columns in the cluster's order.
  std::optional<Plan> given_loiter(const std::vector<Buoy>& cluster) const {
    for (const KnownLoiter& known : mission_.loiters) {
      if (known.buoys.size() != cluster.size()) continue;
      std::vector<int> column;
      for (const Buoy& b : cluster) {
        const auto at = std::find(known.buoys.begin(), known.buoys.end(), b.id);
        if (at == known.buoys.end()) break;
        column.push_back(static_cast<int>(at - known.buoys.begin()));
      }
      if (column.size() != cluster.size()) continue;
      Plan lap;
      lap.status = PlanStatus::kOptimal;
      lap.trajectory = known.lap;
      lap.schedule.tau.resize(known.lap.num_slots(), static_cast<Eigen::Index>(cluster.size()));
      for (std::size_t k = 0; k < column.size(); ++k)
        lap.schedule.tau.col(k) = known.schedule.tau.col(column[k]);
      CyclicalResult result;
      result.laps = known.laps;
      result.shape = known.shape;
      lap.cyclical = result;
      return lap;
    }
    return std::nullopt;
  }

  // A transit leg from where the tour is to b, collecting the buoys on the way.
  Plan transit_to(const Vec2& b, std::optional<Vec2> v_b) {
    Plan leg = transit_leg(sc_, at_, b, v_at_, v_b, on_the_way_,
                           leg_progress(plan_.legs.size() + 1), remaining_s());
    add_leg(leg.legs.front());
    return leg;
  }

  // The progress of the leg that will be plan.legs[number - 1], named after it ("leg 2/5").
  // A leg's best energy, or the legs' so far, is not a tour's: no whole plan exists before
  // the last leg, so the tour's reports carry no best energy.
  IterationCallback leg_progress(std::size_t number) const {
    return part_of(progress_, "leg " + std::to_string(number) + "/" + std::to_string(legs_));
  }

  bool stop_with(const Plan& part) {
    plan_.summary.termination = part.summary.termination;
    return false;
  }

  void add_leg(Leg leg) {
    plan_.energy_J += leg.laps * leg.evaluation.energy_J;
    plan_.legs.push_back(std::move(leg));
  }

  const Scenario& sc_;
  const TourMission& mission_;
  const IterationCallback& progress_;
  const std::size_t legs_;  // that the tour flies, if every stop has its lap
  const internal::Clock::time_point start_clock_;
  Plan plan_;
  Vec2 at_;
  std::optional<Vec2> v_at_;
  std::vector<Buoy> on_the_way_;
  bool no_lap_ = false;
};

}  // namespace

namespace {

// For each buoy of a leg, its column in the flight's schedule (-1: none, the stand-in of a
// leg that collects nothing).
std::vector<int> columns_of(const std::vector<Buoy>& buoys, const std::vector<Buoy>& leg_buoys) {
  std::vector<int> columns;
  for (const Buoy& b : leg_buoys) {
    const auto same = [&](const Buoy& x) { return x.id == b.id; };
    const auto found = std::find_if(buoys.begin(), buoys.end(), same);
    columns.push_back(found == buoys.end() ? -1 : static_cast<int>(found - buoys.begin()));
  }
  return columns;
}

int flight_slots(const std::vector<Leg>& legs) {
  int slots = 0;
  for (const Leg& leg : legs) slots += leg.laps * leg.trajectory.num_slots();
  return slots;
}

}  // namespace

Scenario loiter_scenario(const Scenario& tour, const std::vector<Buoy>& cluster,
                         const Vec2& center) {
  Scenario loiter = tour;
  loiter.buoys = cluster;
  loiter.mission.emplace<CyclicalMission>().center = center;
  return loiter;
}

std::optional<KnownLoiter> known_loiter(const std::vector<Buoy>& cluster, const Plan& loiter) {
  if (!loiter.cyclical || loiter.trajectory.a.empty() ||
      !(loiter.status == PlanStatus::kOptimal || loiter.status == PlanStatus::kFeasible))
    return std::nullopt;
  KnownLoiter known;
  for (const Buoy& b : cluster) known.buoys.push_back(b.id);
  known.lap = loiter.trajectory;
  known.schedule = loiter.schedule;
  known.laps = loiter.cyclical->laps;
  known.shape = loiter.cyclical->shape;
  return known;
}

void join_legs(const std::vector<Buoy>& buoys, std::vector<Leg>& legs, Trajectory& flight,
               Schedule& schedule) {
  flight = Trajectory{};
  schedule.tau = Eigen::MatrixXd::Zero(flight_slots(legs), static_cast<Eigen::Index>(buoys.size()));
  double leg_start_s = 0;
  const Leg* last = nullptr;
  for (Leg& leg : legs) {
    leg.first_point = flight.num_slots();
    const Trajectory& t = leg.trajectory;
    const std::vector<int> columns = columns_of(buoys, leg.buoys);
    // A stopped solve's leg may lack its schedule: NaN then, which the evaluator refuses.
    const bool scheduled = leg.schedule.tau.rows() == t.num_slots() &&
                           leg.schedule.tau.cols() == static_cast<Eigen::Index>(columns.size());
    for (int m = 0; m < leg.laps * t.num_slots(); ++m) {
      const int n = m % t.num_slots(), row = flight.num_slots();
      flight.t.push_back(leg_start_s + m * t.slot_s);
      flight.q.push_back(t.q[n]), flight.v.push_back(t.v[n]), flight.a.push_back(t.a[n]);
      for (std::size_t k = 0; k < columns.size(); ++k)
        if (columns[k] >= 0)
          schedule.tau(row, columns[k]) = scheduled ? leg.schedule.tau(n, k) : NAN;
    }
    leg_start_s += leg.laps * t.duration_s();
    if (t.num_slots() > 0) last = &leg;
  }
  if (!last) return;
  flight.t.push_back(leg_start_s);
  flight.q.push_back(last->trajectory.q.back()), flight.v.push_back(last->trajectory.v.back());
}

Plan solve_tour(const Scenario& sc, const IterationCallback& progress) {
  if (BadFields errors = validate_tour(sc); !errors.empty()) throw InvalidScenario(errors);
  const std::vector<Stop> stops = stops_in_order(sc);
  TourFlight tour(sc, progress, legs_of(stops));
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const Stop& stop = stops[i];
    const Vec2 next = i + 1 < stops.size() ? stops[i + 1].position : tour_end(sc);
    if (!stop.loiter) {
      tour.collect_on_the_way(stop);
    } else if (!tour.visit(stop, next)) {
      break;
    }
  }
  tour.fly_home();
  return tour.finish();
}

}  // namespace buoyplan
