// A plan document's end of its job: the solve child's plan (worker_pool.cpp) and a fleet
// coordinator's (fleet_coordinator.cpp) become the job's state by the same rules. Pure.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "service/jobs/job.h"
#include "service/jobs/job_manager.h"

namespace buoyplan::service {

// The plan a solve wrote: parsed, then stored compact.
struct ParsedPlan {
  std::shared_ptr<const std::string> text;
  std::string status;
  std::string message;
  std::optional<double> energy_J;
};
// nullopt when the text is not a plan document (no "status").
std::optional<ParsedPlan> parse_plan_output(const std::string& output);

// The end of a job we stopped (why: kCancel, kShutdown or kTimeLimit): cancelled, or failed
// time_limit (the server's limit of a job, job_time_limit_s).
Outcome stopped_outcome(StopReason why, double job_time_limit_s);

// The end of a job whose solve returned `plan`: found (a plan was found: optimal, feasible,
// time_limit) succeeded; a stop we asked for (why) as stopped_outcome; a plan cancelled
// without our asking is internal; else failed, infeasible only with a proof, no_plan_found
// without one. The plan is kept with every end.
Outcome plan_outcome(const ParsedPlan& plan, bool found, StopReason why, double job_time_limit_s);

}  // namespace buoyplan::service
