#include "solver/fleet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "solver/evaluate.h"
#include "solver/patterns.h"
#include "solver/progress.h"
#include "solver/refine.h"
#include "solver/risk.h"
#include "solver/solve.h"
#include "solver/tour.h"

namespace buoyplan {
namespace {

using internal::seconds_since;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMovesPerRound = 4;  // moves priced by exact tours in one round of the search
constexpr int kMaxRounds = 8;      // rounds of exact pricing after the first candidates
constexpr int kKMeansSteps = 100;
// A move whose estimate is this much worse is still priced: the estimate prices flight
// time at the range speed and knows the loiters, not how a transit collects on the way.
constexpr double kEstimateSlack = 0.03;
// An estimate's visiting order tries every order up to this many stops (the tours' own
// up to 8: 40 320 orders, 4 ms, for each of thousands of estimates).
constexpr int kExactEstimateOrderUpTo = 5;

const FleetMission& fleet_of(const Scenario& sc) { return std::get<FleetMission>(sc.mission); }

BadFields aircraft_problems(const FleetAircraft& uav, const FieldPath& at) {
  BadFields errors;
  const auto field = [&](std::vector<std::string> rest) {
    FieldPath path = at;
    path.insert(path.end(), rest.begin(), rest.end());
    return path;
  };
  if (uav.id.empty()) errors.push_back({field({"id"}), "must be a non-empty string"});
  if (!is_position(uav.start)) errors.push_back({field({"start"}), kPositionRule});
  if (!is_position(uav.end)) errors.push_back({field({"end"}), kPositionRule});
  if (!uav.params.battery_J)
    errors.push_back({field({"battery_J"}), "is required: a fleet shares its buoys by battery"});
  else if (!(std::isfinite(*uav.params.battery_J) && *uav.params.battery_J > 0))
    errors.push_back({field({"battery_J"}), "must be a positive number (J)"});
  for (BadField& e : uav.params.problems()) {
    FieldPath path = field({"params"});
    path.insert(path.end(), e.field.begin(), e.field.end());
    errors.push_back({path, e.message});
  }
  return errors;
}

}  // namespace

const char* to_string(FleetObjective objective) {
  return objective == FleetObjective::kMakespan ? "makespan" : "energy";
}

bool FleetPart::within_battery() const {
  return !plan || plan->energy_J <= battery_J;
}

BadFields validate_fleet(const Scenario& sc) {
  BadFields errors = validate_common(sc);
  const FleetMission& m = fleet_of(sc);
  if (m.uavs.empty()) errors.push_back({{"mission", "uavs"}, "must name at least one aircraft"});
  std::set<std::string> ids;
  for (std::size_t i = 0; i < m.uavs.size(); ++i) {
    const FieldPath at = {"mission", "uavs", std::to_string(i)};
    BadFields own = aircraft_problems(m.uavs[i], at);
    errors.insert(errors.end(), own.begin(), own.end());
    if (!m.uavs[i].id.empty() && !ids.insert(m.uavs[i].id).second)
      errors.push_back({{"mission", "uavs", std::to_string(i), "id"}, "must be unique"});
  }
  if (!(std::isfinite(m.loiter_bits) && m.loiter_bits > 0))
    errors.push_back({{"mission", "loiter_bits"}, "must be a positive number"});
  if (!(std::isfinite(m.cluster_radius_m) && m.cluster_radius_m >= 0))
    errors.push_back({{"mission", "cluster_radius_m"}, "must be a number >= 0"});
  if (sc.wind_uncertainty)
    errors.push_back({{"wind", "uncertainty"},
                      "is not planned for fleets yet: plan each aircraft's tour with it"});
  if (sc.solver.risk.max_probability)
    errors.push_back({{"solver", "risk", "max_probability"},
                      "is not planned for fleets yet: plan each aircraft's tour with it"});
  return errors;
}

Scenario aircraft_tour(const Scenario& fleet, std::size_t uav, const std::vector<Buoy>& buoys) {
  const FleetMission& m = fleet_of(fleet);
  const FleetAircraft& aircraft = m.uavs.at(uav);
  Scenario tour;
  tour.buoys = buoys;
  tour.wind = fleet.wind;
  // Without the battery: it changes nothing the tour solves (the fleet holds it, per part),
  // and a tour of the same aircraft and buoys is then the same text, the same child job's
  // cached plan, whichever fleet asks for it.
  tour.params = aircraft.params;
  tour.params.battery_J.reset();
  tour.solver = fleet.solver;
  TourMission& t = tour.mission.emplace<TourMission>();
  t.start = aircraft.start;
  t.end = aircraft.end;
  t.loiter_bits = m.loiter_bits;
  t.cluster_radius_m = m.cluster_radius_m;
  return tour;
}

ResourceEstimate estimate_fleet(const Scenario& sc) {
  ResourceEstimate most;
  const FleetMission& m = fleet_of(sc);
  for (std::size_t i = 0; i < m.uavs.size(); ++i) {
    const ResourceEstimate e = estimate_tour(aircraft_tour(sc, i, sc.buoys));
    if (i == 0 || e.slots > most.slots) most = e;
  }
  return most;
}

TourSolver sequential_tours(const IterationCallback& progress) {
  return [progress](const std::vector<Scenario>& tours) {
    std::vector<Plan> plans;
    for (std::size_t i = 0; i < tours.size(); ++i)
      plans.push_back(solve(tours[i], part_of(progress, "tour " + std::to_string(i + 1) + "/" +
                                                            std::to_string(tours.size()))));
    return plans;
  };
}

Evaluation evaluate_fleet(const Scenario& sc, std::vector<FleetPart>& parts) {
  std::vector<Evaluation> own;  // each part's, its bits in the scenario's columns
  double makespan = 0;
  for (FleetPart& part : parts) {
    if (!part.plan) continue;
    Plan judged = *part.plan;
    const std::string unfit = check_shapes(judged.trajectory, judged.schedule,
                                           requirements(part.tour, 1).buoys.size());
    Evaluation e;
    if (unfit.empty()) {
      e = evaluate_mission(part.tour, flown_plan(judged)).total;
    } else {  // a stopped tour's: nothing flies; its buoys count as not collected
      e.energy_J = kNaN;
      e.collected_bits.assign(part.tour.buoys.size(), 0.0);
    }
    judged.evaluation = e;
    judged.energy_J = e.energy_J;
    part.plan = std::make_shared<const Plan>(std::move(judged));
    Evaluation mapped = e;
    mapped.collected_bits.assign(sc.buoys.size(), 0.0);
    for (std::size_t j = 0; j < part.tour.buoys.size(); ++j)
      for (std::size_t k = 0; k < sc.buoys.size(); ++k)
        if (sc.buoys[k].id == part.tour.buoys[j].id) mapped.collected_bits[k] = e.collected_bits[j];
    own.push_back(std::move(mapped));
    makespan = std::max(makespan, e.duration_s);
  }
  std::vector<FlownPart> flown;
  for (const Evaluation& e : own) flown.push_back({e, 1});
  Evaluation total = sum_of_parts(sc.buoys, flown);
  total.duration_s = makespan;
  for (const Evaluation& e : own) total.feasible = total.feasible && e.feasible;
  for (const FleetPart& part : parts) total.feasible = total.feasible && part.within_battery();
  return total;
}

namespace {

// A group of buoys the search moves as one: a cluster of the tours (clusters_of), so that
// a loiter is never split between aircraft.
struct Group {
  std::vector<int> buoys;  // indices into the scenario's buoys
  Vec2 position = Vec2::Zero();
  double data_bits = 0;
};

// Which aircraft serves each group (-1: none yet).
using Assignment = std::vector<int>;
// The buoys (indices, ascending) each aircraft collects: what is priced.
using Tours = std::vector<std::vector<int>>;
// An assignment's estimated objective and its batteries' estimated overrun (J).
using Estimate = std::pair<double, double>;

// The airspeed the tours' visiting order is reckoned at, and its power: the range speed.
struct Cruise {
  double airspeed = 0;
  double power_W = 0;
};

// The least energy any flight of T seconds needs, and the most bits it collects: no flight
// uses less than the least level-flight power, less what it can take from slowing down, or
// collects faster than straight above a buoy (the bounds behind an infeasible fleet).
struct Bounds {
  double least_power_W = 0;
  double kinetic_store_J = 0;  // m (v_max^2 - V*^2) / 2: the most a flight can give back
  double best_rate = 0;        // bit/s right above a buoy
};

Bounds bounds_of(const Parameters& p, const Vec2& wind) {
  const double v_min = min_airspeed(p, wind);
  return {min_level_flight_power(p, v_min, p.v_max),
          0.5 * p.mass_kg * (p.v_max * p.v_max - v_min * v_min), rate_at_squared_distance(p, 0.0)};
}

// Exact tours solved so far, by aircraft and buoys: the search never solves one twice.
using TourKey = std::pair<std::size_t, std::vector<int>>;

class FleetSearch {
 public:
  FleetSearch(const Scenario& sc, const TourSolver& tours, const IterationCallback& progress)
      : sc_(sc), m_(fleet_of(sc)), tours_(tours), progress_(progress),
        start_(internal::Clock::now()) {
    for (const std::vector<int>& cluster : clusters_of(sc.buoys, m_.cluster_radius_m)) {
      Group g;
      g.buoys = cluster;
      for (int k : cluster) g.position += sc.buoys[k].position, g.data_bits += sc.buoys[k].data_bits;
      g.position /= static_cast<double>(cluster.size());
      groups_.push_back(g);
    }
    for (const FleetAircraft& uav : m_.uavs) {
      const double v = range_airspeed(uav.params, sc.wind);
      cruise_.push_back({v, level_flight_power(uav.params, v)});
      bounds_.push_back(bounds_of(uav.params, sc.wind));
    }
    plan_.params = sc.params;
    plan_.summary.method = sc.solver.method;
  }

