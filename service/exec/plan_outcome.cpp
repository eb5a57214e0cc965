#include "service/exec/plan_outcome.h"

#include <nlohmann/json.hpp>

#include "solver/number_text.h"

namespace buoyplan::service {

std::optional<ParsedPlan> parse_plan_output(const std::string& output) {
  const nlohmann::json plan = nlohmann::json::parse(output, nullptr, false);
  if (!plan.is_object() || !plan.contains("status") || !plan["status"].is_string())
    return std::nullopt;
  ParsedPlan p;
  p.status = plan["status"].get<std::string>();
  if (plan.contains("message") && plan["message"].is_string())
    p.message = plan["message"].get<std::string>();
  if (plan.contains("energy_J") && plan["energy_J"].is_number())
    p.energy_J = plan["energy_J"].get<double>();
  p.text = std::make_shared<const std::string>(
      plan.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  return p;
}

Outcome stopped_outcome(StopReason why, double job_time_limit_s) {
  Outcome o;
  if (why == StopReason::kTimeLimit) {
    o.state = JobState::kFailed;
    o.error = JobError{kJobErrorTimeLimit, "the solve exceeded this server's time limit of " +
                                               number_text(job_time_limit_s) + " s"};
  } else {
    o.state = JobState::kCancelled;
    o.error = why == StopReason::kShutdown
                  ? JobError{kJobErrorShutdown, "cancelled: the server shut down"}
                  : JobError{kJobErrorCancelled, "cancelled by request"};
  }
  return o;
}

Outcome plan_outcome(const ParsedPlan& plan, bool found, StopReason why, double job_time_limit_s) {
  Outcome o;
  if (found) {
    o.state = JobState::kSucceeded;
  } else if (why != StopReason::kNone) {
    o = stopped_outcome(why, job_time_limit_s);
  } else if (plan.status == "cancelled") {  // nobody asked: a signal from outside
    o.error = JobError{kJobErrorInternal, "the worker stopped without being asked"};
  } else {
    // Only a proof makes a job infeasible; a solver that found nothing says so (issue 15).
    o.error = JobError{plan.status == "infeasible" ? kJobErrorInfeasible : kJobErrorNoPlanFound,
                       plan.message.empty() ? "no feasible plan was found" : plan.message};
  }
  o.result = plan.text;
  o.plan_status = plan.status;
  o.energy_J = plan.energy_J;
  return o;
}

}  // namespace buoyplan::service
