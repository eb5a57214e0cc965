#include "solver/transit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "solver/benchmark.h"
#include "solver/evaluate.h"
#include "solver/loiter.h"
#include "solver/paths.h"
#include "solver/refine.h"
#include "solver/schedule_lp.h"

namespace buoyplan {
namespace {

using internal::seconds_since;

using internal::RunLimits;

}  // namespace

Boundary boundary_of(const TransitMission& m) {
  Boundary b;
  b.start = m.start;
  b.end = m.end;
  b.start_velocity = m.start_velocity;
  b.end_velocity = m.end_velocity;
  b.same_end_velocity = !m.start_velocity || !m.end_velocity;
  return b;
}

BadFields validate_transit(const Scenario& sc) {
  BadFields errors = validate_common(sc);
  const bool limits_known = errors.empty();  // V* and v_max mean something
  const TransitMission& m = std::get<TransitMission>(sc.mission);
  if (!is_position(m.start)) errors.push_back({{"mission", "start"}, kPositionRule});
  // end = start is a round trip: with its end velocity tied to its start's, a closed flight
  // through the start, which the loiter start paths (there is no straight line) begin from.
  if (!is_position(m.end)) errors.push_back({{"mission", "end"}, kPositionRule});
  if (m.duration_s && !(std::isfinite(*m.duration_s) && *m.duration_s > 0))
    errors.push_back({{"mission", "duration_s"}, "must be a positive finite number"});
  if (!limits_known) return errors;
  const double v_min = min_airspeed(sc.params, sc.wind);
  for (const auto& [velocity, name] :
       {std::pair{m.start_velocity, "start_velocity"}, std::pair{m.end_velocity, "end_velocity"}}) {
    if (!velocity) continue;
    if (!velocity->allFinite())
      errors.push_back({{"mission", name}, "must be finite"});
    else if (velocity->norm() < v_min - 1e-9 || velocity->norm() > sc.params.v_max + 1e-9)
      errors.push_back({{"mission", name},
                        "airspeed must lie in [V*, v_max] = [" + std::to_string(v_min) + ", " +
                            std::to_string(sc.params.v_max) + "] m/s"});
  }
  return errors;
}

Requirements flight_requirements(const Scenario& sc, int) {
  return {sc.buoys, boundary_of(std::get<TransitMission>(sc.mission))};
}

const MissionModule& transit_module() {
  static const MissionModule module{mission_index<TransitMission>(),
                                    "transit",
                                    validate_transit,
                                    estimate_transit,
                                    solve_transit,
                                    flight_requirements,
                                    no_stated_laps,
                                    no_entry};
  return module;
}

ResourceEstimate estimate_transit(const Scenario& sc) {
  const TransitMission& m = std::get<TransitMission>(sc.mission);
  return flight_estimate(sc, (m.end - m.start).norm(), m.duration_s);
}

namespace {

Plan proven_infeasible(Plan plan, const InfeasibilityBound& bound, Method method) {
  std::ostringstream m;
  if (bound.bound == "data_volume")
    m << "infeasible, proven: the buoys hold " << bound.needed << " bit, but no flight of this "
      << "duration collects more than " << bound.limit
      << " bit (the duration times the rate directly above a buoy)";
  else
    m << "infeasible, proven: the end is " << bound.needed << " m from where the wind carries "
      << "the start in the duration, but no flight reaches farther than " << bound.limit
      << " m (v_max times the duration)";
  m << ": " << 100 * (bound.needed / bound.limit - 1) << " % over";
  plan.status = PlanStatus::kInfeasible;
  plan.message = m.str();
  plan.infeasibility = bound;
  plan.summary.method = method;
  plan.summary.termination = Termination::kInfeasible;
  plan.summary.message = plan.message;
  return plan;
}

// A plan the solver could not make feasible, with nothing that proves it infeasible.
Plan failed(Plan plan, const std::string& why) {
  plan.status = PlanStatus::kFailed;
  plan.message = "failed (not proven infeasible): " + why;
  return plan;
}

bool holds_data(const std::vector<Buoy>& buoys) {
  return std::any_of(buoys.begin(), buoys.end(), [](const Buoy& b) { return b.data_bits > 0; });
}

// The evaluator's verdict on a start path with its LP schedule.
Evaluation start_evaluation(const Scenario& sc, const Trajectory& t, Deadline deadline) {
  const Boundary b = boundary_of(std::get<TransitMission>(sc.mission));
  return evaluate(sc.buoys, sc.wind, sc.params, b, t,
                  schedule_lp(sc.buoys, sc.params, t, deadline).schedule);
}

// With a free duration, a loiter that passes the evaluator where the bent line does not is
// refined alone. Measured (issue 15) on the 30 QVE flights and the 6 Gbit flight, every
// bent line short of the data: the loiter's refinement is within 0.007 % of the line's
// (calm 400 Mbit: 6165.8 vs 6165.6 J) or below it (by up to 3.3 %, calm 3 Gbit: 43.81 vs
// 45.30 kJ; 6 Gbit: 87.60 vs 90.00 kJ), in 13-31 Ipopt iterations where the line took
// 14-390 (6 Gbit: 334). With a fixed duration the line still wins at times (N = 400:
// 20.55 kJ, loiter 20.64 kJ), so both are refined.
bool loiter_alone(const Scenario& sc, const Evaluation& loiter, const Evaluation& line) {
  return !std::get<TransitMission>(sc.mission).duration_s && loiter.feasible && !line.feasible;
}

// The start paths to refine: the bent benchmark line, or a loiter when no straight line
// flies the duration. Either method also refines a flight with data from a loiter that
// starts cheaper than the line (by exact energy, infeasible starts ranked last), and keeps
// the better plan: measured (issue 15), with a fixed duration neither start reaches the
// better local optimum on every flight. From the loiter the data
// family's N = 200 ends at 10.37 kJ (bent line: 10.46 kJ); from the bent line N = 400 ends
// at 20.55 kJ (loiter: 20.64) and N = 800 at 41.52 kJ (42.52). No rule found on the flight
// alone tells in advance which start wins (their start energies do not), so refine_from
// screens both on a coarse grid; with a free duration the loiter alone does (loiter_alone).
// sca needs the loiter most: from the bent line alone it stalled in a path that weaves over
// the buoy where nlp circles it, 3.9 % above nlp at 1 Gbit calm, 8.3 % at 600 Mbit tailwind;
// from the loiter all 14 QVE flights end within 0.2 % of nlp, in 9-21 SCA steps, not 11-129.
std::vector<Trajectory> initial_paths(const Scenario& sc, const BenchmarkLine& line,
                                      Deadline deadline) {
  const TransitMission& m = std::get<TransitMission>(sc.mission);
  std::optional<Trajectory> loiter;
  const bool both = holds_data(sc.buoys);
  if (line.trajectory.a.empty() || both)
    loiter = loiter_path({m.start, m.end, sc.buoys, sc.wind, sc.params, boundary_of(m),
                          m.duration_s, sc.solver.max_slots, deadline});
  std::vector<Trajectory> paths;
  if (!line.trajectory.a.empty()) paths.push_back(bent(line.trajectory));
  if (!loiter) return paths;
  if (paths.empty()) return {std::move(*loiter)};
  const Evaluation on_line = start_evaluation(sc, paths.front(), deadline);
  const Evaluation on_loiter = start_evaluation(sc, *loiter, deadline);
  if (!(ranked_energy(on_loiter) < ranked_energy(on_line))) return paths;
  if (loiter_alone(sc, on_loiter, on_line)) paths.clear();
  paths.push_back(std::move(*loiter));
  return paths;
}

std::vector<Refined> refine_each(const Flight& flight, const std::vector<Trajectory>& starts,
                                 const RunLimits& limits) {
  std::vector<Refined> runs;
  for (const Trajectory& start : starts) runs.push_back(refine(flight, start, limits));
  return runs;
}

void add_counts(Summary& to, const Summary& from) {
  to.iterations += from.iterations;
  to.inner_iterations += from.inner_iterations;
  to.ipopt_solves += from.ipopt_solves;
}

// The best run by exact energy (feasible first); its summary counts every run's iterations
// and solves.
Refined best_of(std::vector<Refined> runs) {
  auto best = std::min_element(runs.begin(), runs.end(), [](const Refined& a, const Refined& b) {
    return ranked_energy(a.evaluation) < ranked_energy(b.evaluation);
  });
  for (const Refined& r : runs)
    if (&r != &*best) add_counts(best->summary, r.summary);
  return std::move(*best);
}

// The screening grid has this many nominal slots to a slot; the nominal grid refines every
// coarse flight within kScreeningMargin of the best.
constexpr double kScreeningSlots = 4;
constexpr double kScreeningMargin = 0.01;

Trajectory on_grid(const Trajectory& t, double nominal_slot_s) {
  return resample(t, slots_for(t.duration_s(), nominal_slot_s));
}

// The flight on the screening grid: kScreeningSlots nominal slots to a slot.
Flight on_screening_grid(const Flight& flight) {
  Flight coarse = flight;
  coarse.params.slot_s *= kScreeningSlots;
  return coarse;
}

// sca from one start runs first on the screening grid, then on the nominal grid from the
// coarse plan resampled: its bound falls fast for about 6 steps, then by about 1e-4 a step,
// and that slow tail costs a quarter as much per step on the coarse grid. Measured (issue
// 15) on the 14 QVE sca flights: CPU 0.24-1.71 s, was 0.28-4.94 s (calm 2200 Mbit 4.94 ->
// 1.71 s, tailwind 1000 Mbit 2.27 -> 0.92 s), in 10-20 SCA steps on both grids (was 9-21),
// every energy equal or lower (by up to 0.04 %). 2 nominal slots to a slot saved half as
// much; at 8 the tailwind 200 Mbit flight took 549 Ipopt iterations, not 130. The coarse
// plan's energy is another grid's, so its reports carry none (`coarse_reports`).
Refined refine_coarse_first(const Flight& flight, const Trajectory& start,
                            const RunLimits& limits, const RunLimits& coarse_reports) {
  const Flight coarse = on_screening_grid(flight);
  const Refined first = refine(coarse, on_grid(start, coarse.params.slot_s), coarse_reports);
  Refined r = refine(flight, on_grid(first.trajectory, flight.params.slot_s), limits);
  add_counts(r.summary, first.summary);
  return r;
}

// With two starts, each is refined first on a coarse grid (kScreeningSlots nominal slots to
// a slot: a quarter of the variables, and from a start far off the optimum about as many
// Ipopt iterations as on the nominal grid), and only the coarse flights that are cheapest,
// or within kScreeningMargin of it, are refined on the nominal grid, from their plans
// resampled. Measured (issue 15) over the 16 two-start flights of the qve and data
// families, the coarse grid's energies are 0.3-0.6 % below the nominal grid's; the coarse
// ranking of the two starts came within 0.07 % on the 1.4 Gbit headwind flight (1 % on
// the nominal grid), and at 3 s slots it ranked two flights wrongly. A coarse plan's
// energy is not the flight's (it is another grid's), so its reports carry none.
Refined refine_from(const Flight& flight, const std::vector<Trajectory>& starts,
                    const RunLimits& limits) {
  const IterationCallback without_energy = [&](IterationSummary it) {
    it.energy_J = it.best_energy_J = IterationSummary::kUnknown;
    return internal::report(limits, it);
  };
  RunLimits screening = limits;
  screening.progress = &without_energy;
  if (starts.size() == 1 && flight.solver.method == Method::kSca)
    return refine_coarse_first(flight, starts.front(), limits, screening);
  if (starts.size() == 1) return refine(flight, starts.front(), limits);
  const Flight coarse = on_screening_grid(flight);
  std::vector<Trajectory> coarse_starts;
  for (const Trajectory& t : starts) coarse_starts.push_back(on_grid(t, coarse.params.slot_s));
  const std::vector<Refined> screened = refine_each(coarse, coarse_starts, screening);
  double least = std::numeric_limits<double>::infinity();
  for (const Refined& r : screened) least = std::fmin(least, ranked_energy(r.evaluation));
  std::vector<Trajectory> finalists;
  for (const Refined& r : screened)
    if (ranked_energy(r.evaluation) <= (1 + kScreeningMargin) * least)
      finalists.push_back(on_grid(r.trajectory, flight.params.slot_s));
  Refined best = best_of(refine_each(flight, finalists, limits));
  for (const Refined& r : screened) add_counts(best.summary, r.summary);
  return best;
}

}  // namespace

Plan solve_transit(const Scenario& sc, const IterationCallback& progress) {
  if (BadFields errors = validate_transit(sc); !errors.empty()) throw InvalidScenario(errors);
  // Each optimiser run (a regrid, an SCA subproblem) reports its own best; the job's
  // progress (ProgressRelay) keeps the least.
  const RunLimits limits = limits_for(sc.solver, progress);
  Plan plan;
  plan.params = sc.params;
  if (progress)
    progress(IterationSummary::of_phase("benchmark", 0, IterationSummary::kUnknown, 0.0));
  BenchmarkLine line;
  plan.benchmark = benchmark(sc, &line, limits.deadline);
  if (std::optional<InfeasibilityBound> bound = infeasibility_bound(sc))
    return proven_infeasible(std::move(plan), *bound, sc.solver.method);
  const std::vector<Trajectory> starts = initial_paths(sc, line, limits.deadline);
  if (starts.empty()) {
    plan.summary.method = sc.solver.method;
    plan.summary.termination = Termination::kFailure;
    const std::string why =
        "no initial path: " + plan.benchmark.message + ", and no loiter circle fits";
    return failed(std::move(plan), why);
  }
  Flight flight;
  flight.buoys = sc.buoys;
  flight.wind = sc.wind;
  flight.params = sc.params;
  flight.boundary = boundary_of(std::get<TransitMission>(sc.mission));
  flight.solver = sc.solver;
  flight.free_duration = !std::get<TransitMission>(sc.mission).duration_s;
  Refined r = refine_from(flight, starts, limits);
  plan.trajectory = std::move(r.trajectory);
  plan.schedule = std::move(r.schedule);
  plan.evaluation = std::move(r.evaluation);
  plan.summary = std::move(r.summary);
  plan.summary.wall_s = seconds_since(limits.start);
  plan.energy_J = plan.evaluation.energy_J;
  plan.status = status_of(plan.summary.termination, plan.evaluation.feasible);
  if (plan.status == PlanStatus::kFailed) {
    const std::string why = describe_violation(sc.buoys, plan.evaluation);
    return failed(std::move(plan), why);
  }
  if (!plan.evaluation.feasible)
    plan.message = describe_violation(sc.buoys, plan.evaluation);
  else if (plan.status != PlanStatus::kOptimal)
    plan.message =
        plan.summary.message.empty() ? to_string(plan.summary.termination) : plan.summary.message;
  return plan;
}

}  // namespace buoyplan
