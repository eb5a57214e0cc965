#include "solver/transit.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "solver/benchmark.h"
#include "solver/evaluate.h"
#include "solver/internal/nlp_problem.h"
#include "solver/internal/sca.h"
#include "solver/paths.h"

namespace buoyplan {
namespace {

using internal::Clock;
using internal::FlightSetup;
using internal::OptimiserRun;
using internal::RunLimits;

// Energy charged per unit of relative data shortfall: far above any plan's energy, so the
// elastic variable only stays positive when the data truly cannot be collected.
constexpr double kShortfallPenaltyW = 1e4;
// With a free duration the nlp slot may stretch within these factors of the nominal slot
// before the grid is rebuilt at the nominal slot.
constexpr double kSlotStretch = 1.5;
constexpr int kMaxRegrids = 3;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool finite2(const Vec2& x) { return x.allFinite(); }

std::vector<Vec2> slot_points(const Trajectory& t) {
  return std::vector<Vec2>(t.q.begin(), t.q.end() - 1);
}

FlightSetup setup_for(const Scenario& sc, const Trajectory& initial, bool free_duration) {
  FlightSetup s;
  s.buoys = sc.buoys;
  s.wind = sc.wind;
  s.params = sc.params;
  s.boundary = boundary_of(sc.mission);
  s.initial = initial;
  s.schedule = schedule_lp(sc.buoys, sc.params, slot_points(initial), initial.slot_s).schedule;
  s.slot_lo = free_duration ? initial.slot_s / kSlotStretch : initial.slot_s;
  s.slot_hi = free_duration ? initial.slot_s * kSlotStretch : initial.slot_s;
  s.penalty_J = kShortfallPenaltyW * initial.duration_s();
  return s;
}

void add_run(Summary& total, const Summary& run) {
  total.iterations += run.iterations;
  total.inner_iterations += run.inner_iterations;
  total.ipopt_solves += run.ipopt_solves;
  total.raw_status = run.raw_status;
  total.termination = run.termination;
  if (!run.message.empty()) total.message = run.message;
  total.records.insert(total.records.end(), run.records.begin(), run.records.end());
  total.energy_history.insert(total.energy_history.end(), run.energy_history.begin(),
                              run.energy_history.end());
}

// nlp: one Ipopt solve of (P); with a free duration the slot is a variable, and the grid is
// rebuilt when it stretches to its bounds (so the slot stays near the nominal one).
OptimiserRun solve_nlp(const Scenario& sc, Trajectory initial, const RunLimits& limits) {
  OptimiserRun best;
  best.summary.method = Method::kNlp;
  const bool free_duration = !sc.mission.duration_s;
  for (int round = 0; round <= kMaxRegrids; ++round) {
    const internal::NlpProblem problem(setup_for(sc, initial, free_duration));
    Summary run;
    run.method = Method::kNlp;
    const internal::IpoptOutcome out = internal::run_ipopt(problem, internal::settings_for(limits, "nlp", &run));
    run.ipopt_solves = 1;
    run.iterations = out.iterations;
    run.raw_status = out.raw_status;
    run.termination = out.termination;
    if (out.x.empty()) {
      run.message = "Ipopt returned no point: " + out.raw_status;
      add_run(best.summary, run);
      break;
    }
    best.trajectory = problem.trajectory_of(out.x);
    best.schedule = problem.schedule_of(out.x);
    const Evaluation e = evaluate(sc.buoys, sc.wind, sc.params, boundary_of(sc.mission), best.trajectory, best.schedule);
    best.best_energy_J = e.energy_J;
    run.energy_history.push_back(e.energy_J);
    add_run(best.summary, run);
    const double stretch = best.trajectory.slot_s / initial.slot_s;
    const bool at_bound = stretch > 0.99 * kSlotStretch || stretch < 1.01 / kSlotStretch;
    if (!free_duration || out.termination != Termination::kConverged || !at_bound) break;
    initial = resample(best.trajectory, slots_for(best.trajectory.duration_s(), sc.params.slot_s));
  }
  if (best.trajectory.a.empty()) {
    best.trajectory = initial;
    best.schedule = schedule_lp(sc.buoys, sc.params, slot_points(initial), initial.slot_s).schedule;
  }
  return best;
}

// Exact energy of a run's best iterate, with infeasible runs ranked after feasible ones.
double ranked_energy(const Scenario& sc, const OptimiserRun& run) {
  const Evaluation e = evaluate(sc.buoys, sc.wind, sc.params, boundary_of(sc.mission), run.trajectory, run.schedule);
  return e.energy_J + (e.feasible ? 0.0 : kShortfallPenaltyW * e.duration_s * (1 + e.violations.throughput_relative));
}

// sca with a free duration: golden-section search on T around the benchmark's T (SCA needs
// a fixed grid for its subproblem to stay convex). Each evaluation is a whole SCA run,
// started from the best flight so far retimed to the new T (the first from the bent line).
OptimiserRun solve_sca(const Scenario& sc, const Trajectory& line, const RunLimits& limits) {
  if (sc.mission.duration_s) return internal::run_sca(setup_for(sc, bent(line), false), limits);
  Summary total;
  total.method = Method::kSca;
  OptimiserRun best;
  best.trajectory = bent(line);
  double best_energy = std::numeric_limits<double>::infinity();
  auto consider = [&](double duration) {
    const Trajectory start = retime(best.trajectory, duration, sc.wind, sc.params.slot_s);
    OptimiserRun run = internal::run_sca(setup_for(sc, start, false), limits);
    add_run(total, run.summary);
    const double energy = ranked_energy(sc, run);
    if (energy < best_energy) best_energy = energy, best = std::move(run);
    return energy;
  };
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = 0.6 * line.duration_s(), b = 1.6 * line.duration_s();
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double f1 = consider(x1), f2 = consider(x2);
  for (int i = 2; i < sc.solver.duration_search_evaluations && Clock::now() < limits.deadline; ++i) {
    if (f1 < f2) b = x2, x2 = x1, f2 = f1, x1 = b - phi * (b - a), f1 = consider(x1);
    else a = x1, x1 = x2, f1 = f2, x2 = a + phi * (b - a), f2 = consider(x2);
  }
  // The search as a whole ran out of time when the deadline passed during it.
  const Termination last = Clock::now() >= limits.deadline ? Termination::kTimeLimit
                                                            : best.summary.termination;
  best.summary = total;
  best.summary.termination = last;
  return best;
}

std::string describe_violation(const Scenario& sc, const Evaluation& e) {
  std::ostringstream m;
  for (std::size_t k = 0; k < sc.buoys.size(); ++k) {
    const double need = sc.buoys[k].data_bits, got = e.collected_bits[k];
    if (need > 0 && got < need * (1 - Tolerances{}.throughput_relative))
      m << "collects " << got << " of " << need << " bits from buoy " << sc.buoys[k].id
        << " (short by " << 100 * (1 - got / need) << " %); ";
  }
  const Violations& v = e.violations;
  if (v.boundary_m > Tolerances{}.position_m) m << "misses an end point by " << v.boundary_m << " m; ";
  if (v.max_airspeed_mps > Tolerances{}.velocity_mps) m << "exceeds v_max by " << v.max_airspeed_mps << " m/s; ";
  if (v.min_airspeed_mps > Tolerances{}.velocity_mps) m << "flies below V* by " << v.min_airspeed_mps << " m/s; ";
  std::string s = m.str();
  if (s.empty()) s = "a constraint is violated by " + std::to_string(worst_scaled_violation(v, {})) + " times its tolerance; ";
  return s.substr(0, s.size() - 2);
}

PlanStatus status_of(Termination t, bool feasible) {
  if (t == Termination::kCancelled) return PlanStatus::kCancelled;
  if (t == Termination::kTimeLimit) return PlanStatus::kTimeLimit;
  if (!feasible) return PlanStatus::kInfeasible;
  return t == Termination::kConverged ? PlanStatus::kOptimal : PlanStatus::kFeasible;
}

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

Plan solve_transit(const Scenario& sc, const ProgressCallback& progress) {
  if (const std::string error = validate(sc); !error.empty()) throw std::invalid_argument(error);
  const Clock::time_point start = Clock::now();
  RunLimits limits;
  limits.max_iterations = sc.solver.max_iterations;
  limits.tolerance = sc.solver.sca_tolerance;
  limits.start = start;
  limits.deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sc.solver.time_limit_s));
  limits.progress = &progress;

  Plan plan;
  plan.params = sc.params;
  if (progress) progress({"benchmark", 0, std::numeric_limits<double>::quiet_NaN(), 0.0});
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

  OptimiserRun run = sc.solver.method == Method::kNlp ? solve_nlp(sc, bent(line.trajectory), limits)
                                                      : solve_sca(sc, line.trajectory, limits);
  plan.trajectory = std::move(run.trajectory);
  plan.schedule = std::move(run.schedule);
  plan.summary = std::move(run.summary);
  plan.summary.method = sc.solver.method;
  plan.summary.wall_s = seconds_since(start);
  plan.evaluation = evaluate(sc.buoys, sc.wind, sc.params, boundary_of(sc.mission), plan.trajectory, plan.schedule);
  plan.status = status_of(plan.summary.termination, plan.evaluation.feasible);
  if (!plan.evaluation.feasible) plan.message = describe_violation(sc, plan.evaluation);
  else if (plan.status != PlanStatus::kOptimal) plan.message = plan.summary.message.empty() ? to_string(plan.summary.termination) : plan.summary.message;
  return plan;
}

}  // namespace buoyplan
