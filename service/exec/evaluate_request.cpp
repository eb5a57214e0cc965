#include "service/exec/evaluate_request.h"

#include <stdexcept>

#include "api/fleet_check.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "service/http/problem.h"
#include "solver/evaluate.h"
#include "solver/risk.h"
#include "solver/solve.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

[[noreturn]] void reject(std::vector<FieldError> errors) {
  const std::string detail =
      std::to_string(errors.size()) + (errors.size() == 1 ? " problem" : " problems") +
      " in the request; the first: " + errors[0].pointer + ": " + errors[0].message;
  throw ProblemError(ProblemCode::kValidationFailed, detail, std::move(errors));
}

// The plan's arrays against this server's limits, before any of them is read: the
// evaluator's work and memory grow with points x buoys.
std::vector<FieldError> oversized_plan(const Json& plan, const AdmissionLimits& limits) {
  std::vector<FieldError> errors;
  auto check = [&](const Json* array, std::size_t most, const std::string& pointer,
                   const char* what, const char* limit) {
    if (array && array->is_array() && array->size() > most)
      errors.push_back({pointer, "",
                        "holds " + std::to_string(array->size()) + " " + what +
                            "; this server allows at most " + std::to_string(most) + " (" + limit +
                            ")"});
  };
  if (!plan.is_object()) return errors;
  const auto slots = static_cast<std::size_t>(limits.max_slots);
  const Json* points = plan.contains("trajectory") ? &plan["trajectory"] : nullptr;
  const Json* rows = plan.contains("schedule") ? &plan["schedule"] : nullptr;
  check(points, slots + 1, "/plan/trajectory", "points", "max slots + 1");
  check(rows, slots, "/plan/schedule", "rows", "max slots");
  if (rows && rows->is_array() && !rows->empty())
    check(&(*rows)[0], static_cast<std::size_t>(limits.max_buoys), "/plan/schedule/0", "entries",
          "max buoys");
  return errors;
}

// The scenario against the size rules of a POST /v1/jobs body (--max-buoys, --max-json-values),
// so that both refuse the same scenarios, with the same one error.
std::vector<FieldError> oversized_scenario(const Json& scenario, const AdmissionLimits& limits) {
  try {
    parse_scenario_body(scenario.dump(), limits);
  } catch (const ProblemError& e) {
    std::vector<FieldError> errors = e.errors;
    for (FieldError& error : errors) error.pointer = "/scenario" + error.pointer;
    return errors;
  }
  return {};
}

}  // namespace

Json evaluate_request(const Json& body, const AdmissionLimits& limits) {
  std::vector<FieldError> errors;
  if (!body.is_object()) reject({{"", "", "the document must be an object"}});
  for (const auto& item : body.items())
    if (item.key() != "scenario" && item.key() != "plan")
      errors.push_back({(api::Pointer() / item.key()).to_string(), "",
                        "unknown key (expected one of: scenario, plan)"});
  if (!body.contains("scenario")) errors.push_back({"/scenario", "", "is required"});
  if (!body.contains("plan")) errors.push_back({"/plan", "", "is required"});

  std::optional<Scenario> scenario;
  if (body.contains("scenario")) {
    const std::vector<FieldError> too_large = oversized_scenario(body["scenario"], limits);
    if (!too_large.empty()) {
      errors.insert(errors.end(), too_large.begin(), too_large.end());
    } else {
      try {
        scenario = *admit_scenario(body["scenario"], limits, "/scenario").scenario;
      } catch (const ProblemError& e) {
        errors.insert(errors.end(), e.errors.begin(), e.errors.end());
      }
    }
  }
  if (scenario && std::holds_alternative<FleetMission>(scenario->mission) && errors.empty()) {
    // A fleet's plan is each aircraft's, judged against its own tour (api/fleet_check.h).
    const std::vector<FieldError> too_large = oversized_plan(body["plan"], limits);
    if (!too_large.empty()) reject(too_large);
    try {
      return api::check_fleet_plan(*scenario, body["plan"]);
    } catch (const api::InvalidInput& e) {
      reject(field_errors(e.errors, "/plan"));
    }
  }
  std::optional<FlownPlan> plan;
  if (body.contains("plan")) {
    const Json& p = body["plan"];
    const std::vector<FieldError> too_large = oversized_plan(p, limits);
    if (!too_large.empty()) {
      errors.insert(errors.end(), too_large.begin(), too_large.end());
    } else {
      try {
        // Without a valid scenario the buoy count is unknown: shapes are checked on their own.
        plan = api::parse_plan(
            p, scenario ? scenario->buoys.size()
                        : (p.is_object() && p.contains("schedule") && p["schedule"].is_array() &&
                                   !p["schedule"].empty() && p["schedule"][0].is_array()
                               ? p["schedule"][0].size()
                               : 0));
      } catch (const api::InvalidInput& e) {
        const std::vector<FieldError> found = field_errors(e.errors, "/plan");
        errors.insert(errors.end(), found.begin(), found.end());
      }
    }
  }
  if (!errors.empty()) reject(std::move(errors));

  try {
    // As `buoyplan check` does: a cyclical plan's trajectory is one lap of plan.laps.
    Json out = api::mission_evaluation_to_json(evaluate_mission(*scenario, *plan), plan->laps);
    if (const std::optional<Risk> risk = risk_as_flown(*scenario, *plan))
      out["risk"] = api::risk_to_json(*risk);
    return out;
  } catch (const std::invalid_argument& e) {  // shapes the parsers let through
    reject({{"/plan", "", e.what()}});
  }
}

}  // namespace buoyplan::service
