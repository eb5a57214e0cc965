#include "service/jobs/admission.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "api/json_scan.h"
#include "api/scenario_json.h"
#include "service/jobs/job.h"
#include "service/http/problem.h"
#include "solver/number_text.h"
#include "solver/solve.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

FieldError too_many_buoys(std::size_t buoys, const AdmissionLimits& limits) {
  return {"/buoys", "",
          "holds " + std::to_string(buoys) + " buoys; this server accepts at most " +
              std::to_string(limits.max_buoys) + " (--max-buoys)"};
}

// Limits on what the scenario states itself: checked even when other fields are bad, so
// that one reply lists everything to fix. A field that was itself bad keeps its default.
void check_stated_limits(const Scenario& s, const AdmissionLimits& limits,
                         std::vector<FieldError>& errors) {
  if (s.buoys.size() > static_cast<std::size_t>(limits.max_buoys))
    errors.push_back(too_many_buoys(s.buoys.size(), limits));
  if (const std::optional<int> laps = stated_laps(s); laps && *laps > limits.max_laps)
    errors.push_back({"/mission/laps", "",
                      "must be <= " + std::to_string(limits.max_laps) + " (this server's limit)"});
  if (s.solver.max_slots > limits.max_slots)
    errors.push_back(
        {"/solver/max_slots", "",
         "must be <= " + std::to_string(limits.max_slots) + " (this server's --max-slots)"});
  if (s.solver.risk.samples > limits.max_risk_samples)
    errors.push_back({"/solver/risk/samples", "",
                      "must be <= " + std::to_string(limits.max_risk_samples) +
                          " (this server's --max-risk-samples)"});
  if (s.solver.time_limit_s > limits.job_time_limit_s)
    errors.push_back({"/solver/time_limit_s", "",
                      "must be <= " + number_text(limits.job_time_limit_s) +
                          " (this server's time limit of a job)"});
}

