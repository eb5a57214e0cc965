#include "api/replan_json.h"

#include <cmath>
#include <string>
#include <vector>

#include "api/clock_time.h"
#include "api/geo.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"

namespace buoyplan::api {
namespace {

constexpr Presence kRequired = Presence::kRequired;

const NumberRange kDeadlineMs{0, kMaxReplanDeadlineMs, true, "ms"};
// ArduPilot sends degrees(atan2f(-wind.y, -wind.x)) (ArduPlane/GCS_Mavlink.cpp, send_wind),
// in (-180, 180]; a wind vane sends wrap_360's [0, 360). Both are the direction it comes from.
const NumberRange kMavlinkDirectionDegrees{-180, 360, false, "degrees"};

// [x, y] in the scenario's frame, or {lat, lon} through the plan document's origin.
std::optional<Vec2> read_position(JsonReader& r, const Field& f,
                                  const std::optional<GeoOrigin>& origin) {
  if (!f.value || !f.value->is_object()) return r.vec2(f, kRequired);
  const std::optional<LatLon> p = read_lat_lon(r, f);
  if (!origin) {
    r.fail(f.at, "is given as {lat, lon}: the scenario needs \"origin\": {\"lat\", \"lon\"}");
    return std::nullopt;
  }
  if (!p) return std::nullopt;
  return GeoFrame(*origin).to_local(*p);
}

// time_s since the mission began, or the UTC "time" less the plan's start_time.
std::optional<double> read_time_s(JsonReader& r, const Field& state, const Json& plan_document) {
  const Field time_s = member(state, "time_s"), time = member(state, "time");
  if (time_s.value && time.value) {
    r.fail(time.at, "give either time_s or time, not both");
    return std::nullopt;
  }
  if (time_s.value) return r.number(time_s);
  if (!time.value) {
    r.fail(state.at, "needs time_s (since the mission began) or time (RFC 3339, UTC)");
    return std::nullopt;
  }
  const std::optional<UtcTime> at = read_utc_time(r, time);
  const std::optional<UtcTime> start = parse_start_time(plan_document);
  if (!start) {
    r.fail(time.at, "is a clock time: the scenario needs \"start_time\" to place it");
    return std::nullopt;
  }
  if (!at) return std::nullopt;
  if (at->unix_s < start->unix_s) {
    r.fail(time.at, "is before the plan's start_time " + rfc3339(*start));
    return std::nullopt;
  }
  return at->unix_s - start->unix_s;
}

// What each buoy has sent so far; how many there must be, and their range, are the solver's
// (replan_problems).
void read_collected_bits(JsonReader& r, const Field& f, std::vector<double>& collected) {
  if (!r.array(f, kRequired)) return;
  for (std::size_t i = 0; i < f.value->size(); ++i)
    collected.push_back(r.number(element(f, i), kFinite, kRequired).value_or(0));
}

void read_state(JsonReader& r, const Field& f, const Json& plan_document,
                AircraftState& state) {
  if (!r.object(f, {"position", "velocity", "time_s", "time", "lap", "collected_bits"},
                kRequired))
    return;
  std::optional<GeoOrigin> origin;
  if (plan_document.contains("origin")) origin = parse_origin(plan_document);
  assign_if(read_position(r, member(f, "position"), origin), state.position);
  assign_if(r.vec2(member(f, "velocity"), kRequired), state.velocity);
  assign_if(read_time_s(r, f, plan_document), state.time_s);
  assign_if(r.integer(member(f, "lap"), kFinite, kRequired), state.lap);
  read_collected_bits(r, member(f, "collected_bits"), state.collected_bits);
}

// ArduPilot's WIND (ardupilotmega.xml): the direction the wind comes from, compass degrees,
// and its speed, m/s; as a scenario's {speed, from_deg}.
void read_ardupilot_wind(JsonReader& r, const Field& f, ReplanRequest& request) {
  if (!r.object(f, {"mavlink", "direction_deg", "speed"})) return;
  const auto direction = r.number(member(f, "direction_deg"), kMavlinkDirectionDegrees, kRequired);
  const auto speed = r.number(member(f, "speed"), kNonNegative, kRequired);
  if (direction && speed) request.wind = wind_from_direction(*speed, *direction);
}

// PX4's WIND_COV (common.xml), as PX4 fills it (src/modules/mavlink/streams/WIND_COV.hpp):
// wind_x = windspeed_north, wind_y = windspeed_east, the velocity of the air (NED), and
// var_horiz = variance_north + variance_east, (m/s)^2 (msg/Wind.msg), not the "RMS" the
// message text says. Its standard deviation per axis is therefore sqrt(var_horiz / 2).
void read_px4_wind(JsonReader& r, const Field& f, const Scenario& scenario,
                   ReplanRequest& request) {
  if (!r.object(f, {"mavlink", "wind_x", "wind_y", "var_horiz"})) return;
  const auto north = r.number(member(f, "wind_x"), kFinite, kRequired);
  const auto east = r.number(member(f, "wind_y"), kFinite, kRequired);
  if (north && east) request.wind = Vec2(*east, *north);
  const auto var_horiz = r.number(member(f, "var_horiz"), kNonNegative);
  if (!var_horiz) return;
  // The gusts are the scenario's: the message measures the mean's error only.
  WindUncertainty& u = request.wind_uncertainty.emplace();
  if (scenario.wind_uncertainty) {
    u.gust_std_mps = scenario.wind_uncertainty->gust_std_mps;
    u.gust_time_s = scenario.wind_uncertainty->gust_time_s;
  }
  u.std_mps = Vec2::Constant(std::sqrt(*var_horiz / 2));
}

void read_wind(JsonReader& r, const Field& f, const Scenario& scenario,
               ReplanRequest& request) {
  if (!r.object(f, kRequired)) return;
  const Field mavlink = member(f, "mavlink");
  if (!mavlink.value) {
    if (r.object(f, {"velocity"})) assign_if(r.vec2(member(f, "velocity"), kRequired), request.wind);
    return;
  }
  const std::optional<std::string> name = r.string(mavlink);
  if (!name) return;
  if (*name == "WIND")
    read_ardupilot_wind(r, f, request);
  else if (*name == "WIND_COV")
    read_px4_wind(r, f, scenario, request);
  else
    r.fail(mavlink.at, "must be \"WIND\" (ArduPilot) or \"WIND_COV\" (PX4), not \"" + *name + "\"");
}

}  // namespace

ReplanInput parse_replan_request(const nlohmann::json& body, const Scenario& scenario,
                                 const nlohmann::json& plan_document) {
  JsonReader r;
  ReplanInput input;
  const Field root{&body, Pointer()};
  if (r.object(root, {"state", "wind", "deadline_ms"}, kRequired)) {
    read_state(r, member(root, "state"), plan_document, input.request.state);
    read_wind(r, member(root, "wind"), scenario, input.request);
    assign_if(r.number(member(root, "deadline_ms"), kDeadlineMs), input.deadline_ms);
  }
  // What the request means against the scenario (the buoys' count, the wind against
  // v_max, ...) is the solver's to say, once the JSON could be read.
  if (r.ok())
    for (const BadField& problem : replan_problems(scenario, input.request)) {
      const InputError error = input_error(problem);
      r.fail(error.pointer, error.message);
    }
  r.throw_if_failed();
  return input;
}

nlohmann::json replan_to_json(const Replan& replan, const ReplanInput& input,
                              const nlohmann::json& plan_document) {
  const double from_time_s = input.request.state.time_s;
  std::optional<UtcTime> start = parse_start_time(plan_document);
  if (start) start = later(*start, from_time_s);
  Json document = plan_to_json(replan.plan, replan.rest, parse_origin(plan_document), start);
  // The rest flies the job's lap re-timed: the lap's shape, and the pattern it was refined
  // from, are the job plan's (the solver's replan sees only the flown trajectory).
  if (replan.plan.cyclical)
    for (const char* key : {"pattern", "loops", "orientation_deg", "initial"})
      if (plan_document.contains(key)) document[key] = plan_document[key];
  document["replan"] = {{"from_time_s", from_time_s},
                        {"lap", input.request.state.lap},
                        {"laps_left", replan.laps_left},
                        {"time_scale", number_or_null(replan.time_scale)},
                        {"wind_reserve_mps", number_or_null(replan.wind_reserve_mps)},
                        {"wind", vec2_json(input.request.wind)},
                        {"deadline_ms", input.deadline_ms},
                        {"elapsed_ms", number_or_null(replan.elapsed_s * 1000)},
                        {"deadline_reached", replan.deadline_reached}};
  return document;
}

}  // namespace buoyplan::api
