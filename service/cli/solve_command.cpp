// `buoyplan solve SCENARIO.json [-o PLAN.json] [--progress]`: also the service's solve child
// (service/exec/child_protocol.h), whose stop rules child_side.h keeps.
#include <optional>

#include "api/geo.h"
#include "api/plan_json.h"
#include "service/cli/command.h"
#include "service/exec/child_side.h"
#include "solver/number_text.h"
#include "solver/solve.h"

namespace buoyplan::service {
namespace {

struct SolveArgs {
  std::string scenario_path;
  std::string output_path;
  bool progress = false;
};

SolveArgs parse_solve_args(const std::vector<std::string>& args) {
  SolveArgs parsed;
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "-o" || arg == "--output") {
      if (i + 1 == args.size()) throw UsageError(arg + " needs a file name");
      parsed.output_path = args[++i];
    } else if (arg == kProgressOption) {
      parsed.progress = true;
    } else if (is_option(arg)) {
      throw UsageError("unknown option " + arg + " for solve");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 1) throw UsageError("solve needs exactly one SCENARIO file");
  parsed.scenario_path = positional[0];
  return parsed;
}

// The scenario with its GPS origin and start time, if any: the plan echoes them for the
// map formats and the clock times.
struct LoadedScenario {
  Scenario scenario;
  std::optional<api::GeoOrigin> origin;
  std::optional<api::UtcTime> start_time;
};

LoadedScenario parse_with_echoes(const api::Json& document) {
  return {api::parse_scenario(document), api::parse_origin(document),
          api::parse_start_time(document)};
}

}  // namespace

int solve_command(const std::vector<std::string>& args, const Io& io) {
  const SolveArgs parsed = parse_solve_args(args);
  const auto loaded = load(parsed.scenario_path, "", io, parse_with_echoes);
  if (!loaded) return kExitBadInput;
  Output output(parsed.output_path, io.out);
  const auto write = [&](const Plan& plan) {
    output.write(api::plan_to_json(plan, loaded->scenario, loaded->origin, loaded->start_time));
  };
  const StopOnSignal stop_on_signal;
  SolveWatch watch(io.err, parsed.progress, [&] {
    Plan cancelled;
    cancelled.params = loaded->scenario.params;
    cancelled.status = PlanStatus::kCancelled;
    cancelled.message = "cancelled inside a solver step that did not return within " +
                        number_text(kChildStopGraceS) + " s; no plan is kept";
    cancelled.summary.termination = Termination::kCancelled;
    write(cancelled);
  });
  const Plan plan = solve(loaded->scenario, watch.callback());
  watch.solved();
  write(plan);
  return plan_found(plan.status) ? kExitOk : kExitInfeasible;
}

}  // namespace buoyplan::service
