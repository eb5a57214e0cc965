#include "solver/cyclical.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "solver/evaluate.h"
#include "solver/patterns.h"
#include "solver/refine.h"
#include "solver/transit.h"

namespace buoyplan {
namespace {

using internal::seconds_since;

constexpr double kMaxBitsPerLap = 1e9;
constexpr double kMinBitsPerLap = 1e8;
constexpr int kMaxLapsTried = 16;
constexpr std::size_t kRefinedPerPattern = 2;  // laps sweep: refine this many M per pattern
// nlp frees the period within kSlotStretch of the pattern's (refine.cpp); sca searches it
// in [1/kPeriodWindow, kPeriodWindow] x T0: Algorithm 1's fine-tuning around T0.
constexpr double kPeriodWindow = 1.25;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<Pattern> patterns_of(Pattern requested) {
  if (requested == Pattern::kAuto) return {Pattern::kCircle, Pattern::kEight, Pattern::kLoops};
  return {requested};
}

Boundary closed_lap() {
  Boundary b;
  b.closed = true;
  return b;
}

// The laps sweep refines the best initial lap of each pattern and then the best ones whose
// M differs by a factor kDistinctLaps from every M refined so far: constant-speed patterns
// rank M poorly in wind (measured: the best initial 8-shape was M = 6 at 139 kJ, the best
// refined one M = 15 at 84.9 kJ), so the refined M should spread over the range.
constexpr double kDistinctLaps = 1.5;

bool worth_refining(int laps, const std::vector<int>& refined) {
  if (refined.size() >= kRefinedPerPattern) return false;
  for (int m : refined)
    if (std::max(m, laps) < kDistinctLaps * std::min(m, laps)) return false;
  return true;
}

struct RefinedLap {
  PatternCandidate initial;
  Refined lap;
  int laps = 0;
};

// Algorithm 1 for one M and one initial lap: refine, and never return worse than the start.
RefinedLap refine_lap(const Scenario& sc, const PatternCandidate& start, int laps,
                      const internal::RunLimits& limits) {
  Flight flight;
  flight.buoys = per_lap(sc.buoys, laps);
  flight.wind = sc.wind;
  flight.params = sc.params;
  flight.boundary = closed_lap();
  flight.solver = sc.solver;
  flight.free_duration = true;
  flight.duration_lo = 1 / kPeriodWindow;
  flight.duration_hi = kPeriodWindow;
  RefinedLap r{start, refine(flight, start.lap, limits), laps};
  if (!r.lap.evaluation.feasible || r.lap.evaluation.energy_J > start.energy_J) {
    const Termination ended = r.lap.summary.termination;
    r.lap.trajectory = start.lap;
    r.lap.schedule = start.schedule;
    r.lap.evaluation = evaluate(flight.buoys, sc.wind, sc.params, flight.boundary, start.lap, start.schedule);
    r.lap.summary.termination = ended;
    r.lap.summary.message = "refinement found nothing better than the initial pattern";
  }
  return r;
}

// The entry leg: a transit from the mission's start to the lap's first point, arriving with
// the lap's first airspeed. It collects nothing: every bit is collected on the laps.
std::optional<Leg> entry_leg(const Scenario& sc, const Trajectory& lap, double time_limit_s) {
  if (!sc.cyclical.start || (*sc.cyclical.start - lap.q.front()).norm() < 1.0) return std::nullopt;
  Scenario leg = sc;
  leg.type = MissionType::kTransit;
  leg.mission = TransitMission{};
  leg.mission.start = *sc.cyclical.start;
  leg.mission.end = lap.q.front();
  leg.mission.end_velocity = lap.v.front();
  for (Buoy& b : leg.buoys) b.data_bits = 0;
  leg.solver.time_limit_s = time_limit_s;
  const Plan p = solve_transit(leg);
  return Leg{"entry", p.trajectory, p.schedule, p.evaluation, leg.buoys, 1, std::nullopt};
}

}  // namespace

std::vector<int> laps_to_try(const std::vector<Buoy>& buoys) {
  double most = 0;
  for (const Buoy& b : buoys) most = std::max(most, b.data_bits);
  const int lo = std::max(1, static_cast<int>(std::ceil(most / kMaxBitsPerLap)));
  const int hi = std::max(lo, static_cast<int>(std::ceil(most / kMinBitsPerLap)));
  std::vector<int> laps;
  for (int i = 0; i < kMaxLapsTried; ++i) {
    const double m = lo * std::pow(static_cast<double>(hi) / lo, i / (kMaxLapsTried - 1.0));
    const int rounded = static_cast<int>(std::lround(m));
    if (laps.empty() || rounded != laps.back()) laps.push_back(rounded);
  }
  return laps;
}

BadFields validate_cyclical(const Scenario& sc) {
  BadFields errors = validate_common(sc);
  const CyclicalMission& m = sc.cyclical;
  if (m.laps && (*m.laps < 1 || *m.laps > 10000))
    errors.push_back({{"mission", "laps"}, "must be an integer in [1, 10000]"});
  if (m.center && !m.center->allFinite()) errors.push_back({{"mission", "center"}, "must be finite"});
  if (m.start && !m.start->allFinite()) errors.push_back({{"mission", "start"}, "must be finite"});
  double total = 0;
  for (const Buoy& b : sc.buoys) total += b.data_bits;
  if (!sc.buoys.empty() && !(total > 0))
    errors.push_back({{"buoys"}, "a cyclical mission needs some buoy with data_bits > 0"});
  return errors;
}

ResourceEstimate estimate_cyclical(const Scenario& sc) {
  const Vec2 center = sc.cyclical.center.value_or(centroid(sc.buoys));
  double distance = reaching_lap_m(sc.buoys, center);
  if (sc.cyclical.start) distance = std::max(distance, (*sc.cyclical.start - center).norm());
  return flight_estimate(sc, distance);
}

Plan solve_cyclical(const Scenario& sc, const IterationCallback& progress) {
  if (BadFields errors = validate_cyclical(sc); !errors.empty()) throw InvalidScenario(errors);
  const internal::RunLimits limits = limits_for(sc.solver, progress);
  const CyclicalMission& m = sc.cyclical;
  PatternSearch search;
  search.buoys = sc.buoys;
  search.wind = sc.wind;
  search.params = sc.params;
  search.center = m.center.value_or(centroid(sc.buoys));

  Plan plan;
  plan.params = sc.params;
  plan.summary.method = sc.solver.method;
  CyclicalResult result;
  const std::vector<int> laps = m.laps ? std::vector<int>{*m.laps} : laps_to_try(sc.buoys);
  const bool sweeping = laps.size() > 1 || m.pattern == Pattern::kAuto;

  // Set when a cancel or the deadline cuts the search short: the best so far is returned.
  std::optional<Termination> stopped;

  // Algorithm 2 for every pattern and M: LPs only, one per shape.
  std::map<Pattern, std::vector<std::pair<int, PatternCandidate>>> initial;
  for (Pattern pattern : patterns_of(m.pattern)) {
    if (progress && !progress(IterationSummary::of_phase("patterns", static_cast<int>(pattern), kNaN,
                                                        seconds_since(limits.start)))) {
      stopped = Termination::kCancelled;
      break;
    }
    if (internal::Clock::now() >= limits.deadline) {
      stopped = Termination::kTimeLimit;
      break;
    }
    const auto shapes = search.rate_shapes(pattern);
    for (int M : laps)
      if (auto c = search.best_lap(shapes, M)) initial[pattern].emplace_back(M, std::move(*c));
  }

  // Algorithm 1 on the most promising (pattern, M): the best few initial totals per pattern.
  std::optional<RefinedLap> best;
  for (auto& [pattern, candidates] : initial) {
    std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
      return a.first * a.second.energy_J < b.first * b.second.energy_J;
    });
    std::vector<int> refined_laps;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto& [M, c] = candidates[i];
      SweepEntry row{M, c.shape, M * c.energy_J, kNaN};
      if (!stopped && internal::Clock::now() >= limits.deadline) stopped = Termination::kTimeLimit;
      if (!stopped && worth_refining(M, refined_laps)) {
        refined_laps.push_back(M);
        RefinedLap r = refine_lap(sc, c, M, limits);
        const Termination t = r.lap.summary.termination;
        if (t == Termination::kCancelled || t == Termination::kTimeLimit) stopped = t;
        plan.summary.ipopt_solves += r.lap.summary.ipopt_solves;
        plan.summary.iterations += r.lap.summary.iterations;
        plan.summary.inner_iterations += r.lap.summary.inner_iterations;
        if (r.lap.evaluation.feasible) row.energy_J = M * r.lap.evaluation.energy_J;
        if (r.lap.evaluation.feasible &&
            (!best || M * r.lap.evaluation.energy_J < best->laps * best->lap.evaluation.energy_J))
          best = std::move(r);
      }
      result.sweep.push_back(row);
    }
  }
  std::sort(result.sweep.begin(), result.sweep.end(), [](const SweepEntry& a, const SweepEntry& b) {
    return a.laps != b.laps ? a.laps < b.laps : a.shape.pattern < b.shape.pattern;
  });
  if (!sweeping) result.sweep.clear();
  plan.summary.wall_s = seconds_since(limits.start);
  if (!best) {
    plan.status = stopped ? status_of(*stopped, false) : PlanStatus::kInfeasible;
    plan.message = stopped ? "stopped before any lap was refined"
                           : "no pattern lap collects the data within the speed and acceleration limits";
    plan.summary.termination = stopped.value_or(Termination::kInfeasible);
    plan.summary.message = plan.message;
    result.laps = laps.front();
    plan.cyclical = result;
    return plan;
  }
  result.laps = best->laps;
  result.shape = best->initial.shape;
  result.initial_lap_energy_J = best->initial.energy_J;
  result.initial_period_s = best->initial.period_s;
  plan.trajectory = best->lap.trajectory;
  plan.schedule = best->lap.schedule;
  plan.evaluation = best->lap.evaluation;
  plan.energy_J = best->laps * plan.evaluation.energy_J;
  const Termination ended = best->lap.summary.termination;
  plan.summary.termination = ended;
  plan.summary.raw_status = best->lap.summary.raw_status;
  plan.summary.records = best->lap.summary.records;
  plan.summary.energy_history = best->lap.summary.energy_history;
  plan.summary.message = best->lap.summary.message;
  plan.status = status_of(stopped.value_or(ended), plan.evaluation.feasible);
  if (stopped) plan.message = *stopped == Termination::kCancelled ? "cancelled; the best lap so far" : "time limit; the best lap so far";
  result.entry = entry_leg(sc, plan.trajectory, std::max(1e-3, sc.solver.time_limit_s - seconds_since(limits.start)));
  plan.cyclical = result;
  plan.summary.wall_s = seconds_since(limits.start);
  return plan;
}

}  // namespace buoyplan
