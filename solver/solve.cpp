#include "solver/solve.h"

#include <stdexcept>

#include "solver/cyclical.h"
#include "solver/evaluate.h"
#include "solver/fleet.h"
#include "solver/progress.h"
#include "solver/risk.h"
#include "solver/risk_bounded.h"
#include "solver/tour.h"
#include "solver/transit.h"

namespace buoyplan {

const std::vector<MissionModule>& mission_modules() {
  static const std::vector<MissionModule> modules = {transit_module(), cyclical_module(),
                                                     tour_module(), fleet_module()};
  return modules;
}

const MissionModule& mission_module(std::size_t index) {
  for (const MissionModule& m : mission_modules())
    if (m.index == index) return m;
  throw std::logic_error("no module for a mission type");
}

namespace {

// Draws between two progress reports of the risk phase: each report is a line a server's
// child prints, so not one per draw; a cancel is heard at the next report.
constexpr int kRiskDrawsPerReport = 100;

// A plan of a scenario with wind uncertainty carries its risk as flown, when it has a
// trajectory to fly and was not cancelled. A cancel heard while the draws are flown leaves
// the plan without risk, cancelled.
void attach_risk(const Scenario& sc, Plan& plan, const IterationCallback& job) {
  const FlownPlan flown = flown_plan(plan);
  if (!carries_risk(sc, flown) || plan.status == PlanStatus::kCancelled) return;
  const auto keep_going = [&job](int done) {
    return done % kRiskDrawsPerReport != 0 ||
           job(IterationSummary::of_phase("risk", done, IterationSummary::kUnknown, 0));
  };
  plan.risk = risk_as_flown(sc, flown, keep_going);
  if (plan.risk) return;
  plan.status = PlanStatus::kCancelled;
  plan.message = "cancelled while its risk was measured";
}

}  // namespace

Plan solve(const Scenario& scenario, const IterationCallback& progress) {
  ProgressRelay relay(progress);
  const IterationCallback job = relay.callback();
  const MissionModule& module = mission_module(scenario.mission);
  Plan plan = scenario.solver.risk.max_probability
                  ? solve_risk_bounded(scenario, job, module.solve)
                  : module.solve(scenario, job);
  if (!plan.risk) attach_risk(scenario, plan, job);
  relay.finish(plan);
  return plan;
}

BadFields validate_scenario(const Scenario& scenario) {
  return mission_module(scenario.mission).validate(scenario);
}

ResourceEstimate estimate_resources(const Scenario& scenario) {
  return mission_module(scenario.mission).estimate(scenario);
}

std::optional<int> stated_laps(const Scenario& scenario) {
  return mission_module(scenario.mission).stated_laps(scenario);
}

Requirements requirements(const Scenario& scenario, int laps) {
  return mission_module(scenario.mission).requirements(scenario, laps);
}

namespace {

// The verdict on an entry leg the plan does not fly: it misses the start by the whole leg.
Evaluation unflown_entry(const Requirements& need, const Trajectory& lap) {
  Evaluation e;
  e.collected_bits.assign(need.buoys.size(), 0.0);
  e.violations.boundary_m = (*need.boundary.start - lap.q.front()).norm();
  return e;
}

}  // namespace

MissionEvaluation evaluate_mission(const Scenario& sc, const FlownPlan& plan) {
  const Requirements need = requirements(sc, plan.laps);
  MissionEvaluation out;
  out.main =
      evaluate(need.buoys, sc.wind, sc.params, need.boundary, plan.trajectory, plan.schedule);
  const std::optional<Requirements> entry =
      mission_module(sc.mission).entry_requirements(sc, plan.trajectory);
  if (entry && plan.entry)
    out.entry = evaluate(entry->buoys, sc.wind, sc.params, entry->boundary, *plan.entry,
                         plan.entry_schedule);
  else if (needs_entry(entry, plan.trajectory))
    out.entry = unflown_entry(*entry, plan.trajectory);
  std::vector<FlownPart> parts;
  if (out.entry) parts.push_back({*out.entry, 1});
  parts.push_back({out.main, plan.laps});
  out.total = sum_of_parts(sc.buoys, parts);
  return out;
}

}  // namespace buoyplan
