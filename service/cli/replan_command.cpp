// `buoyplan replan SCENARIO.json PLAN.json STATE.json [--format FMT]`: the rest of a cyclical
// mission from the aircraft's state and the measured wind (solver/replan.h), as
// POST /v1/jobs/{id}/replan answers it, in any format of `buoyplan render`.
#include <chrono>

#include "api/output_formats.h"
#include "api/replan_json.h"
#include "service/cli/command.h"
#include "solver/replan.h"

namespace buoyplan::service {
namespace {

struct ReplanArgs {
  std::string scenario, plan, state;
  const api::OutputFormat* format = &api::output_formats().front();  // the plan document
};

ReplanArgs parse_args(const std::vector<std::string>& args) {
  ReplanArgs out;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--format" && i + 1 < args.size()) {
      out.format = api::find_output_format(args[++i]);
      if (!out.format) throw UsageError("--format must be " + api::output_format_names());
    } else if (is_option(a)) {
      throw UsageError("unknown option " + a + " for replan (or it lacks its value)");
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 3) throw UsageError("replan needs SCENARIO, PLAN and STATE files");
  int from_stdin = 0;
  for (const std::string& file : files) from_stdin += file == kStandardInput;
  if (from_stdin > 1) throw UsageError("only one file can be read from stdin");
  out.scenario = files[0], out.plan = files[1], out.state = files[2];
  return out;
}

}  // namespace

int replan_command(const std::vector<std::string>& arg_list, const Io& io) {
  // The deadline is the caller's: it counts from the command's start, reading included.
  const auto start = std::chrono::steady_clock::now();
  const ReplanArgs args = parse_args(arg_list);
  const auto scenario = load(args.scenario, args.scenario, io, api::parse_scenario);
  if (!scenario) return kExitBadInput;
  const auto plan = load(args.plan, args.plan, io, [&](const api::Json& j) {
    return std::make_pair(j, api::parse_plan(j, scenario->buoys.size()));
  });
  if (!plan) return kExitBadInput;
  const auto input = load(args.state, args.state, io, [&](const api::Json& j) {
    return api::parse_replan_request(j, *scenario, plan->first);
  });
  if (!input) return kExitBadInput;

  const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double, std::milli>(input->deadline_ms));
  Replan rest;
  try {
    rest = replan(*scenario, plan->second, input->request, deadline);
  } catch (const InvalidScenario& e) {  // what only the plan shows (a mission not cyclical)
    std::vector<api::InputError> errors;
    for (const BadField& error : e.errors) errors.push_back(api::input_error(error));
    print_input_errors(io.err, api::InvalidInput(errors), args.plan);
    return kExitBadInput;
  }
  const api::Json answer = api::replan_to_json(rest, *input, plan->first);
  try {
    io.out << args.format->render(answer, api::WaypointOptions()).body;
  } catch (const api::NothingToFly& e) {
    io.err << "error: " << api::kNoFlightPointer << ": " << e.what() << "\n";
    return kExitInfeasible;
  }
  return plan_found(rest.plan.status) ? kExitOk : kExitInfeasible;
}

}  // namespace buoyplan::service
