#include "service/admission.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "api/scenario_json.h"
#include "service/job.h"
#include "service/problem.h"
#include "solver/model.h"
#include "solver/number_text.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

const Json* find(const Json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

// Limits visible in the document itself: checked even when the scenario has other errors,
// so that one reply lists everything to fix.
void check_document_limits(const Json& doc, const AdmissionLimits& limits,
                           std::vector<FieldError>& errors) {
  if (const Json* buoys = find(doc, "buoys");
      buoys && buoys->is_array() && buoys->size() > static_cast<std::size_t>(limits.max_buoys))
    errors.push_back({"/buoys", "", "holds " + std::to_string(buoys->size()) +
                                        " buoys; this server accepts at most " +
                                        std::to_string(limits.max_buoys)});
  if (const Json* mission = find(doc, "mission")) {
    if (const Json* laps = find(*mission, "laps");
        laps && laps->is_number() && laps->get<double>() > limits.max_laps)
      errors.push_back({"/mission/laps", "", "must be <= " + std::to_string(limits.max_laps) +
                                                 " (this server's limit)"});
  }
  if (const Json* solver = find(doc, "solver")) {
    if (const Json* t = find(*solver, "time_limit_s");
        t && t->is_number() && t->get<double>() > limits.job_time_limit_s)
      errors.push_back({"/solver/time_limit_s", "",
                        "must be <= " + number_text(limits.job_time_limit_s) +
                            " (this server's time limit of a job)"});
  }
}

// Slots a flight needs at least: its given duration, or the time to collect every bit at
// the best rate any buoy allows (straight above it) and to fly the distance at top speed.
void check_slots(const Json& doc, const Scenario& s, const AdmissionLimits& limits,
                 std::vector<FieldError>& errors) {
  const double slot = s.params.slot_s;
  const Json* mission = find(doc, "mission");
  if (const Json* duration = mission ? find(*mission, "duration_s") : nullptr;
      duration && duration->is_number()) {
    const double slots = std::ceil(duration->get<double>() / slot);
    if (slots > limits.max_slots)
      errors.push_back({"/mission/duration_s", "",
                        "needs " + number_text(slots) + " slots of slot_s = " +
                            number_text(slot) + " s; this server allows at most " +
                            std::to_string(limits.max_slots) +
                            " (shorten the flight or raise /params/slot_s)"});
    return;
  }
  double bits = 0;
  for (const Buoy& b : s.buoys) bits += b.data_bits;
  const double best_rate = rate_at_squared_distance(s.params, 0.0);
  double seconds = best_rate > 0 ? bits / best_rate : 0;
  if (const Json* start = mission ? find(*mission, "start") : nullptr) {
    const Json* end = find(*mission, "end");
    if (start->is_array() && start->size() == 2 && end && end->is_array() && end->size() == 2 &&
        (*start)[0].is_number() && (*start)[1].is_number() && (*end)[0].is_number() &&
        (*end)[1].is_number()) {
      const double dx = (*end)[0].get<double>() - (*start)[0].get<double>();
      const double dy = (*end)[1].get<double>() - (*start)[1].get<double>();
      seconds = std::max(seconds, std::hypot(dx, dy) / (s.params.v_max + s.wind.norm()));
    }
  }
  const double slots = std::ceil(seconds / slot);
  if (slots > limits.max_slots)
    errors.push_back({"/buoys", "",
                      "collecting " + number_text(bits) + " bits takes at least " +
                          number_text(seconds) + " s of flight (best rate " +
                          number_text(best_rate) + " bit/s), i.e. " + number_text(slots) +
                          " slots of " + number_text(slot) + " s; this server allows at most " +
                          std::to_string(limits.max_slots) + " (raise /params/slot_s)"});
}

// Deeper nesting than any valid document has: refused before parsing, since copying or
// printing such a value recurses once per level (a 1 MB body could be 500 000 levels and
// overflow a server thread's stack).
constexpr int kMaxDepth = 64;

// The deepest nesting of arrays and objects in JSON text (brackets inside strings ignored).
int nesting_depth(const std::string& text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > kMaxDepth) break;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

Json parse_body(const std::string& text) {
  if (nesting_depth(text) > kMaxDepth)
    throw ProblemError(ProblemCode::kMalformedJson,
                       "the JSON is nested deeper than " + std::to_string(kMaxDepth) + " levels",
                       {{"", "", "nested deeper than " + std::to_string(kMaxDepth) + " levels"}});
  try {
    return api::parse_json_text(text);
  } catch (const api::InvalidInput& e) {
    std::vector<FieldError> errors;
    for (const api::InputError& x : e.errors) errors.push_back({x.pointer, "", x.message});
    throw ProblemError(ProblemCode::kMalformedJson, e.what(), std::move(errors));
  }
}

AdmittedScenario admit_scenario(const Json& doc, const AdmissionLimits& limits,
                                const std::string& prefix) {
  std::vector<FieldError> errors;
  check_document_limits(doc, limits, errors);
  std::optional<Scenario> scenario;
  try {
    scenario = api::parse_scenario(doc);
  } catch (const api::InvalidInput& e) {
    for (const api::InputError& x : e.errors) errors.push_back({x.pointer, "", x.message});
  } catch (const std::invalid_argument& e) {  // the solver's own check, as the CLI maps it
    const api::InputError x = api::input_error_from_validation(e.what());
    errors.push_back({x.pointer, "", x.message});
  }
  if (scenario && errors.empty()) check_slots(doc, *scenario, limits, errors);
  if (!errors.empty()) {
    for (FieldError& e : errors) e.pointer = prefix + e.pointer;
    const std::string detail =
        std::to_string(errors.size()) + (errors.size() == 1 ? " problem" : " problems") +
        " in the scenario; the first: " + (errors[0].pointer.empty() ? "" : errors[0].pointer + ": ") +
        errors[0].message;
    throw ProblemError(ProblemCode::kValidationFailed, detail, std::move(errors));
  }

  // The worker gets the scenario as sent, with the job's time limit made explicit when the
  // solver's default would exceed it.
  Json canonical = doc;
  if (scenario->solver.time_limit_s > limits.job_time_limit_s)
    canonical["solver"]["time_limit_s"] = limits.job_time_limit_s;
  AdmittedScenario admitted;
  admitted.canonical = canonical.dump(-1, ' ', false, Json::error_handler_t::replace);
  admitted.hash = fingerprint(admitted.canonical);
  return admitted;
}

}  // namespace buoyplan::service