  // The bound that proves no assignment fits the batteries, and the buoy it is about (a
  // reach bound's), if one does.
  struct Proof {
    InfeasibilityBound bound;
    std::string buoy;
  };
  std::optional<Proof> proof() const {
    // A buoy out of every aircraft's reach: its least energy there and back exceeds each
    // battery.
    for (const Buoy& b : sc_.buoys) {
      std::optional<InfeasibilityBound> nearest;
      for (std::size_t i = 0; i < m_.uavs.size(); ++i) {
        const FleetAircraft& uav = m_.uavs[i];
        const double fastest = uav.params.v_max + sc_.wind.norm();
        const double t = ((b.position - uav.start).norm() + (uav.end - b.position).norm()) / fastest;
        const double least = bounds_[i].least_power_W * t - bounds_[i].kinetic_store_J;
        const double battery = *uav.params.battery_J;
        if (least <= battery) {
          nearest.reset();
          break;
        }
        if (!nearest || least - battery < nearest->needed - nearest->limit)
          nearest = InfeasibilityBound{"battery_reach", "J", least, battery};
      }
      if (nearest) return Proof{*nearest, b.id};
    }
    // The data against what the batteries can buy at the best bits per joule.
    double data = 0, most = 0;
    for (const Buoy& b : sc_.buoys) data += b.data_bits;
    for (std::size_t i = 0; i < m_.uavs.size(); ++i)
      most += bounds_[i].best_rate * (*m_.uavs[i].params.battery_J + bounds_[i].kinetic_store_J) /
              bounds_[i].least_power_W;
    if (data > most) return Proof{{"battery_data", "bit", data, most}, ""};
    return std::nullopt;
  }

