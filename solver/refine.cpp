#include "solver/refine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "solver/evaluate.h"
#include "solver/internal/nlp_problem.h"
#include "solver/paths.h"
#include "solver/schedule_lp.h"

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

// The LP stops at the solve's deadline too: on 20 buoys and 20 000 slots it takes minutes.
Schedule schedule_for(const Flight& f, const Trajectory& t, const internal::RunLimits& limits) {
  return schedule_lp(f.buoys, f.params, t, limits.deadline).schedule;
}

Evaluation evaluate_flight(const Flight& f, const Trajectory& t, const Schedule& s) {
  return evaluate(f.buoys, f.wind, f.params, f.boundary, t, s);
}

FlightSetup setup_for(const Flight& f, const Trajectory& initial, bool free_slot,
                      const internal::RunLimits& limits) {
  FlightSetup s;
  s.buoys = f.buoys;
  s.wind = f.wind;
  s.params = f.params;
  s.boundary = f.boundary;
  s.initial = initial;
  s.schedule = schedule_for(f, initial, limits);
  s.slot_lo = free_slot ? initial.slot_s / kSlotStretch : initial.slot_s;
  s.slot_hi = free_slot ? initial.slot_s * kSlotStretch : initial.slot_s;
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

// When (P) may stop short of Ipopt's tol. Measured (issue 15) on the data family's N = 100:
// from the bent line Ipopt was at the optimum's 5185.4775 J by iteration 21, then wandered
// for 276 iterations more (power rows off by up to 11 W and back, the objective unchanged),
// never meeting tol and constr_viol_tol 1e-7 W for long. Three iterates in a row within
// 1e-5 (in m, m/s, W and relative data: ten times inside the evaluator's tolerances) end it
// at iteration 23: 325 Ipopt iterations over both starts -> 52, the same plan to 1e-6 J; no
// other flight of the qve and data families changed its energy by more than 0.01 J.
internal::AcceptableLevel nlp_acceptable_level() {
  internal::AcceptableLevel a;
  a.iterations = 3;
  a.tol = 1e-5;
  a.constr_viol_tol = 1e-5;
  a.dual_inf_tol = 1e-4;
  a.compl_inf_tol = 1e-6;
  return a;
}

// nlp: one Ipopt solve of (P) on the grid of `initial`.
OptimiserRun solve_nlp(const Flight& f, const Trajectory& initial, const RunLimits& limits) {
  const internal::NlpProblem problem(setup_for(f, initial, f.free_duration, limits));
  OptimiserRun run;
  Summary& sum = run.summary;
  sum.method = Method::kNlp;
  internal::IpoptSettings settings = internal::settings_for(limits, "nlp", &sum);
  settings.acceptable = nlp_acceptable_level();
  settings.probe_plan = [&](const std::vector<double>& x) {
    const Evaluation e = evaluate_flight(f, problem.trajectory_of(x), problem.schedule_of(x));
    return internal::ProbedPlan{e.energy_J, e.feasible};
  };
  const internal::IpoptOutcome out = internal::run_ipopt(problem, settings);
  sum.ipopt_solves = 1;
  sum.iterations = out.iterations;
  sum.raw_status = out.raw_status;
  sum.termination = out.termination;
  if (out.x.empty()) {
    sum.message = "Ipopt returned no point: " + out.raw_status;
    run.trajectory = initial;
    run.schedule = schedule_for(f, initial, limits);
    return run;
  }
  run.trajectory = problem.trajectory_of(out.x);
  run.schedule = problem.schedule_of(out.x);
  sum.energy_history.push_back(evaluate_flight(f, run.trajectory, run.schedule).energy_J);
  return run;
}

// Either method on the grid of `initial`; with a free duration the slot length is a variable
// of the solve (nlp: of (P); sca: of every subproblem), within kSlotStretch of the nominal
// slot, and the grid is rebuilt when the slot stretches to its bounds.
OptimiserRun refine_on_grids(const Flight& f, Trajectory initial, const RunLimits& limits) {
  Summary total;
  total.method = f.solver.method;
  OptimiserRun best;
  double best_energy = std::numeric_limits<double>::infinity();
  for (int round = 0; round <= kMaxRegrids; ++round) {
    OptimiserRun run =
        f.solver.method == Method::kNlp
            ? solve_nlp(f, initial, limits)
            : internal::run_sca(setup_for(f, initial, f.free_duration, limits), limits);
    add_run(total, run.summary);
    const double energy = ranked_energy(evaluate_flight(f, run.trajectory, run.schedule));
    const double stretch = run.trajectory.slot_s / initial.slot_s;
    const bool at_bound = stretch > 0.99 * kSlotStretch || stretch < 1.01 / kSlotStretch;
    const bool regrid =
        f.free_duration && run.summary.termination == Termination::kConverged && at_bound;
    // The next grid continues from this run, not from the best so far: a run whose slot hit
    // its bound may need a longer flight than any before it, and only its own end point
    // moves on (from the best, a short infeasible first run was re-solved unchanged).
    Trajectory next;
    if (regrid)
      next = resample(run.trajectory, slots_for(run.trajectory.duration_s(), f.params.slot_s));
    if (best.trajectory.a.empty() || energy < best_energy)
      best_energy = energy, best = std::move(run);
    if (!regrid) break;
    initial = std::move(next);
  }
  best.summary = total;
  return best;
}

}  // namespace

