// POST /v1/evaluate: a scenario plus a trajectory and schedule (a plan, perhaps edited by
// hand) judged by the one evaluator. Synchronous and in-process: the evaluator does not use
// Ipopt. No HTTP and no Eigen in this header.
#pragma once

#include <nlohmann/json.hpp>

#include "service/jobs/admission.h"

namespace buoyplan::service {

// body: {"scenario": Scenario, "plan": {"slot_s", "trajectory", "schedule", ...}}; other
// members of the plan (a whole plan document from GET /result) are ignored.
// Returns the evaluation: energy_J, collected_bits, violations, lower_bound_J, duration_s,
// feasible. Throws ProblemError validation-failed with every bad field, pointers from the
// body's root (/scenario/buoys/0/position, /plan/trajectory/3/vx).
nlohmann::json evaluate_request(const nlohmann::json& body, const AdmissionLimits& limits);

}  // namespace buoyplan::service
