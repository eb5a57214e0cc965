#include "service/evaluate_request.h"

#include <stdexcept>

#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "service/problem.h"
#include "solver/evaluate.h"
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
    try {
      scenario = *admit_scenario(body["scenario"], limits, "/scenario").scenario;
    } catch (const ProblemError& e) {
      errors.insert(errors.end(), e.errors.begin(), e.errors.end());
    }
  }
  std::optional<api::PlanInput> plan;
  if (body.contains("plan")) {
    const Json& p = body["plan"];
    const Json* points = p.is_object() && p.contains("trajectory") ? &p["trajectory"] : nullptr;
    if (points && points->is_array() &&
        points->size() > static_cast<std::size_t>(limits.max_slots) + 1) {
      errors.push_back({"/plan/trajectory", "",
                        "holds " + std::to_string(points->size()) +
                            " points; this server allows at most " +
                            std::to_string(limits.max_slots + 1) + " (max slots + 1)"});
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
    const Requirements need = requirements(*scenario, plan->laps);
    const Evaluation evaluation = evaluate(need.buoys, scenario->wind, scenario->params,
                                           need.boundary, plan->trajectory, plan->schedule);
    return api::mission_evaluation_to_json(evaluation, plan->laps);
  } catch (const std::invalid_argument& e) {  // shapes the parsers let through
    reject({{"/plan", "", e.what()}});
  }
}

}  // namespace buoyplan::service
