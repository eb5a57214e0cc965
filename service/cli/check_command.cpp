// `buoyplan check SCENARIO.json PLAN.json`: the plan judged by the one evaluator.
#include "api/fleet_check.h"
#include "api/plan_json.h"
#include "service/cli/command.h"
#include "solver/risk.h"   // risk_as_flown: the same risk as POST /v1/evaluate's
#include "solver/solve.h"  // evaluate_mission: the one evaluator, over every lap

namespace buoyplan::service {

// Both files are labelled in error lines: a pointer alone would not say which file it is in.
int check_command(const std::vector<std::string>& args, const Io& io) {
  for (const std::string& arg : args)
    if (is_option(arg)) throw UsageError("unknown option " + arg + " for check");
  if (args.size() != 2) throw UsageError("check needs SCENARIO and PLAN files");
  if (args[0] == kStandardInput && args[1] == kStandardInput)
    throw UsageError("only one file can be read from stdin");

  const auto scenario = load(args[0], args[0], io, api::parse_scenario);
  if (!scenario) return kExitBadInput;
  if (std::holds_alternative<FleetMission>(scenario->mission)) {
    const auto verdict = load(args[1], args[1], io, [&](const api::Json& j) {
      return api::check_fleet_plan(*scenario, j);
    });
    if (!verdict) return kExitBadInput;
    Output(std::string(), io.out).write(*verdict);
    return (*verdict)["feasible"].get<bool>() ? kExitOk : kExitInfeasible;
  }
  const auto plan = load(args[1], args[1], io, [&](const api::Json& j) {
    return api::parse_plan(j, scenario->buoys.size());
  });
  if (!plan) return kExitBadInput;
  const MissionEvaluation verdict = evaluate_mission(*scenario, *plan);
  api::Json out = api::mission_evaluation_to_json(verdict, plan->laps);
  if (const std::optional<Risk> risk = risk_as_flown(*scenario, *plan))
    out["risk"] = api::risk_to_json(*risk);
  Output(std::string(), io.out).write(out);
  return verdict.total.feasible ? kExitOk : kExitInfeasible;
}

}  // namespace buoyplan::service
