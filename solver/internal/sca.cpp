#include "solver/internal/sca.h"

#include <cmath>
#include <limits>

#include "solver/evaluate.h"
#include "solver/internal/sca_subproblem.h"
#include "solver/schedule_lp.h"

namespace buoyplan::internal {
namespace {

// Ipopt's tolerance (scaled) on a subproblem, looser than nlp's 1e-8: a step only has to lower
// the bound, and its end is feasible to constr_viol_tol whatever this is. Measured on the
// 600 Mbit chain flight: 1e-8 and 1e-7 took 693 Ipopt iterations over the 48 steps, 1e-6 571
// (1e-5 and 1e-4 as many), for the same plan.
constexpr double kSubproblemTolerance = 1e-6;

double shortfall(const std::vector<Buoy>& buoys, const Evaluation& e) {
  double worst = 0;
  for (std::size_t k = 0; k < buoys.size(); ++k)
    if (buoys[k].data_bits > 0)
      worst = std::max(worst, 1 - e.collected_bits[k] / buoys[k].data_bits);
  return worst;
}

// Feasible beats infeasible; then less energy, or less shortfall.
bool better(double energy, double gap, double best_energy, double best_gap) {
  const double tol = Tolerances{}.throughput_relative;
  if ((gap <= tol) != (best_gap <= tol)) return gap <= tol;
  return gap <= tol ? energy < best_energy : gap < best_gap;
}

}  // namespace

bool report(const RunLimits& limits, const IterationSummary& it) {
  return !limits.progress || !*limits.progress || (*limits.progress)(it);
}

IpoptSettings settings_for(const RunLimits& limits, const char* phase, Summary* summary) {
  IpoptSettings s;
  s.deadline = limits.deadline;
  s.on_iteration = [=](IterationSummary it) {
    it.phase = phase;
    it.elapsed_s = seconds_since(limits.start);
    summary->inner_iterations++;
    if (summary->method == Method::kNlp) summary->records.push_back(it);
    return report(limits, it);
  };
  return s;
}

namespace {

IterationSummary step_record(int it, double bound, double shortfall, double energy,
                             double best_energy, const RunLimits& limits) {
  IterationSummary step;
  step.phase = "sca";
  step.iteration = it;
  step.objective = bound;
  step.infeasibility = shortfall;
  step.energy_J = energy;
  step.best_energy_J = best_energy;
  step.elapsed_s = seconds_since(limits.start);
  return step;
}

}  // namespace

OptimiserRun run_sca(FlightSetup setup, const RunLimits& limits) {
  OptimiserRun run;
  Summary& sum = run.summary;
  sum.method = Method::kSca;
  run.best_energy_J = std::numeric_limits<double>::infinity();
  Trajectory current = setup.initial;
  double bound = std::numeric_limits<double>::infinity();  // of the accepted iterate
  Multipliers warm;  // of the last accepted subproblem, to warm-start the next one
  double best_feasible_J = IterationSummary::kUnknown;  // what the reports call best
  sum.termination = Termination::kIterationLimit;
  for (int it = 1; it <= limits.max_iterations; ++it) {
    const ScheduleResult lp = schedule_lp(setup.buoys, setup.params, current, limits.deadline);
    setup.initial = current;
    setup.schedule = lp.schedule;
    const ScaSubproblem sub(setup);
    Summary inner;
    inner.method = Method::kSca;
    IpoptSettings settings = settings_for(limits, "sca", &inner);
    settings.warm_start = &warm;
    settings.tol = kSubproblemTolerance;
    const IpoptOutcome out = run_ipopt(sub, settings);
    sum.inner_iterations += inner.inner_iterations;
    sum.ipopt_solves += 2;  // the LP and the subproblem
    sum.raw_status = out.raw_status;
    sum.iterations = it;
    if (out.termination != Termination::kConverged || out.x.empty()) {
      sum.termination =
          out.termination == Termination::kConverged ? Termination::kFailure : out.termination;
      sum.message = "SCA subproblem " + std::to_string(it) + " ended: " + out.raw_status;
      break;
    }
    // Every accepted iterate is feasible for the next subproblem and its bound is at most
    // the last one: a step must end below it (the first start may be infeasible).
    const bool lowers = out.objective < bound;
    const bool free_slot = setup.slot_lo < setup.slot_hi;
    if (!lowers && !free_slot) {  // a convex step that cannot lower the bound: converged
      sum.termination = Termination::kConverged;
      break;
    }
    if (!lowers) {
      // With h free the step is not convex and went uphill: keep the bound (the method's
      // guarantee) and go on with the slot fixed, where every step is convex.
      setup.slot_lo = setup.slot_hi = current.slot_s;
      warm = Multipliers{};
      continue;
    }
    const double previous_bound = bound;
    bound = out.objective;
    warm = out.multipliers;
    current = sub.trajectory_of(out.x);
    Schedule schedule = lp.schedule;  // the LP's shares of the new slot length
    schedule.tau *= current.slot_s / setup.initial.slot_s;
    const Evaluation e =
        evaluate(setup.buoys, setup.wind, setup.params, setup.boundary, current, schedule);
    const double gap = shortfall(setup.buoys, e);
    sum.energy_history.push_back(e.energy_J);
    if (e.feasible) best_feasible_J = std::fmin(best_feasible_J, e.energy_J);
    if (better(e.energy_J, gap, run.best_energy_J, run.best_shortfall)) {
      run.trajectory = current;
      run.schedule = schedule;
      run.best_energy_J = e.energy_J;
      run.best_shortfall = gap;
    }
    const IterationSummary step =
        step_record(it, bound, sub.shortfall_of(out.x), e.energy_J, best_feasible_J, limits);
    sum.records.push_back(step);
    // Reported as the subproblem's last Ipopt iteration, which the job's count goes on
    // from (ProgressRelay); the step's own number stays in the records.
    IterationSummary reported = step;
    reported.iteration = out.iterations;
    if (!report(limits, reported)) {
      sum.termination = Termination::kCancelled;
      break;
    }
    // Stop on the relative decrease of the bound.
    if (previous_bound - bound <= limits.tolerance * std::abs(bound)) {
      sum.termination = Termination::kConverged;
      break;
    }
  }
  if (run.trajectory.a.empty()) {  // no step succeeded: return the starting point
    run.trajectory = current;
    run.schedule = schedule_lp(setup.buoys, setup.params, current, limits.deadline).schedule;
    run.best_energy_J = std::numeric_limits<double>::quiet_NaN();
  }
  return run;
}

}  // namespace buoyplan::internal
