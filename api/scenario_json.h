// JSON -> solver types: the scenario a user sends, and a plan given back to the evaluator.
// Every bad field is reported, each named by its JSON pointer (RFC 6901), so that one reply
// lists everything to fix. No HTTP here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/plan.h"

namespace buoyplan::api {

using Json = nlohmann::json;
using Pointer = nlohmann::json::json_pointer;

struct InputError {
  std::string pointer;  // JSON pointer to the bad value; "" is the whole document
  std::string message;  // what is wrong with it, e.g. "must be a number > 0"
};

// Thrown by the parsers below; holds every problem found, not just the first.
class InvalidInput : public std::exception {
 public:
  explicit InvalidInput(std::vector<InputError> errors);
  // "pointer: message; pointer: message" (a message about the whole document, pointer "",
  // without one)
  const char* what() const noexcept override { return what_.c_str(); }

  std::vector<InputError> errors;

 private:
  std::string what_;
};

// The text is not JSON: nothing in it could be read (pointer "").
class MalformedJson : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

// ---------------------------------------------------------------------------------------
// Typed getters (VROOM style), shared by every parser of this layer.

// A value looked up in a document: value is null when the key or element is absent.
struct Field {
  const Json* value = nullptr;
  Pointer at;
};

// The member `key` of the object held by parent (absent when parent holds no object).
Field member(const Field& parent, const std::string& key);
// The element i of the array held by parent.
Field element(const Field& parent, std::size_t i);

enum class Presence { kOptional, kRequired };

// Records what is wrong instead of throwing at once. Each getter returns nullopt (or false)
// when the field is absent or bad; only bad fields, and absent required ones, are recorded.
class JsonReader {
 public:
  bool object(const Field& f, Presence presence = Presence::kOptional);
  // object(), and every key outside `known` is recorded as an error at its own pointer.
  bool object(const Field& f, const std::vector<std::string_view>& known,
              Presence presence = Presence::kOptional);
  bool array(const Field& f, Presence presence = Presence::kOptional);
  std::optional<double> number(const Field& f, const NumberRange& range = kFinite,
                               Presence presence = Presence::kOptional);
  std::optional<int> integer(const Field& f, const NumberRange& range = kFinite,
                             Presence presence = Presence::kOptional);
  std::optional<std::string> string(const Field& f, Presence presence = Presence::kOptional);
  // An integer in [0, kLargestExactInteger], as a seed is: exactly the one sent.
  std::optional<std::uint64_t> exact_unsigned(const Field& f,
                                              Presence presence = Presence::kOptional);
  // A 2-element array of finite numbers: a position or a velocity.
  std::optional<Vec2> vec2(const Field& f, Presence presence = Presence::kOptional);

  void fail(const Pointer& at, std::string message);
  void fail(std::string pointer, std::string message);
  // True when an error was recorded at `pointer` or anywhere below it.
  bool failed_under(const std::string& pointer) const;
  bool ok() const { return errors_.empty(); }
  // At most kMaxErrors, the last of them saying how many more there were.
  const std::vector<InputError>& errors() const { return errors_; }
  void throw_if_failed() const;

  // Errors recorded at most: a document of a million bad entries gets a short answer,
  // not one a hundred times its size.
  static constexpr std::size_t kMaxErrors = 100;

 private:
  bool present(const Field& f, Presence presence);

  std::vector<InputError> errors_;
  std::size_t dropped_ = 0;  // errors beyond kMaxErrors
};

// The largest integer every JSON reader holds exactly (a double's 53-bit mantissa): above
// it, 2^53 + 1 reads as 2^53, so a seed sent there may not be the seed used.
inline constexpr std::uint64_t kLargestExactInteger = (std::uint64_t{1} << 53) - 1;

// Overwrites target only with a value that was present and good: defaults survive otherwise.
template <class T>
void assign_if(const std::optional<T>& value, T& target) {
  if (value) target = *value;
}

// ---------------------------------------------------------------------------------------
// The contracts.

// The one place a solver's field ({"buoys", "2", "data_bits"}) becomes a JSON pointer
// ("/buoys/2/data_bits"): the solver names its fields as the scenario document does.
InputError input_error(const BadField& error);

// The scenario document (buoys, wind, mission, params, solver) as a buoyplan::Scenario, with
// defaults applied, and every bad field: first what the document itself gets wrong, then
// what the solver's own checks (Parameters, SolverOptions, validate_scenario) find. The
// scenario is filled as far as the document allows, so that limits can be checked on it
// even when other fields are bad.
struct ScenarioReading {
  Scenario scenario;
  std::vector<InputError> errors;  // empty: the scenario is valid
};
ScenarioReading read_scenario(const Json& j, const SolverOptions& solver_defaults = {});

// A "params" object into params: every field given is kept as given (a bad one as NaN, for
// Parameters::problems() to name), the others stay as they were. A fleet's aircraft read
// their overrides over the scenario's params this way.
void read_params(JsonReader& r, const Field& f, Parameters& params);

// read_scenario, throwing InvalidInput with every bad field unless the scenario is valid.
Scenario parse_scenario(const Json& j);

// Parses JSON text. Malformed text throws MalformedJson; a key given twice in one object
// throws InvalidInput at the repeated key (last-wins would take half of what was sent).
Json parse_json_text(const std::string& text);

// A plan document (as plan_to_json writes it) given back to the evaluator: its "slot_s" and
// "trajectory" fields; without a slot_s (a tour's), the points' t give each slot's length.
// Errors name pointers such as /trajectory/3/vx.
Trajectory parse_trajectory(const Json& plan);
// A bare trajectory array, with the slot length given; pointers are relative to the array.
Trajectory parse_trajectory(const Json& points, double slot_s);
// The plan's "schedule" field (when given a plan object) or a bare array of rows:
// one row per slot, one entry (seconds) per buoy.
Schedule parse_schedule(const Json& plan_or_rows);

// One flight of a document (a plan, its entry, a tour's given loiter): its slot_s (absent:
// the points' t), trajectory and schedule, the schedule's shape checked against the
// trajectory and num_buoys.
void read_flight(JsonReader& r, const Field& f, std::size_t num_buoys, Trajectory& trajectory,
                 Schedule& schedule);
// A lap pattern as shape_json writes it (plan_json.h); nullopt when absent or bad.
std::optional<LapShape> read_lap_shape(JsonReader& r, const Field& f);

// Trajectory and schedule of a plan document together, its "laps" (a cyclical plan's
// trajectory is one lap of that many) and its "entry" leg's, with every error of all, and
// each schedule's shape checked against its trajectory and the number of buoys (pointers,
// not check_shapes text).
FlownPlan parse_plan(const Json& plan, std::size_t num_buoys);

}  // namespace buoyplan::api
