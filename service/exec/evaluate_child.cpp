#include "service/exec/evaluate_child.h"

#include <chrono>
#include <iostream>
#include <iterator>
#include <optional>
#include <stdexcept>

#include "service/exec/child_process.h"
#include "service/exec/child_protocol.h"
#include "service/exec/evaluate_request.h"
#include "service/app/log.h"
#include "service/http/problem.h"

namespace buoyplan::service {

using Json = nlohmann::json;

int evaluate_request_command(const std::vector<std::string>& args, std::istream& in,
                             std::ostream& out) {
  if (args.size() != 1)
    throw std::invalid_argument(std::string(kEvaluateRequestCommand) + " needs LIMITS-JSON");
  const AdmissionLimits limits = limits_from_json(Json::parse(args[0]));
  const std::string body{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  Json answer;
  try {
    answer = {{"evaluation", evaluate_request(parse_body(body), limits)}};
  } catch (const ProblemError& e) {
    answer = {{"problem", problem_json(e, "", "")}};
  }
  out << answer.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
  return 0;
}

namespace {

[[noreturn]] void child_failed(const ChildExit& exit, const std::string& why) {
  log::error("evaluate_child_failed", {{"why", why},
                                       {"exit_code", exit.exit_code},
                                       {"signal", exit.signal},
                                       {"killed", exit.killed}});
  throw ProblemError(ProblemCode::kInternal, "the evaluation failed: " + why);
}

}  // namespace

Json evaluate_in_child(const std::string& body, const AdmissionLimits& limits,
                       const EvaluateChild& child) {
  ChildSpec spec;
  spec.path = child.executable;
  spec.argv = evaluate_child_argv(limits);
  spec.input = body;
  spec.max_output_bytes = 1 << 20;  // an evaluation, or at most 100 errors
  spec.memory_limit_bytes = child.memory_limit_bytes;
  spec.kill_grace_s = 0.5;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(child.time_limit_s));
  ChildHooks hooks;
  hooks.should_stop = [&] { return std::chrono::steady_clock::now() >= deadline; };
  const ChildExit exit = run_child(spec, hooks);
  if (!exit.spawned) child_failed(exit, "no child process: " + exit.spawn_error);
  if (!exit.exited || exit.exit_code != 0 || exit.output_truncated)
    child_failed(exit, exit.terminated ? "it ran past " + std::to_string(child.time_limit_s) + " s"
                                       : "the child process did not end normally");
  const Json answer = Json::parse(exit.output, nullptr, false);
  if (answer.is_object() && answer.contains("evaluation")) return answer["evaluation"];
  if (answer.is_object() && answer.contains("problem"))
    if (std::optional<ProblemError> problem = problem_from_json(answer["problem"])) throw *problem;
  child_failed(exit, "the child's answer is not an evaluation");
}

}  // namespace buoyplan::service