// The longest grid one optimisation of a valid scenario runs over, and its memory.
void check_demand(const Scenario& s, const AdmissionLimits& limits,
                  std::vector<FieldError>& errors) {
  const ResourceEstimate need = estimate_resources(s);
  const std::string pointer = api::input_error({need.slots_field, ""}).pointer;
  const double slot = s.params.slot_s;
  const std::string allowed = "; this server allows at most " + std::to_string(limits.max_slots);
  if (need.slots > limits.max_slots && need.slots_field.back() == "duration_s") {
    errors.push_back({pointer, "",
                      "needs " + number_text(need.slots) +
                          " slots of slot_s = " + number_text(slot) + " s" + allowed +
                          " (shorten the flight or raise /params/slot_s)"});
  } else if (need.slots > limits.max_slots && need.flight_s <= need.data_s) {
    errors.push_back({pointer, "",
                      "collecting " + number_text(need.data_bits) + " bits takes at least " +
                          number_text(need.flight_s) + " s of flight (best rate " +
                          number_text(need.best_rate) + " bit/s), i.e. " + number_text(need.slots) +
                          " slots of " + number_text(slot) + " s" + allowed +
                          " (raise /params/slot_s)"});
  } else if (need.slots > limits.max_slots) {
    errors.push_back(
        {pointer, "",
         "one flight of this mission (a line, lap or leg) is " + number_text(need.distance_m) +
             " m long: at least " + number_text(need.flight_s) + " s at top speed, i.e. " +
             number_text(need.slots) + " slots of " + number_text(slot) + " s" + allowed +
             " (bring the buoys closer, or raise "
             "/params/slot_s)"});
  }
  if (limits.max_memory_bytes > 0 && need.memory_bytes > limits.max_memory_bytes)
    errors.push_back({pointer, "",
                      "needs about " + number_text(need.memory_bytes / 1048576) +
                          " MiB to solve; this server allows " +
                          number_text(limits.max_memory_bytes / 1048576) + " MiB"});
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
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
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

std::size_t utf8_chars(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

// Every string value and key longer than the limit, at its pointer (a key at its object).
void check_string_lengths(const Json& j, const api::Pointer& at, std::size_t limit,
                          std::vector<FieldError>& errors) {
  const std::string most =
      "; this server accepts at most " + std::to_string(limit) + " characters (--max-string-chars)";
  if (j.is_string()) {
    if (const std::size_t n = utf8_chars(j.get_ref<const std::string&>()); n > limit)
      errors.push_back({at.to_string(), "", "is a string of " + std::to_string(n) + most});
  } else if (j.is_object()) {
    for (const auto& item : j.items()) {
      if (const std::size_t n = utf8_chars(item.key()); n > limit)
        errors.push_back({at.to_string(), "", "has a key of " + std::to_string(n) + most});
      else
        check_string_lengths(item.value(), at / item.key(), limit, errors);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) check_string_lengths(j[i], at / i, limit, errors);
  }
}

[[noreturn]] void reject(std::vector<FieldError> errors, const std::string& prefix) {
  for (FieldError& e : errors) e.pointer = prefix + e.pointer;
  const std::string detail =
      std::to_string(errors.size()) + (errors.size() == 1 ? " problem" : " problems") +
      " in the scenario; the first: " +
      (errors[0].pointer.empty() ? "" : errors[0].pointer + ": ") + errors[0].message;
  throw ProblemError(ProblemCode::kValidationFailed, detail, std::move(errors));
}

// A valid scenario holds at most 11 values and keys per buoy (its object, 3 keys, an id, a
// {lat, lon} position, data_bits), 3 per member of a wind ensemble (an array of 2) and some
// 100 besides (every other field given, positions as {lat, lon}); the default leaves room
// for fields to come. tests/service/jobs/admission_test.cpp checks the richest valid
// scenario against it.
constexpr std::size_t kValuesPerBuoy = 16, kValuesBesideBuoys = 256 + 3 * kMaxEnsembleMembers;
// Every array of a scenario but /buoys and a wind ensemble's members is a position or a
// velocity.
constexpr std::size_t kLongestOtherArray = 2;
constexpr const char* kEnsemblePointer = "/wind/uncertainty/samples";

[[noreturn]] void too_deep() {
  throw ProblemError(ProblemCode::kMalformedJson,
                     "the JSON is nested deeper than " + std::to_string(kMaxDepth) + " levels",
                     {{"", "", "nested deeper than " + std::to_string(kMaxDepth) + " levels"}});
}

[[noreturn]] void malformed(const api::InvalidInput& e) {
  throw ProblemError(ProblemCode::kMalformedJson, e.what(), field_errors(e.errors));
}

// The first limit of scan_json's that the body passed, as admission names it.
std::optional<FieldError> shape_error(const api::JsonScan& scan, const AdmissionLimits& limits,
                                      std::size_t max_items) {
  if (scan.long_array && scan.long_array->pointer == "/buoys")
    return too_many_buoys(scan.long_array->items, limits);
  if (scan.long_array && scan.long_array->pointer == kEnsemblePointer)
    return FieldError{kEnsemblePointer, "", ensemble_size_rule()};
  if (scan.long_array)
    return FieldError{scan.long_array->pointer, "",
                      "holds " + std::to_string(scan.long_array->items) +
                          " entries; no array of a scenario on this server holds more than " +
                          std::to_string(max_items) + " (--max-buoys)"};
  if (scan.values_passed_at)
    return FieldError{*scan.values_passed_at, "",
                      "holds part of a body of " + std::to_string(scan.values) +
                          " values and keys; this server accepts at most " +
                          std::to_string(json_values_limit(limits)) + " (--max-json-values)"};
  return std::nullopt;
}

}  // namespace

std::size_t json_values_limit(const AdmissionLimits& limits) {
  if (limits.max_json_values > 0) return limits.max_json_values;
  return kValuesPerBuoy * static_cast<std::size_t>(std::max(limits.max_buoys, 0)) +
         kValuesBesideBuoys;
}

Json parse_scenario_body(const std::string& text, const AdmissionLimits& limits) {
  if (nesting_depth(text) > kMaxDepth) too_deep();  // scan_json holds a frame per level
  const std::size_t max_items =
      std::max(static_cast<std::size_t>(std::max(limits.max_buoys, 0)), kLongestOtherArray);
  const api::JsonScan scan = api::scan_json(
      text, {json_values_limit(limits), max_items, {{kEnsemblePointer, kMaxEnsembleMembers}}});
  if (!scan.malformed.empty()) malformed(api::InvalidInput({{"", scan.malformed}}));
  if (std::optional<FieldError> error = shape_error(scan, limits, max_items))
    reject({std::move(*error)}, "");
  return parse_body(text);
}

Json parse_body(const std::string& text) {
  if (nesting_depth(text) > kMaxDepth) too_deep();
  try {
    return api::parse_json_text(text);
  } catch (const api::MalformedJson& e) {
    malformed(e);
  } catch (const api::InvalidInput& e) {  // a key given twice: JSON, but meaning two things
    reject(field_errors(e.errors), "");
  }
}

AdmittedScenario admit_scenario(const Json& doc, const AdmissionLimits& limits,
                                const std::string& prefix) {
  // Parse -> validate -> estimate -> admit, all on the parsed scenario. A scenario without a
  // time limit of its own gets this server's, when the solver's default would exceed it.
  std::vector<FieldError> too_long;
  check_string_lengths(doc, api::Pointer(), limits.max_string_chars, too_long);
  if (!too_long.empty()) reject(std::move(too_long), prefix);

  SolverOptions defaults;
  defaults.time_limit_s = std::min(defaults.time_limit_s, limits.job_time_limit_s);
  defaults.max_slots = limits.max_slots;
  defaults.risk.samples = std::min(defaults.risk.samples, limits.max_risk_samples);
  api::ScenarioReading reading = api::read_scenario(doc, defaults);
  const Scenario& scenario = reading.scenario;
  std::vector<FieldError> errors = field_errors(reading.errors);
  check_stated_limits(scenario, limits, errors);
  if (errors.empty()) check_demand(scenario, limits, errors);
  if (!errors.empty()) reject(std::move(errors), prefix);

  // The worker gets the scenario as sent, with the job's time limit, the server's grid limit
  // and its most risk draws made explicit where they differ from the solver's defaults.
  Json canonical = doc;
  if (scenario.solver.time_limit_s != SolverOptions{}.time_limit_s)
    canonical["solver"]["time_limit_s"] = scenario.solver.time_limit_s;
  if (scenario.solver.max_slots != SolverOptions{}.max_slots)
    canonical["solver"]["max_slots"] = scenario.solver.max_slots;
  if (scenario.solver.risk.samples != RiskOptions{}.samples)
    canonical["solver"]["risk"]["samples"] = scenario.solver.risk.samples;
  AdmittedScenario admitted;
  admitted.scenario = std::make_shared<const Scenario>(std::move(reading.scenario));
  admitted.canonical = canonical.dump(-1, ' ', false, Json::error_handler_t::replace);
  admitted.hash = fingerprint(admitted.canonical);
  return admitted;
}

}  // namespace buoyplan::service