  Plan run() {
    if (const std::optional<Proof> proven = proof()) return infeasible(*proven);
    solve_loiters();
    const Tours baseline = baseline_tours();
    const Assignment seeded = improve_estimated(greedy_assignment());
    price({seeded}, {baseline});
    if (priced_.count(baseline)) baseline_ = priced_.at(baseline);
    for (int round = 0; round < kMaxRounds && !stopped_; ++round) {
      const std::optional<Assignment> from = best_assignment();
      if (!from) break;
      const std::vector<Assignment> moves = promising_moves(*from);
      if (moves.empty()) break;
      const Priced before = priced_.at(tours_of(*from));
      price(moves, {});
      if (!better(priced_.at(tours_of(*best_assignment())), before)) break;
    }
    return finish();
  }

 private:
  // An assignment's exact figures: every tour solved, each aircraft's plan.
  struct Priced {
    bool fits = false;  // every tour feasible and within its battery
    double energy_J = kNaN, makespan_s = kNaN;
    double overrun_J = kInf;  // the batteries' shortfall, summed: the best partial is least
  };

  double objective(const Priced& p) const {
    return m_.objective == FleetObjective::kMakespan ? p.makespan_s : p.energy_J;
  }
  bool better(const Priced& a, const Priced& b) const {
    if (a.fits != b.fits) return a.fits;
    if (!a.fits) return a.overrun_J < b.overrun_J;
    const double x = objective(a), y = objective(b);
    if (x < y * (1 - 1e-9)) return true;
    if (y < x * (1 - 1e-9)) return false;
    return a.energy_J < b.energy_J * (1 - 1e-9);
  }

  // --- estimates: flight time at the range speed, loiters as learned from exact tours ---

