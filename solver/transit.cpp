#include "solver/transit.h"

#include <cmath>
#include <sstream>

#include "solver/benchmark.h"
#include "solver/evaluate.h"
#include "solver/paths.h"
#include "solver/refine.h"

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
  if (!m.start.allFinite()) errors.push_back({{"mission", "start"}, "must be finite"});
  if (!m.end.allFinite())
    errors.push_back({{"mission", "end"}, "must be finite"});
  else if ((m.end - m.start).norm() < 1e-6)
    errors.push_back({{"mission", "end"}, "must differ from mission.start"});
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
                                    no_stated_laps};
  return module;
}

ResourceEstimate estimate_transit(const Scenario& sc) {
  const TransitMission& m = std::get<TransitMission>(sc.mission);
  return flight_estimate(sc, (m.end - m.start).norm(), m.duration_s);
}

Plan solve_transit(const Scenario& sc, const IterationCallback& progress) {
  if (BadFields errors = validate_transit(sc); !errors.empty()) throw InvalidScenario(errors);
  const RunLimits limits = limits_for(sc.solver, progress);
  Plan plan;
  plan.params = sc.params;
  if (progress)
    progress(IterationSummary::of_phase("benchmark", 0, IterationSummary::kUnknown, 0.0));
  BenchmarkLine line;
  plan.benchmark = benchmark(sc, &line);
  if (line.trajectory.a
          .empty()) {  // no straight line at any allowed airspeed: nothing to start from
    plan.status = PlanStatus::kInfeasible;
    plan.message = plan.benchmark.message;
    plan.summary.method = sc.solver.method;
    plan.summary.termination = Termination::kInfeasible;
    plan.summary.message = plan.message;
    return plan;
  }
  Flight flight;
  flight.buoys = sc.buoys;
  flight.wind = sc.wind;
  flight.params = sc.params;
  flight.boundary = boundary_of(std::get<TransitMission>(sc.mission));
  flight.solver = sc.solver;
  flight.free_duration = !std::get<TransitMission>(sc.mission).duration_s;
  Refined r = refine(flight, bent(line.trajectory), limits);
  plan.trajectory = std::move(r.trajectory);
  plan.schedule = std::move(r.schedule);
  plan.evaluation = std::move(r.evaluation);
  plan.summary = std::move(r.summary);
  plan.summary.wall_s = seconds_since(limits.start);
  plan.energy_J = plan.evaluation.energy_J;
  plan.status = status_of(plan.summary.termination, plan.evaluation.feasible);
  if (!plan.evaluation.feasible)
    plan.message = describe_violation(sc.buoys, plan.evaluation);
  else if (plan.status != PlanStatus::kOptimal)
    plan.message =
        plan.summary.message.empty() ? to_string(plan.summary.termination) : plan.summary.message;
  return plan;
}

}  // namespace buoyplan
