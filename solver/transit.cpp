#include "solver/transit.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "solver/benchmark.h"
#include "solver/evaluate.h"
#include "solver/paths.h"
#include "solver/refine.h"

namespace buoyplan {
namespace {

using internal::seconds_since;

using internal::RunLimits;

bool finite2(const Vec2& x) { return x.allFinite(); }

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

std::string validate(const Scenario& sc) {
  // IsValid messages start with the field's name: "a_max must be ..." -> "params.a_max: must be ...".
  auto in_section = [](const char* section, const std::string& message) {
    const auto space = message.find(' ');
    return std::string(section) + "." + message.substr(0, space) + ": " + message.substr(space + 1);
  };
  std::string error;
  if (!sc.params.IsValid(&error)) return in_section("params", error);
  if (!sc.solver.IsValid(&error)) return in_section("solver", error);
  if (sc.buoys.empty()) return "buoys: at least one buoy is needed";
  for (std::size_t k = 0; k < sc.buoys.size(); ++k) {
    const Buoy& b = sc.buoys[k];
    const std::string at = "buoys." + std::to_string(k);
    if (!finite2(b.position)) return at + ".position: must be finite";
    if (!(std::isfinite(b.data_bits) && b.data_bits >= 0)) return at + ".data_bits: must be a finite number >= 0";
  }
  if (!finite2(sc.wind)) return "wind: must be finite";
  if (sc.wind.norm() >= sc.params.v_max) return "wind: its speed must be below params.v_max";
  const TransitMission& m = sc.mission;
  if (!finite2(m.start)) return "mission.start: must be finite";
  if (!finite2(m.end)) return "mission.end: must be finite";
  if ((m.end - m.start).norm() < 1e-6) return "mission.end: must differ from mission.start";
  if (m.duration_s && !(std::isfinite(*m.duration_s) && *m.duration_s > 0))
    return "mission.duration_s: must be a positive finite number";
  const double v_min = min_airspeed(sc.params, sc.wind);
  for (const auto& [velocity, name] : {std::pair{m.start_velocity, "start_velocity"}, std::pair{m.end_velocity, "end_velocity"}}) {
    if (!velocity) continue;
    if (!finite2(*velocity)) return std::string("mission.") + name + ": must be finite";
    if (velocity->norm() < v_min - 1e-9 || velocity->norm() > sc.params.v_max + 1e-9)
      return std::string("mission.") + name + ": airspeed must lie in [V*, v_max] = [" +
             std::to_string(v_min) + ", " + std::to_string(sc.params.v_max) + "] m/s";
  }
  return {};
}

Plan solve_transit(const Scenario& sc, const IterationCallback& progress) {
  if (const std::string error = validate(sc); !error.empty()) throw std::invalid_argument(error);
  const RunLimits limits = limits_for(sc.solver, progress);
  Plan plan;
  plan.params = sc.params;
  if (progress) progress(IterationSummary::of_phase("benchmark", 0, IterationSummary::kUnknown, 0.0));
  BenchmarkLine line;
  plan.benchmark = benchmark(sc, &line);
  if (line.trajectory.a.empty()) {  // no straight line at any allowed airspeed: nothing to start from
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
  flight.boundary = boundary_of(sc.mission);
  flight.solver = sc.solver;
  flight.free_duration = !sc.mission.duration_s;
  Refined r = refine(flight, bent(line.trajectory), limits);
  plan.trajectory = std::move(r.trajectory);
  plan.schedule = std::move(r.schedule);
  plan.evaluation = std::move(r.evaluation);
  plan.summary = std::move(r.summary);
  plan.summary.wall_s = seconds_since(limits.start);
  plan.energy_J = plan.evaluation.energy_J;
  plan.status = status_of(plan.summary.termination, plan.evaluation.feasible);
  if (!plan.evaluation.feasible) plan.message = describe_violation(sc.buoys, plan.evaluation);
  else if (plan.status != PlanStatus::kOptimal) plan.message = plan.summary.message.empty() ? to_string(plan.summary.termination) : plan.summary.message;
  return plan;
}

}  // namespace buoyplan
