#include "api/scenario_json.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "api/clock_time.h"
#include "api/geo.h"
#include "api/json_scan.h"
#include "api/mission_json.h"
#include "solver/number_text.h"
#include "solver/solve.h"

namespace buoyplan::api {
namespace {

constexpr Presence kRequired = Presence::kRequired;

std::string join_errors(const std::vector<InputError>& errors) {
  std::string joined;
  for (const InputError& e : errors) {
    if (!joined.empty()) joined += "; ";
    // The whole document ("") has no pointer to print: the message names it.
    joined += e.pointer.empty() ? e.message : e.pointer + ": " + e.message;
  }
  return joined;
}

std::string join_names(const std::vector<std::string_view>& names) {
  std::string joined;
  for (std::string_view name : names) joined += (joined.empty() ? "" : ", ") + std::string(name);
  return joined;
}

// JSON has no NaN or infinity, but an overflowing literal such as 1e400 parses to infinity.
std::optional<double> finite_number(const Json& value) {
  if (!value.is_number()) return std::nullopt;
  const double x = value.get<double>();
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}

bool is_int(double x) { return std::floor(x) == x && std::abs(x) <= INT_MAX; }

}  // namespace

InvalidInput::InvalidInput(std::vector<InputError> errs)
    : errors(std::move(errs)), what_(join_errors(errors)) {}

Field member(const Field& parent, const std::string& key) {
  Field f{nullptr, parent.at / key};
  if (parent.value && parent.value->is_object()) {
    const auto it = parent.value->find(key);
    if (it != parent.value->end()) f.value = &*it;
  }
  return f;
}

Field element(const Field& parent, std::size_t i) {
  Field f{nullptr, parent.at / i};
  if (parent.value && parent.value->is_array() && i < parent.value->size())
    f.value = &(*parent.value)[i];
  return f;
}

// ---------------------------------------------------------------------------------------

bool JsonReader::present(const Field& f, Presence presence) {
  if (f.value) return true;
  if (presence == kRequired) fail(f.at, "is required");
  return false;
}

bool JsonReader::object(const Field& f, Presence presence) {
  if (!present(f, presence)) return false;
  if (f.value->is_object()) return true;
  fail(f.at, "must be an object");
  return false;
}

bool JsonReader::object(const Field& f, const std::vector<std::string_view>& known,
                        Presence presence) {
  if (!object(f, presence)) return false;
  for (const auto& item : f.value->items()) {
    bool is_known = false;
    for (std::string_view name : known) is_known = is_known || name == item.key();
    // A misspelt optional field would otherwise be silently replaced by its default.
    if (!is_known)
      fail(f.at / item.key(), "unknown key (expected one of: " + join_names(known) + ")");
  }
  return true;
}

bool JsonReader::array(const Field& f, Presence presence) {
  if (!present(f, presence)) return false;
  if (f.value->is_array()) return true;
  fail(f.at, "must be an array");
  return false;
}

std::optional<double> JsonReader::number(const Field& f, const NumberRange& range,
                                         Presence presence) {
  if (!present(f, presence)) return std::nullopt;
  const std::optional<double> x = finite_number(*f.value);
  if (x && range.contains(*x)) return x;
  fail(f.at, range.rule());
  return std::nullopt;
}

std::optional<int> JsonReader::integer(const Field& f, const NumberRange& range,
                                       Presence presence) {
  if (!present(f, presence)) return std::nullopt;
  const std::optional<double> x = finite_number(*f.value);
  if (x && is_int(*x) && range.contains(*x)) return static_cast<int>(*x);
  const std::string bounds = range.bounds();
  fail(f.at, bounds.empty() ? "must be an integer" : "must be an integer " + bounds);
  return std::nullopt;
}

std::optional<std::string> JsonReader::string(const Field& f, Presence presence) {
  if (!present(f, presence)) return std::nullopt;
  if (f.value->is_string() && !f.value->get_ref<const std::string&>().empty())
    return f.value->get<std::string>();
  fail(f.at, "must be a non-empty string");
  return std::nullopt;
}

std::optional<std::uint64_t> JsonReader::exact_unsigned(const Field& f, Presence presence) {
  if (!present(f, presence)) return std::nullopt;
  const Json& v = *f.value;
  // Read as the integer it is: through a double, 2^53 + 1 would pass as 2^53.
  const bool whole =
      v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
  if (whole && v.get<std::uint64_t>() <= kLargestExactInteger) return v.get<std::uint64_t>();
  const std::optional<double> x = finite_number(v);
  if (v.is_number_float() && x && std::floor(*x) == *x && *x >= 0 &&
      *x <= static_cast<double>(kLargestExactInteger))
    return static_cast<std::uint64_t>(*x);
  fail(f.at, "must be an integer in [0, " + std::to_string(kLargestExactInteger) +
                 "] (2^53 - 1: the largest every JSON reader holds exactly)");
  return std::nullopt;
}

std::optional<Vec2> JsonReader::vec2(const Field& f, Presence presence) {
  if (!present(f, presence)) return std::nullopt;
  const Json& v = *f.value;
  if (v.is_array() && v.size() == 2) {
    const std::optional<double> x = finite_number(v[0]), y = finite_number(v[1]);
    if (x && y) return Vec2(*x, *y);
  }
  fail(f.at, "must be an array of 2 numbers");
  return std::nullopt;
}

void JsonReader::fail(const Pointer& at, std::string message) {
  // The root has no pointer to print beside the message: name it in the message instead.
  if (at.empty()) message = "the document " + message;
  fail(at.to_string(), std::move(message));
}

void JsonReader::fail(std::string pointer, std::string message) {
  if (errors_.size() + 1 < kMaxErrors) {
    errors_.push_back({std::move(pointer), std::move(message)});
    return;
  }
  ++dropped_;
  InputError more{"", "and " + std::to_string(dropped_) + " more problems (not listed)"};
  if (errors_.size() < kMaxErrors)
    errors_.push_back(std::move(more));
  else
    errors_.back() = std::move(more);
}

bool JsonReader::failed_under(const std::string& pointer) const {
  if (dropped_ > 0) return true;  // the error may be among those not listed
  for (const InputError& e : errors_) {
    if (e.pointer.compare(0, pointer.size(), pointer) != 0) continue;
    if (e.pointer.size() == pointer.size() || e.pointer[pointer.size()] == '/') return true;
  }
  return false;
}

void JsonReader::throw_if_failed() const {
  if (!ok()) throw InvalidInput(errors_);
}

// ---------------------------------------------------------------------------------------
// Scenario.

namespace {

Buoy read_buoy(JsonReader& r, const Field& f, std::size_t index) {
  Buoy buoy;
  buoy.id = "b" + std::to_string(index + 1);
  if (!r.object(f, {"id", "position", "data_bits"}, kRequired)) return buoy;
  assign_if(r.string(member(f, "id")), buoy.id);
  assign_if(r.vec2(member(f, "position"), kRequired), buoy.position);
  assign_if(r.number(member(f, "data_bits"), kNonNegative, kRequired), buoy.data_bits);
  return buoy;
}

// Ids name buoys in replies; a default id ("b2") may collide with a given one too.
void check_unique_ids(JsonReader& r, const Field& buoys_field, const std::vector<Buoy>& buoys) {
  std::map<std::string, std::size_t> first_use;
  for (std::size_t i = 0; i < buoys.size(); ++i) {
    const auto [it, inserted] = first_use.emplace(buoys[i].id, i);
    if (!inserted)
      r.fail(buoys_field.at / i / "id", "duplicate id \"" + buoys[i].id + "\", also used by " +
                                            (buoys_field.at / it->second).to_string());
  }
}

void read_buoys(JsonReader& r, const Field& f, std::vector<Buoy>& buoys) {
  if (!r.array(f, kRequired)) return;
  if (f.value->empty()) {
    r.fail(f.at, "must hold at least one buoy");
    return;
  }
  for (std::size_t i = 0; i < f.value->size(); ++i) buoys.push_back(read_buoy(r, element(f, i), i));
  check_unique_ids(r, f, buoys);
}

// A compass direction as weather reports give it: 0 and 360 are both north. Anything else
// (400, -90) is refused rather than wrapped: it is more likely a mistake than a direction.
const NumberRange kCompassDegrees{0, 360, false, "degrees"};

// The forecast's error, 1 sigma: one number for both axes, or [east, north]. Kept as given
// (a negative one too): the ranges are the solver's (wind_uncertainty_problems).
std::optional<Vec2> read_std_mps(JsonReader& r, const Field& f) {
  if (!f.value) return std::nullopt;
  if (f.value->is_array()) return r.vec2(f);
  if (const std::optional<double> both = finite_number(*f.value)) return Vec2(*both, *both);
  r.fail(f.at, "must be a number (both axes) or an array of 2 numbers [east, north]");
  return std::nullopt;
}

// An ensemble forecast's members, each the wind vector of one. A bad member is kept as NaN,
// so the solver counts the members sent; an empty list is refused here, since to the solver
// it is no ensemble at all.
void read_ensemble(JsonReader& r, const Field& f, std::vector<Vec2>& members) {
  if (!r.array(f)) return;
  if (f.value->empty()) r.fail(f.at, ensemble_size_rule());
  const Vec2 unknown = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < f.value->size(); ++i)
    members.push_back(r.vec2(element(f, i), kRequired).value_or(unknown));
}

// The wind flown in is the forecast plus an error (from std_mps, or one of the ensemble's
// members in place of the forecast) plus gusts.
void read_wind_uncertainty(JsonReader& r, const Field& f,
                           std::optional<WindUncertainty>& uncertainty) {
  if (!r.object(f, {"std_mps", "samples", "gust_std_mps", "gust_time_s"})) return;
  WindUncertainty& u = uncertainty.emplace();
  const Field std_mps = member(f, "std_mps"), samples = member(f, "samples");
  if (std_mps.value && samples.value)
    r.fail(samples.at, "give either std_mps or samples (an ensemble's members), not both");
  else if (!std_mps.value && !samples.value)
    r.fail(f.at,
           "needs std_mps (the forecast's error, 1 sigma) or samples (an ensemble's "
           "members)");
  assign_if(read_std_mps(r, std_mps), u.std_mps);
  read_ensemble(r, samples, u.samples);
  assign_if(r.number(member(f, "gust_std_mps")), u.gust_std_mps);
  assign_if(r.number(member(f, "gust_time_s")), u.gust_time_s);
}

// Either the vector the air moves with, or speed plus the compass direction it blows from;
// and how well it is known.
void read_wind(JsonReader& r, const Field& f, Scenario& s) {
  if (!r.object(f, {"velocity", "speed", "from_deg", "uncertainty"})) return;
  read_wind_uncertainty(r, member(f, "uncertainty"), s.wind_uncertainty);
  Vec2& wind = s.wind;
  const Field velocity = member(f, "velocity"), speed = member(f, "speed"),
              from_deg = member(f, "from_deg");
  const bool meteorological = speed.value || from_deg.value;
  if (velocity.value && meteorological) {
    r.fail(f.at, "give either velocity or speed and from_deg, not both");
  } else if (velocity.value) {
    assign_if(r.vec2(velocity), wind);
  } else if (!meteorological) {
    r.fail(f.at, "needs velocity, or speed and from_deg");
  } else {
    const auto s = r.number(speed, kNonNegative, kRequired);
    const auto d = r.number(from_deg, kCompassDegrees, kRequired);
    if (s && d) wind = wind_from_direction(*s, *d);
  }
}

// The type decides which other keys are valid, so it is read first.
void read_mission(JsonReader& r, const Field& f, Scenario& s) {
  if (!r.object(f, kRequired)) return;
  const std::optional<std::string> type = r.string(member(f, "type"), kRequired);
  if (!type) return;
  std::string supported;
  for (const MissionJson& m : mission_json_modules()) {
    const std::string name = mission_module(m.index).name;
    if (*type == name) {
      m.read(r, f, s);
      return;
    }
    supported += (supported.empty() ? "\"" : ", \"") + name + "\"";
  }
  r.fail(f.at / "type",
         "unsupported mission type \"" + *type + "\" (supported: " + supported + ")");
}

void read_method(JsonReader& r, const Field& f, Method& method) {
  const std::optional<std::string> name = r.string(f);
  if (!name) return;
  for (Method m : {Method::kNlp, Method::kSca}) {
    if (*name == to_string(m)) {
      method = m;
      return;
    }
  }
  r.fail(f.at, "must be \"nlp\" or \"sca\"");
}

// Types only: RiskOptions::problems() (through validate_scenario) names every range.
void read_risk(JsonReader& r, const Field& f, RiskOptions& risk) {
  if (!r.object(f, {"samples", "seed", "max_probability"})) return;
  assign_if(r.integer(member(f, "samples")), risk.samples);
  assign_if(r.exact_unsigned(member(f, "seed")), risk.seed);
  if (const std::optional<double> epsilon = r.number(member(f, "max_probability")))
    risk.max_probability = *epsilon;
}

// Only the bounds a field has on its own: SolverOptions::problems() (through
// validate_scenario) checks the upper limits.
void read_solver(JsonReader& r, const Field& f, SolverOptions& solver) {
  if (!r.object(f,
                {"method", "max_iterations", "time_limit_s", "sca_tolerance", "max_slots", "risk"}))
    return;
  read_method(r, member(f, "method"), solver.method);
  assign_if(r.integer(member(f, "max_iterations"), kAtLeastOne), solver.max_iterations);
  assign_if(r.number(member(f, "time_limit_s"), kPositive), solver.time_limit_s);
  assign_if(r.number(member(f, "sca_tolerance"), kPositive), solver.sca_tolerance);
  assign_if(r.integer(member(f, "max_slots"), kAtLeastOne), solver.max_slots);
  read_risk(r, member(f, "risk"), solver.risk);
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Whether a problem the solver's checks find at `pointer` may only echo one the document
// already has: at that field or under it (a buoy's bad data_bits under "/buoys: needs some
// data"), or anywhere in the mission, whose fields the checks relate (end != start, with a
// bad start left at its default). A fleet's aircraft are checked each on its own fields, so
// a problem there is only ever an echo of one at the same field; and a parameter an aircraft
// does not override is the scenario's, named at /params already.
bool echoes_a_listed_error(const JsonReader& r, const Json& document, const std::string& pointer) {
  if (r.failed_under(pointer)) return true;
  const std::string mission = "/mission", aircraft = "/mission/uavs/";
  if (starts_with(pointer, aircraft))
    return pointer.find("/params/") != std::string::npos &&
           !document.contains(Json::json_pointer(pointer));
  return starts_with(pointer, mission + "/") && r.failed_under(mission);
}

void add_solver_checks(JsonReader& r, const Json& document, const BadFields& errors) {
  for (const BadField& e : errors) {
    InputError x = input_error(e);
    if (!echoes_a_listed_error(r, document, x.pointer))
      r.fail(std::move(x.pointer), std::move(x.message));
  }
}

// The table's numbers, and battery_J: optional, so outside the table (model.h).
std::vector<std::string_view> parameter_names() {
  std::vector<std::string_view> names;
  for (const ParameterField& field : parameter_fields()) names.push_back(field.name);
  names.push_back("battery_J");
  return names;
}

double number_or_nan(const Json& value) {
  return finite_number(value).value_or(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace

// A value that is there is kept as given, even out of range, and a value that is no number
// becomes NaN: never the default. Parameters::problems() (through validate_scenario) then
// names the range of each bad one, and leaves it out of the relations (v_stall < v_max)
// rather than judge the other field by a default the document never gave.
void read_params(JsonReader& r, const Field& f, Parameters& params) {
  if (!r.object(f, parameter_names())) return;
  for (const ParameterField& field : parameter_fields()) {
    const Field value = member(f, field.name);
    if (!value.value) continue;
    params.*field.member = number_or_nan(*value.value);
  }
  if (const Field battery = member(f, "battery_J"); battery.value)
    params.battery_J = number_or_nan(*battery.value);
}

InputError input_error(const BadField& e) {
  Pointer pointer;
  for (const std::string& name : e.field) pointer /= name;
  return {pointer.to_string(), e.message};
}

ScenarioReading read_scenario(const Json& document, const SolverOptions& solver_defaults) {
  JsonReader r;
  ScenarioReading reading;
  Scenario& s = reading.scenario;
  s.solver = solver_defaults;
  // Positions given as {"lat", "lon"} become metres in the frame of "origin" (api/geo.h).
  const Json j = with_local_positions(r, document);
  const Field root{&j, Pointer()};
  if (r.object(root, {"buoys", "wind", "mission", "params", "solver", "origin", "start_time"},
               kRequired)) {
    read_buoys(r, member(root, "buoys"), s.buoys);
    read_wind(r, member(root, "wind"), s);
    // The params first: a fleet's aircraft take them as their defaults.
    read_params(r, member(root, "params"), s.params);
    read_mission(r, member(root, "mission"), s);
    read_solver(r, member(root, "solver"), s.solver);
    // Checked here, echoed by the plan only. Only a fixed-duration transit's end is known
    // before it is planned; every export checks the plan's end again (api/plan_view.cpp).
    const Field start_time = member(root, "start_time");
    if (const std::optional<UtcTime> t = read_utc_time(r, start_time)) {
      const auto* transit = std::get_if<TransitMission>(&s.mission);
      require_end_writable(r, start_time, *t, transit ? transit->duration_s.value_or(0) : 0);
    }
    // The solver's own checks (ranges, relations, positions) on the scenario as far as the
    // document gives it, so that one answer lists every problem.
    add_solver_checks(r, j, validate_scenario(s));
  }
  reading.errors = r.errors();
  return reading;
}

Scenario parse_scenario(const Json& document) {
  ScenarioReading reading = read_scenario(document);
  if (!reading.errors.empty()) throw InvalidInput(std::move(reading.errors));
  return std::move(reading.scenario);
}

Json parse_json_text(const std::string& text) {
  constexpr std::size_t kUnlimited = std::numeric_limits<std::size_t>::max();
  const JsonScan scan = scan_json(text, {kUnlimited, kUnlimited});
  if (!scan.malformed.empty()) throw MalformedJson({{"", scan.malformed}});
  if (!scan.duplicate_keys.empty()) {
    std::vector<InputError> errors;
    for (const std::string& pointer : scan.duplicate_keys)
      errors.push_back({pointer, "this key is given twice in one object: give it once"});
    throw InvalidInput(std::move(errors));
  }
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {  // out_of_range: a number too large for a double
    throw MalformedJson({{"", malformed_json_message(e)}});
  }
}

// ---------------------------------------------------------------------------------------
// Plan given back: trajectory and schedule.

namespace {

std::optional<Vec2> read_pair(JsonReader& r, const Field& point, const char* x_key,
                              const char* y_key, Presence presence) {
  const auto x = r.number(member(point, x_key), kFinite, presence);
  const auto y = r.number(member(point, y_key), kFinite, presence);
  if (x && y) return Vec2(*x, *y);
  return std::nullopt;
}

// Point n sits at t = n * slot_s: a resampled or reordered file must not pass silently.
// Without a slot_s (a tour's legs have slots of their own) the times are the slots: each
// must follow the one before.
void read_time(JsonReader& r, const Field& point, std::size_t n, std::optional<double> slot_s,
               Trajectory& trajectory) {
  const auto t = r.number(member(point, "t"), kFinite, kRequired);
  if (!t) return;
  if (!slot_s) {
    if (n > 0 && !(*t > trajectory.t[n - 1]))
      r.fail(member(point, "t").at, "must be greater than the previous point's t");
    trajectory.t[n] = *t;
    return;
  }
  const double expected = static_cast<double>(n) * *slot_s;
  if (std::abs(*t - expected) > 1e-6 * std::max(1.0, std::abs(expected)))
    r.fail(member(point, "t").at, "must be n * slot_s = " + number_text(expected));
}

// The acceleration of the last point belongs to no slot: it may be left out.
void read_point(JsonReader& r, const Field& point, std::size_t n, std::optional<double> slot_s,
                Trajectory& t) {
  if (!r.object(point, {"t", "x", "y", "vx", "vy", "ax", "ay"}, kRequired)) return;
  read_time(r, point, n, slot_s, t);
  assign_if(read_pair(r, point, "x", "y", kRequired), t.q[n]);
  assign_if(read_pair(r, point, "vx", "vy", kRequired), t.v[n]);
  const bool last = n == t.a.size();
  const auto a = read_pair(r, point, "ax", "ay", last ? Presence::kOptional : kRequired);
  if (!last) assign_if(a, t.a[n]);
}

void read_points(JsonReader& r, const Field& f, std::optional<double> slot_s, Trajectory& t) {
  if (slot_s) t.slot_s = *slot_s;
  if (!r.array(f, kRequired)) return;
  const std::size_t count = f.value->size();
  if (count < 2) {
    r.fail(f.at, "needs at least 2 points (one slot)");
    return;
  }
  t.q.assign(count, Vec2::Zero());
  t.v.assign(count, Vec2::Zero());
  t.a.assign(count - 1, Vec2::Zero());
  if (!slot_s) t.t.assign(count, 0.0);
  for (std::size_t n = 0; n < count; ++n) read_point(r, element(f, n), n, slot_s, t);
}

// Every row must be as long as the first; whether that is the number of buoys is the
// caller's business (parse_plan checks it).
void read_rows(JsonReader& r, const Field& f, Schedule& s) {
  if (!r.array(f, kRequired)) return;
  const Json& rows = *f.value;
  const std::size_t cols = !rows.empty() && rows[0].is_array() ? rows[0].size() : 0;
  // Shapes first: the matrix is allocated only when every row holds its numbers, so its
  // size is bounded by the document's (one long row 0 and many short rows would not be).
  bool rectangular = true;
  for (std::size_t n = 0; n < rows.size(); ++n) {
    const Field row = element(f, n);
    if (!r.array(row, kRequired)) {
      rectangular = false;
    } else if (row.value->size() != cols) {
      r.fail(row.at, "must have " + std::to_string(cols) + " entries, like row 0");
      rectangular = false;
    }
  }
  if (!rectangular) return;
  s.tau = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()),
                                static_cast<Eigen::Index>(cols));
  for (std::size_t n = 0; n < rows.size(); ++n) {
    const Field row = element(f, n);
    for (std::size_t k = 0; k < cols; ++k)
      assign_if(r.number(element(row, k), kFinite, kRequired),
                s.tau(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k)));
  }
}

// slot_s absent: the slots vary (a tour), and the points' t give them.
void read_plan_trajectory(JsonReader& r, const Field& plan, Trajectory& t) {
  const auto slot_s = r.number(member(plan, "slot_s"), kPositive);
  read_points(r, member(plan, "trajectory"), slot_s, t);
}

void check_plan_shapes(JsonReader& r, const Field& plan, const Trajectory& trajectory,
                       const Schedule& schedule_read, std::size_t num_buoys) {
  const Field schedule = member(plan, "schedule");
  if (r.failed_under(member(plan, "trajectory").at.to_string()) ||
      r.failed_under(schedule.at.to_string()))
    return;
  const auto rows = static_cast<std::size_t>(schedule_read.tau.rows());
  const auto cols = static_cast<std::size_t>(schedule_read.tau.cols());
  if (rows != trajectory.a.size())
    r.fail(schedule.at, "needs one row per slot (points - 1 = " +
                            std::to_string(trajectory.a.size()) + "), got " + std::to_string(rows));
  else if (cols != num_buoys)
    r.fail(schedule.at / std::size_t{0}, "needs one entry per buoy (" + std::to_string(num_buoys) +
                                             "), got " + std::to_string(cols));
}

}  // namespace

void read_flight(JsonReader& r, const Field& f, std::size_t num_buoys, Trajectory& trajectory,
                 Schedule& schedule) {
  read_plan_trajectory(r, f, trajectory);
  read_rows(r, member(f, "schedule"), schedule);
  check_plan_shapes(r, f, trajectory, schedule, num_buoys);
}

std::optional<LapShape> read_lap_shape(JsonReader& r, const Field& f) {
  if (!f.value || !r.object(f, {"pattern", "loops", "radius_m", "orientation_deg", "center"}))
    return std::nullopt;
  LapShape shape;
  const std::optional<std::string> pattern = r.string(member(f, "pattern"), kRequired);
  bool known = false;
  for (Pattern p : {Pattern::kCircle, Pattern::kEight, Pattern::kLoops})
    if (pattern && *pattern == to_string(p)) shape.pattern = p, known = true;
  if (pattern && !known) r.fail(member(f, "pattern").at, "must be \"circle\", \"eight\" or \"loops\"");
  assign_if(r.integer(member(f, "loops"), kAtLeastOne), shape.loops);
  assign_if(r.number(member(f, "radius_m"), kNonNegative), shape.radius_m);
  assign_if(r.number(member(f, "orientation_deg")), shape.orientation_deg);
  assign_if(r.vec2(member(f, "center")), shape.center);
  return shape;
}

Trajectory parse_trajectory(const Json& plan) {
  JsonReader r;
  Trajectory t;
  const Field root{&plan, Pointer()};
  if (r.object(root, kRequired)) read_plan_trajectory(r, root, t);
  r.throw_if_failed();
  return t;
}

Trajectory parse_trajectory(const Json& points, double slot_s) {
  JsonReader r;
  Trajectory t;
  if (!kPositive.contains(slot_s)) r.fail("", "slot_s must be a number > 0");
  read_points(r, Field{&points, Pointer()}, slot_s, t);
  r.throw_if_failed();
  return t;
}

Schedule parse_schedule(const Json& plan_or_rows) {
  JsonReader r;
  Schedule s;
  const Field root{&plan_or_rows, Pointer()};
  if (plan_or_rows.is_array())
    read_rows(r, root, s);
  else if (r.object(root, kRequired))
    read_rows(r, member(root, "schedule"), s);
  r.throw_if_failed();
  return s;
}

FlownPlan parse_plan(const Json& plan, std::size_t num_buoys) {
  JsonReader r;
  FlownPlan p;
  const Field root{&plan, Pointer()};
  if (r.object(root, kRequired)) {
    read_flight(r, root, num_buoys, p.trajectory, p.schedule);
    assign_if(r.integer(member(root, "laps"), kAtLeastOne), p.laps);
    const Field entry = member(root, "entry");
    if (entry.value && r.object(entry, kRequired))
      read_flight(r, entry, num_buoys, p.entry.emplace(), p.entry_schedule);
  }
  r.throw_if_failed();
  return p;
}

}  // namespace buoyplan::api