  // The estimated energy and duration of aircraft i collecting `groups`.
  std::pair<double, double> estimate(std::size_t i, const std::vector<int>& groups) const {
    if (groups.empty()) return {0, 0};
    const auto key = std::make_pair(i, groups);
    if (const auto it = estimates_.find(key); it != estimates_.end()) return it->second;
    const FleetAircraft& uav = m_.uavs[i];
    std::vector<Vec2> stops;
    for (int g : groups) stops.push_back(groups_[g].position);
    const std::vector<int> order =
        visiting_order(uav.start, uav.end, stops, sc_.wind, uav.params, kExactEstimateOrderUpTo);
    double t = 0, energy = 0;
    Vec2 at = uav.start;
    for (int s : order) t += flight_time(at, stops[s], sc_.wind, cruise_[i].airspeed), at = stops[s];
    t += flight_time(at, uav.end, sc_.wind, cruise_[i].airspeed);
    energy = t * cruise_[i].power_W;
    for (int g : groups) {
      if (groups_[g].data_bits < m_.loiter_bits) continue;
      const auto [loiter_J, loiter_s] = loiter_estimate(i, g);
      energy += loiter_J, t += loiter_s;
    }
    return estimates_[key] = {energy, t};
  }

  // A loiter's energy and time: as an exact tour of this airframe flew it, else the data
  // collected at the rate a slant range of twice the altitude gives, at the least power.
  std::pair<double, double> loiter_estimate(std::size_t i, int g) const {
    if (const auto it = loiters_.find({airframe(i), g}); it != loiters_.end()) return it->second;
    const Parameters& p = m_.uavs[i].params;
    double t = 0;
    for (int k : groups_[g].buoys)
      t += sc_.buoys[k].data_bits / rate_at_squared_distance(p, 3 * p.altitude_m * p.altitude_m);
    return {t * bounds_[i].least_power_W, t};
  }

  // Aircraft of one airframe fly a loiter alike: the first of the fleet with its params.
  std::size_t airframe(std::size_t i) const {
    for (std::size_t j = 0; j < i; ++j)
      if (same_airframe(m_.uavs[j].params, m_.uavs[i].params)) return j;
    return i;
  }
  static bool same_airframe(const Parameters& a, const Parameters& b) {
    for (const ParameterField& f : parameter_fields())
      if (a.*(f.member) != b.*(f.member)) return false;
    return true;
  }

  std::vector<std::vector<int>> groups_of(const Assignment& a) const {
    std::vector<std::vector<int>> by(m_.uavs.size());
    for (std::size_t g = 0; g < a.size(); ++g)
      if (a[g] >= 0) by[a[g]].push_back(static_cast<int>(g));
    return by;
  }

  // The estimated objective of an assignment, with its batteries' estimated overrun. Where
  // an aircraft's exact tour is known, it counts, and the estimate only prices the change.
  Estimate estimated(const Assignment& a) const {
    double energy = 0, makespan = 0, overrun = 0;
    const auto by = groups_of(a);
    for (std::size_t i = 0; i < by.size(); ++i) {
      auto [e, t] = estimate(i, by[i]);
      if (const auto it = calibration_.find(i); it != calibration_.end())
        e *= it->second.first, t *= it->second.second;
      energy += e, makespan = std::max(makespan, t);
      overrun += std::max(0.0, e - *m_.uavs[i].params.battery_J);
    }
    return {m_.objective == FleetObjective::kMakespan ? makespan : energy, overrun};
  }
  // Estimate a is better than b, or within `slack` of it (a share of b's objective): less
  // battery overrun first, then the objective.
  static bool ahead(const Estimate& a, const Estimate& b, double slack = -1e-9) {
    const auto [x, xo] = a;
    const auto [y, yo] = b;
    if (xo > 1e-9 || yo > 1e-9) return xo < yo;
    return x < y * (1 + slack);
  }

  // Every assignment one move away: a group to another aircraft, or two groups swapped.
  std::vector<Assignment> neighbours(const Assignment& a) const {
    std::vector<Assignment> out;
    const int uavs = static_cast<int>(m_.uavs.size());
    for (std::size_t g = 0; g < a.size(); ++g)
      for (int j = 0; j < uavs; ++j)
        if (j != a[g]) {
          Assignment b = a;
          b[g] = j;
          out.push_back(b);
        }
    for (std::size_t g = 0; g < a.size(); ++g)
      for (std::size_t h = g + 1; h < a.size(); ++h)
        if (a[g] != a[h]) {
          Assignment b = a;
          std::swap(b[g], b[h]);
          out.push_back(b);
        }
    return out;
  }

  // --- candidates ---

