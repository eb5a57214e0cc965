#include "solver/internal/sca.h"

#include <cmath>
#include <limits>

#include "solver/evaluate.h"
#include "solver/internal/sca_subproblem.h"
#include "solver/schedule_lp.h"

namespace buoyplan::internal {
namespace {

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

OptimiserRun run_sca(FlightSetup setup, const RunLimits& limits) {
  OptimiserRun run;
  Summary& sum = run.summary;
  sum.method = Method::kSca;
  run.best_energy_J = std::numeric_limits<double>::infinity();
  Trajectory current = setup.initial;
  double previous_bound = std::numeric_limits<double>::infinity();
  sum.termination = Termination::kIterationLimit;
  for (int it = 1; it <= limits.max_iterations; ++it) {
    const ScheduleResult lp = schedule_lp(setup.buoys, setup.params, current);
    setup.initial = current;
    setup.schedule = lp.schedule;
    const ScaSubproblem sub(setup);
    Summary inner;
    inner.method = Method::kSca;
    const IpoptOutcome out = run_ipopt(sub, settings_for(limits, "sca", &inner));
    sum.inner_iterations += inner.inner_iterations;
    sum.ipopt_solves += 2;  // the LP and the subproblem
    sum.raw_status = out.raw_status;
    if (out.termination != Termination::kConverged || out.x.empty()) {
      sum.termination =
          out.termination == Termination::kConverged ? Termination::kFailure : out.termination;
      sum.message = "SCA subproblem " + std::to_string(it) + " ended: " + out.raw_status;
      break;
    }
    current = sub.trajectory_of(out.x);
    const Evaluation e =
        evaluate(setup.buoys, setup.wind, setup.params, setup.boundary, current, lp.schedule);
    const double gap = shortfall(setup.buoys, e);
    sum.iterations = it;
    sum.energy_history.push_back(e.energy_J);
    if (better(e.energy_J, gap, run.best_energy_J, run.best_shortfall)) {
      run.trajectory = current;
      run.schedule = lp.schedule;
      run.best_energy_J = e.energy_J;
      run.best_shortfall = gap;
    }
    IterationSummary step;
    step.phase = "sca";
    step.iteration = it;
    step.objective = out.objective;
    step.infeasibility = sub.shortfall_of(out.x);
    step.energy_J = e.energy_J;
    step.best_energy_J = run.best_energy_J;
    step.elapsed_s = seconds_since(limits.start);
    sum.records.push_back(step);
    if (!report(limits, step)) {
      sum.termination = Termination::kCancelled;
      break;
    }
    if (std::abs(previous_bound - out.objective) <= limits.tolerance * std::abs(out.objective)) {
      sum.termination = Termination::kConverged;
      break;
    }
    previous_bound = out.objective;
  }
  if (run.trajectory.a.empty()) {  // no step succeeded: return the starting point
    run.trajectory = setup.initial;
    run.schedule = schedule_lp(setup.buoys, setup.params, setup.initial).schedule;
    run.best_energy_J = std::numeric_limits<double>::quiet_NaN();
  }
  return run;
}

}  // namespace buoyplan::internal