Refined refine(const Flight& f, const Trajectory& initial, const RunLimits& limits) {
  OptimiserRun run = refine_on_grids(f, initial, limits);
  Refined r;
  r.trajectory = std::move(run.trajectory);
  r.schedule = std::move(run.schedule);
  r.summary = std::move(run.summary);
  r.summary.method = f.solver.method;
  r.evaluation = evaluate_flight(f, r.trajectory, r.schedule);
  return r;
}

double ranked_energy(const Evaluation& e) {
  return e.energy_J +
         (e.feasible ? 0.0
                     : kShortfallPenaltyW * e.duration_s * (1 + e.violations.throughput_relative));
}

PlanStatus status_of(Termination t, bool feasible) {
  if (t == Termination::kCancelled) return PlanStatus::kCancelled;
  if (t == Termination::kTimeLimit) return PlanStatus::kTimeLimit;
  // The solver's verdict is never a proof: only a bound makes a plan infeasible (issue 15).
  if (!feasible) return PlanStatus::kFailed;
  return t == Termination::kConverged ? PlanStatus::kOptimal : PlanStatus::kFeasible;
}

std::string describe_violation(const std::vector<Buoy>& buoys, const Evaluation& e) {
  const Tolerances tol;
  std::ostringstream m;
  for (std::size_t k = 0; k < buoys.size(); ++k) {
    const double need = buoys[k].data_bits, got = e.collected_bits[k];
    if (need > 0 && got < need * (1 - tol.throughput_relative))
      m << "collects " << got << " of " << need << " bits from buoy " << buoys[k].id
        << " (short by " << 100 * (1 - got / need) << " %); ";
  }
  const Violations& v = e.violations;
  if (v.boundary_m > tol.position_m) m << "misses an end point by " << v.boundary_m << " m; ";
  if (v.max_airspeed_mps > tol.velocity_mps)
    m << "exceeds v_max by " << v.max_airspeed_mps << " m/s; ";
  if (v.min_airspeed_mps > tol.velocity_mps)
    m << "flies below V* by " << v.min_airspeed_mps << " m/s; ";
  std::string s = m.str();
  if (s.empty())
    s = "a constraint is violated by " + std::to_string(worst_scaled_violation(v, tol)) +
        " times its tolerance; ";
  return s.substr(0, s.size() - 2);
}

internal::RunLimits limits_for(const SolverOptions& options, const IterationCallback& progress) {
  internal::RunLimits limits;
  limits.max_iterations = options.max_iterations;
  limits.tolerance = options.sca_tolerance;
  limits.start = internal::Clock::now();
  limits.deadline = limits.start + std::chrono::duration_cast<internal::Clock::duration>(
                                       std::chrono::duration<double>(options.time_limit_s));
  limits.progress = &progress;
  return limits;
}

}  // namespace buoyplan