  // The baseline: buoys clustered by position into as many groups as aircraft (k-means from
  // the farthest points), each group to the nearest launch point, one group an aircraft.
  Tours baseline_tours() const {
    const int n = static_cast<int>(sc_.buoys.size());
    const int k = std::min<int>(n, static_cast<int>(m_.uavs.size()));
    std::vector<Vec2> centres = {sc_.buoys[0].position};
    while (static_cast<int>(centres.size()) < k) {
      int far = 0;
      double farthest = -1;
      for (int b = 0; b < n; ++b) {
        double d = kInf;
        for (const Vec2& c : centres) d = std::min(d, (sc_.buoys[b].position - c).norm());
        if (d > farthest) farthest = d, far = b;
      }
      centres.push_back(sc_.buoys[far].position);
    }
    std::vector<int> label(n, 0);
    for (int step = 0; step < kKMeansSteps; ++step) {
      bool moved = false;
      for (int b = 0; b < n; ++b) {
        int best = 0;
        for (int c = 1; c < k; ++c)
          if ((sc_.buoys[b].position - centres[c]).norm() <
              (sc_.buoys[b].position - centres[best]).norm())
            best = c;
        moved = moved || best != label[b];
        label[b] = best;
      }
      for (int c = 0; c < k; ++c) {
        Vec2 sum = Vec2::Zero();
        int count = 0;
        for (int b = 0; b < n; ++b)
          if (label[b] == c) sum += sc_.buoys[b].position, ++count;
        if (count > 0) centres[c] = sum / count;
      }
      if (!moved && step > 0) break;
    }
    // Nearest launch point: the closest (group, aircraft) pair first, each used once.
    std::vector<int> aircraft_of(k, -1);
    std::vector<bool> taken(m_.uavs.size(), false);
    for (int assigned = 0; assigned < k; ++assigned) {
      double nearest = kInf;
      int bc = -1, bu = -1;
      for (int c = 0; c < k; ++c)
        for (std::size_t u = 0; u < m_.uavs.size(); ++u)
          if (aircraft_of[c] < 0 && !taken[u] && (centres[c] - m_.uavs[u].start).norm() < nearest)
            nearest = (centres[c] - m_.uavs[u].start).norm(), bc = c, bu = static_cast<int>(u);
      aircraft_of[bc] = bu, taken[bu] = true;
    }
    Tours tours(m_.uavs.size());
    for (int b = 0; b < n; ++b) tours[aircraft_of[label[b]]].push_back(b);
    return tours;
  }

  // Groups by decreasing data, each to the aircraft whose estimated cost it raises least
  // (flight time in the wind, within the estimated batteries where it can).
  Assignment greedy_assignment() const {
    std::vector<int> order(groups_.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return groups_[a].data_bits > groups_[b].data_bits; });
    Assignment a(groups_.size(), -1);
    for (int g : order) {
      Assignment best;
      Estimate best_estimate;
      for (std::size_t u = 0; u < m_.uavs.size(); ++u) {
        Assignment b = a;
        b[g] = static_cast<int>(u);
        const Estimate e = estimated(b);
        if (best.empty() || ahead(e, best_estimate)) best = b, best_estimate = e;
      }
      a = best;
    }
    return a;
  }

  // Moves and swaps while the estimate improves.
  Assignment improve_estimated(Assignment a) const {
    Estimate here = estimated(a);
    for (bool improved = true; improved;) {
      improved = false;
      for (const Assignment& b : neighbours(a))
        if (const Estimate e = estimated(b); ahead(e, here)) {
          a = b, here = e;
          improved = true;
        }
    }
    return a;
  }

