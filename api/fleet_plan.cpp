#include "api/fleet_plan.h"

#include <array>
#include <cmath>
#include <limits>

#include "api/output_formats.h"
#include "api/scenario_json.h"

namespace buoyplan::api {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

const Json& fleet_of(const Json& plan) { return plan.at("fleet"); }

// The aircraft's entry: its plan with the fleet's origin and start time.
Json placed(const Json& fleet_plan, Json tour) {
  for (const char* key : {"origin", "start_time"})
    if (const auto it = fleet_plan.find(key); it != fleet_plan.end()) tour[key] = *it;
  return tour;
}

double number_or_nan(const Field& f) {
  return f.value && f.value->is_number() ? f.value->get<double>() : kNaN;
}

// An aircraft's plan read as a tour's; a bad field is named where it is in the fleet plan.
PlanView read_aircraft_view(const Json& fleet_plan, const Json& tour, const Pointer& at) {
  try {
    return read_plan_view(placed(fleet_plan, tour));
  } catch (InvalidInput& e) {
    for (InputError& error : e.errors) error.pointer = at.to_string() + error.pointer;
    throw InvalidInput(std::move(e.errors));
  }
}

FleetFlight read_flight(JsonReader& r, const Json& fleet_plan, const Field& f) {
  FleetFlight flight;
  if (!r.object(f, Presence::kRequired)) return flight;
  assign_if(r.string(member(f, "uav"), Presence::kRequired), flight.uav);
  const Field buoys = member(f, "buoys");
  if (r.array(buoys))
    for (std::size_t i = 0; i < buoys.value->size(); ++i)
      if (const std::optional<std::string> id = r.string(element(buoys, i)))
        flight.buoys.push_back(*id);
  flight.battery_J = number_or_nan(member(f, "battery_J"));
  flight.energy_J = number_or_nan(member(f, "energy_J"));
  flight.duration_s = number_or_nan(member(f, "duration_s"));
  const Field within = member(f, "within_battery");
  flight.within_battery = !within.value || !within.value->is_boolean() || within.value->get<bool>();
  assign_if(r.string(member(f, "message")), flight.message);
  const Field plan = member(f, "plan");
  if (plan.value && !plan.value->is_null())
    flight.plan = read_aircraft_view(fleet_plan, *plan.value, plan.at);
  return flight;
}

// Where each aircraft launches, by id: the mission's echo (a part with nothing to fly has no
// plan to say it).
void read_starts(JsonReader& r, const Field& root, std::vector<FleetFlight>& aircraft) {
  const Field uavs = member(member(root, "mission"), "uavs");
  if (!r.array(uavs)) return;
  for (std::size_t i = 0; i < uavs.value->size(); ++i) {
    const Field uav = element(uavs, i);
    const std::optional<std::string> id = r.string(member(uav, "id"));
    for (FleetFlight& flight : aircraft)
      if (id && flight.uav == *id) flight.start = r.vec2(member(uav, "start"));
  }
}

}  // namespace

AircraftChoice::AircraftChoice(const std::string& message, std::vector<std::string> ids)
    : std::invalid_argument(message), uavs(std::move(ids)) {}

std::string AircraftChoice::uav_list() const { return joined(uavs); }

bool is_fleet_plan(const Json& plan) {
  const auto fleet = plan.is_object() ? plan.find("fleet") : plan.end();
  return plan.is_object() && fleet != plan.end() && fleet->is_array();
}

std::vector<std::string> fleet_uavs(const Json& plan) {
  std::vector<std::string> ids;
  if (!is_fleet_plan(plan)) return ids;
  for (const Json& part : fleet_of(plan))
    if (part.is_object() && part.contains("uav") && part["uav"].is_string())
      ids.push_back(part["uav"].get<std::string>());
  return ids;
}

Json aircraft_plan(const Json& plan, const std::string& uav) {
  if (!is_fleet_plan(plan))
    throw AircraftChoice("names an aircraft of a fleet; this plan is not a fleet's", {});
  for (const Json& part : fleet_of(plan)) {
    if (!part.is_object() || part.value("uav", Json()) != uav) continue;
    const auto tour = part.find("plan");
    if (tour == part.end() || !tour->is_object())
      throw NothingToFly("aircraft " + uav + " has nothing to fly: " +
                         part.value("message", std::string("it has no plan")));
    return placed(plan, *tour);
  }
  throw AircraftChoice("no aircraft " + uav + " in the fleet", fleet_uavs(plan));
}

const char* aircraft_colour(std::size_t i) {
  static constexpr std::array<const char*, 10> kColours = {
      "#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
      "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  return kColours[i % kColours.size()];
}

std::size_t FleetView::served_by(const std::string& buoy) const {
  for (std::size_t i = 0; i < aircraft.size(); ++i)
    for (const std::string& id : aircraft[i].buoys)
      if (id == buoy) return i;
  return std::string::npos;
}

FleetView read_fleet_view(const Json& plan) {
  FleetView view;
  view.totals = read_plan_view(plan);
  view.totals.legs.clear();
  JsonReader r;
  const Field root{&plan, Pointer()};
  view.objective = r.string(member(root, "objective")).value_or("energy");
  view.baseline_energy_J = number_or_nan(member(member(root, "baseline"), "energy_J"));
  const Field fleet = member(root, "fleet");
  if (r.array(fleet, Presence::kRequired))
    for (std::size_t i = 0; i < fleet.value->size(); ++i)
      view.aircraft.push_back(read_flight(r, plan, element(fleet, i)));
  read_starts(r, root, view.aircraft);
  r.throw_if_failed();
  return view;
}

}  // namespace buoyplan::api