  // The most promising unpriced neighbours of an assignment: those the estimate says are
  // better, best first. A move the estimate calls worse is not priced: the tours it asks
  // for are the hard ones (an aircraft sent 4 km off its way for 200 Mbit: a 60 s solve).
  std::vector<Assignment> promising_moves(const Assignment& from) const {
    const Estimate here = estimated(from);
    std::vector<std::pair<Estimate, Assignment>> ranked;
    for (const Assignment& b : neighbours(from))
      if (const Estimate e = estimated(b); !priced_.count(tours_of(b)) && ahead(e, here, kEstimateSlack))
        ranked.emplace_back(e, b);
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& x, const auto& y) { return ahead(x.first, y.first); });
    std::vector<Assignment> moves;
    for (std::size_t i = 0; i < ranked.size() && i < kMovesPerRound; ++i)
      moves.push_back(ranked[i].second);
    return moves;
  }

  // The best priced assignment of groups: where the search goes on from.
  std::optional<Assignment> best_assignment() const {
    std::optional<Assignment> best;
    for (const Assignment& a : assignments_)
      if (priced_.count(tours_of(a)) &&
          (!best || better(priced_.at(tours_of(a)), priced_.at(tours_of(*best)))))
        best = a;
    return best;
  }

  // The best priced tours of all, the baseline's included: the plan.
  std::optional<Tours> best_tours() const {
    std::optional<Tours> best;
    for (const auto& [t, p] : priced_)
      if (!best || better(p, priced_.at(*best))) best = t;
    return best;
  }

  // --- exact pricing ---

  // Every cluster's loiter, once per airframe, in one call: each tour that loiters at the
  // cluster is given the lap (a loiter is most of a tour's solve, and the same in each).
  void solve_loiters() {
    std::vector<std::pair<std::size_t, int>> wanted;
    std::vector<Scenario> scenarios;
    for (std::size_t i = 0; i < m_.uavs.size(); ++i) {
      if (airframe(i) != i) continue;
      for (std::size_t g = 0; g < groups_.size(); ++g) {
        if (groups_[g].data_bits < m_.loiter_bits) continue;
        const std::vector<Buoy> cluster = pick(sc_.buoys, groups_[g].buoys);
        wanted.push_back({i, static_cast<int>(g)});
        scenarios.push_back(
            loiter_scenario(aircraft_tour(sc_, i, cluster), cluster, groups_[g].position));
      }
    }
    if (scenarios.empty() || !report()) return;
    const std::vector<Plan> plans = tours_(scenarios);
    for (std::size_t t = 0; t < wanted.size() && t < plans.size(); ++t) {
      if (plans[t].status == PlanStatus::kCancelled) stopped_ = Termination::kCancelled;
      const std::vector<Buoy> cluster = pick(sc_.buoys, groups_[wanted[t].second].buoys);
      if (std::optional<KnownLoiter> known = known_loiter(cluster, plans[t])) {
        known_[wanted[t]] = std::move(*known);
        const Evaluation& whole = plans[t].cyclical->mission;
        loiters_[wanted[t]] = {whole.energy_J, whole.duration_s};
      }
    }
    loiters_solved_ = static_cast<int>(plans.size());
  }

  // Aircraft i's tour of these buoys, given the laps of every whole cluster in it.
  Scenario tour_of(std::size_t i, const std::vector<int>& buoys) const {
    Scenario tour = aircraft_tour(sc_, i, pick(sc_.buoys, buoys));
    TourMission& m = std::get<TourMission>(tour.mission);
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const auto known = known_.find({airframe(i), static_cast<int>(g)});
      const bool whole = std::all_of(groups_[g].buoys.begin(), groups_[g].buoys.end(), [&](int b) {
        return std::binary_search(buoys.begin(), buoys.end(), b);
      });
      if (known != known_.end() && whole) m.loiters.push_back(known->second);
    }
    return tour;
  }

  std::vector<int> buoys_of(const std::vector<int>& groups) const {
    std::vector<int> buoys;
    for (int g : groups) buoys.insert(buoys.end(), groups_[g].buoys.begin(), groups_[g].buoys.end());
    std::sort(buoys.begin(), buoys.end());
    return buoys;
  }

  Tours tours_of(const Assignment& a) const {
    Tours out;
    for (const std::vector<int>& groups : groups_of(a)) out.push_back(buoys_of(groups));
    return out;
  }

  // Solves every tour of the candidates that is not solved yet, in one call, and prices
  // each candidate: assignments of groups, and tours of buoys (the baseline's, which may
  // split a group).
  void price(const std::vector<Assignment>& assignments, std::vector<Tours> candidates) {
    for (const Assignment& a : assignments) {
      assignments_.insert(a);
      candidates.push_back(tours_of(a));
    }
    std::vector<TourKey> wanted;
    std::vector<Scenario> scenarios;
    for (const Tours& tours : candidates) {
      for (std::size_t i = 0; i < tours.size(); ++i) {
        const TourKey key{i, tours[i]};
        if (tours[i].empty() || solved_.count(key) ||
            std::find(wanted.begin(), wanted.end(), key) != wanted.end())
          continue;
        wanted.push_back(key);
        scenarios.push_back(tour_of(i, tours[i]));
      }
    }
    if (!scenarios.empty() && !report()) return;
    std::vector<Plan> plans = scenarios.empty() ? std::vector<Plan>{} : tours_(scenarios);
    for (std::size_t t = 0; t < wanted.size() && t < plans.size(); ++t) {
      if (plans[t].status == PlanStatus::kCancelled) stopped_ = Termination::kCancelled;
      solved_.emplace(wanted[t], std::make_shared<const Plan>(std::move(plans[t])));
    }
    plan_.summary.iterations = static_cast<int>(solved_.size());
    for (const Tours& tours : candidates)
      if (!stopped_ && !priced_.count(tours)) priced_[tours] = exact(tours);
    calibrate();
    report();
  }

  // Each aircraft's exact tour of the best assignment against its estimate: the factors the
  // estimates of its moves are scaled by.
  void calibrate() {
    const std::optional<Assignment> best = best_assignment();
    if (!best) return;
    const auto by = groups_of(*best);
    for (std::size_t i = 0; i < by.size(); ++i) {
      const auto found = solved_.find({i, buoys_of(by[i])});
      if (by[i].empty() || found == solved_.end()) continue;
      const auto [e, t] = estimate(i, by[i]);
      const Evaluation& x = found->second->evaluation;
      if (x.feasible && e > 0 && t > 0) calibration_[i] = {x.energy_J / e, x.duration_s / t};
    }
  }

  std::vector<FleetPart> parts_of(const Tours& tours) const {
    std::vector<FleetPart> parts;
    for (std::size_t i = 0; i < tours.size(); ++i) {
      FleetPart part;
      part.uav = m_.uavs[i].id;
      part.battery_J = *m_.uavs[i].params.battery_J;
      part.tour = tour_of(i, tours[i]);
      if (!tours[i].empty()) part.plan = solved_.at({i, tours[i]});
      part.buoys = visiting_order_of(part);
      parts.push_back(std::move(part));
    }
    return parts;
  }

  // The part's buoys as its tour collects them, leg by leg (its own ids, in order, when
  // the tour has no legs).
  static std::vector<std::string> visiting_order_of(const FleetPart& part) {
    std::vector<std::string> ids;
    const auto own = [&](const std::string& id) {
      for (const Buoy& b : part.tour.buoys)
        if (b.id == id) return true;
      return false;
    };
    if (part.plan)
      for (const Leg& leg : part.plan->legs)
        for (const Buoy& b : leg.buoys)
          if (own(b.id) && std::find(ids.begin(), ids.end(), b.id) == ids.end()) ids.push_back(b.id);
    for (const Buoy& b : part.tour.buoys)
      if (std::find(ids.begin(), ids.end(), b.id) == ids.end()) ids.push_back(b.id);
    return ids;
  }

  Priced exact(const Tours& tours) const {
    std::vector<FleetPart> parts = parts_of(tours);
    const Evaluation e = evaluate_fleet(sc_, parts);
    Priced p;
    p.energy_J = e.energy_J;
    p.makespan_s = e.duration_s;
    p.overrun_J = 0;
    for (const FleetPart& part : parts) {
      if (!part.plan) continue;
      const double used = part.plan->evaluation.feasible ? part.plan->energy_J : kInf;
      p.overrun_J += std::max(0.0, used - part.battery_J);
    }
    p.fits = e.feasible;
    return p;
  }

  // The fleet's progress: tours solved, and the best fleet energy that fits.
  bool report() {
    if (!progress_) return true;
    double best = IterationSummary::kUnknown;
    if (const auto t = best_tours(); t && priced_.at(*t).fits) best = priced_.at(*t).energy_J;
    const bool go_on = progress_(IterationSummary::of_phase(
        "fleet", static_cast<int>(solved_.size()), best, seconds_since(start_)));
    if (!go_on) stopped_ = Termination::kCancelled;
    return go_on;
  }

  // --- the plan ---

  Plan infeasible(const Proof& proven) {
    const InfeasibilityBound& bound = proven.bound;
    plan_.status = PlanStatus::kInfeasible;
    plan_.infeasibility = bound;
    plan_.summary.termination = Termination::kInfeasible;
    if (bound.bound == "battery_reach")
      plan_.message = "buoy " + proven.buoy + " is out of every aircraft's reach: the least energy to fly there and back is " +
                      std::to_string(bound.needed) + " J, above its battery of " +
                      std::to_string(bound.limit) + " J";
    else
      plan_.message = "the batteries cannot collect the data: " + std::to_string(bound.needed) +
                      " bit, and at most " + std::to_string(bound.limit) +
                      " bit at the best bits per joule any flight reaches";
    FleetResult r;
    r.objective = m_.objective;
    for (std::size_t i = 0; i < m_.uavs.size(); ++i) {
      FleetPart part;
      part.uav = m_.uavs[i].id;
      part.battery_J = *m_.uavs[i].params.battery_J;
      part.tour = aircraft_tour(sc_, i, {});
      r.aircraft.push_back(std::move(part));
    }
    plan_.evaluation = evaluate_fleet(sc_, r.aircraft);
    plan_.energy_J = plan_.evaluation.energy_J;
    plan_.fleet = std::move(r);
    plan_.summary.wall_s = seconds_since(start_);
    return std::move(plan_);
  }

  Plan finish() {
    FleetResult r;
    r.objective = m_.objective;
    r.assignments_priced = static_cast<int>(priced_.size());
    r.tours_solved = static_cast<int>(solved_.size());
    r.baseline_energy_J = baseline_.energy_J;
    r.baseline_makespan_s = baseline_.makespan_s;
    r.baseline_fits = baseline_.fits;
    r.loiters_solved = loiters_solved_;
    if (const std::optional<Tours> best = best_tours()) r.aircraft = parts_of(*best);
    plan_.evaluation = evaluate_fleet(sc_, r.aircraft);
    plan_.energy_J = plan_.evaluation.energy_J;
    r.makespan_s = plan_.evaluation.duration_s;
    plan_.summary.termination = stopped_.value_or(Termination::kConverged);
    plan_.status = status_of(plan_.summary.termination, plan_.evaluation.feasible);
    if (stopped_)
      plan_.message = "cancelled; the best assignment so far";
    else if (!plan_.evaluation.feasible)
      plan_.message = shortfall(r.aircraft);
    plan_.fleet = std::move(r);
    plan_.summary.wall_s = seconds_since(start_);
    return std::move(plan_);
  }

  // Why the best partial assignment does not fit: each aircraft over its battery or failed.
  std::string shortfall(const std::vector<FleetPart>& parts) const {
    std::string why = "failed (not proven infeasible): no assignment found fits every battery";
    for (const FleetPart& part : parts) {
      if (!part.plan) continue;
      if (!part.plan->evaluation.feasible)
        why += "; " + part.uav + "'s tour: " + part.plan->message;
      else if (!part.within_battery())
        why += "; " + part.uav + " needs " + std::to_string(part.plan->energy_J) + " J of its " +
               std::to_string(part.battery_J) + " J";
    }
    return why;
  }

  const Scenario& sc_;
  const FleetMission& m_;
  const TourSolver& tours_;
  const IterationCallback& progress_;
  const internal::Clock::time_point start_;
  std::vector<Group> groups_;
  std::vector<Cruise> cruise_;
  std::vector<Bounds> bounds_;
  std::map<TourKey, std::shared_ptr<const Plan>> solved_;
  std::map<Tours, Priced> priced_;
  std::set<Assignment> assignments_;  // priced assignments of groups
  mutable std::map<std::pair<std::size_t, std::vector<int>>, std::pair<double, double>> estimates_;
  std::map<std::pair<std::size_t, int>, std::pair<double, double>> loiters_;  // (airframe, group)
  std::map<std::pair<std::size_t, int>, KnownLoiter> known_;                 // its lap
  int loiters_solved_ = 0;
  std::map<std::size_t, std::pair<double, double>> calibration_;  // energy, time factors
  Priced baseline_;
  std::optional<Termination> stopped_;
  Plan plan_;
};

Requirements fleet_requirements(const Scenario& sc, int) {
  // A fleet plan has no one flight: each part is checked against its own tour scenario
  // (evaluate_fleet). The requirements of the whole are its buoys, with no boundary.
  return {sc.buoys, Boundary{}};
}

}  // namespace

Plan solve_fleet(const Scenario& sc, const TourSolver& tours, const IterationCallback& progress) {
  if (BadFields errors = validate_fleet(sc); !errors.empty()) throw InvalidScenario(errors);
  FleetSearch search(sc, tours, progress);
  return search.run();
}

namespace {
Plan solve_fleet_here(const Scenario& sc, const IterationCallback& progress) {
  return solve_fleet(sc, sequential_tours(progress), progress);
}
}  // namespace

const MissionModule& fleet_module() {
  static const MissionModule module{mission_index<FleetMission>(),
                                    "fleet",
                                    validate_fleet,
                                    estimate_fleet,
                                    solve_fleet_here,
                                    fleet_requirements,
                                    no_stated_laps,
                                    no_entry};
  return module;
}

}  // namespace buoyplan
