#include "api/fleet_check.h"

#include <algorithm>

#include "api/plan_json.h"
#include "api/scenario_document.h"
#include "api/scenario_json.h"
#include "solver/fleet.h"

namespace buoyplan::api {
namespace {

// The part of aircraft `uav` that the plan's entry states: its tour scenario (its buoys in
// the scenario's order, as the solver poses them) and its plan.
FleetPart read_part(JsonReader& r, const Field& f, const Scenario& fleet) {
  FleetPart part;
  const FleetMission& m = std::get<FleetMission>(fleet.mission);
  if (!r.object(f, Presence::kRequired)) return part;
  const std::optional<std::string> uav = r.string(member(f, "uav"), Presence::kRequired);
  const auto aircraft = std::find_if(m.uavs.begin(), m.uavs.end(),
                                     [&](const FleetAircraft& a) { return uav && a.id == *uav; });
  if (uav && aircraft == m.uavs.end()) r.fail(member(f, "uav").at, "is none of mission.uavs");
  std::vector<std::string> ids;
  const Field buoys = member(f, "buoys");
  if (r.array(buoys, Presence::kRequired))
    for (std::size_t k = 0; k < buoys.value->size(); ++k)
      if (const auto id = r.string(element(buoys, k), Presence::kRequired)) ids.push_back(*id);
  if (!r.ok()) return part;
  std::vector<Buoy> served;
  for (const Buoy& b : fleet.buoys)
    if (std::find(ids.begin(), ids.end(), b.id) != ids.end()) served.push_back(b);
  if (served.size() != ids.size()) r.fail(buoys.at, "must name buoys of the scenario, once each");
  const std::size_t i = static_cast<std::size_t>(aircraft - m.uavs.begin());
  part.uav = *uav;
  part.battery_J = *m.uavs[i].params.battery_J;
  part.buoys = ids;
  part.tour = aircraft_tour(fleet, i, served);
  const Field plan = member(f, "plan");
  if (served.empty() || !plan.value || plan.value->is_null()) return part;
  try {
    part.plan = std::make_shared<const Plan>(plan_from_json(*plan.value, part.tour));
  } catch (const InvalidInput& e) {
    for (const InputError& x : e.errors) r.fail(plan.at.to_string() + x.pointer, x.message);
  }
  return part;
}

}  // namespace

nlohmann::json check_fleet_plan(const Scenario& fleet, const nlohmann::json& document) {
  JsonReader r;
  const Field root{&document, Pointer()};
  std::vector<FleetPart> parts;
  const Field entries = member(root, "fleet");
  if (r.object(root, Presence::kRequired) && r.array(entries, Presence::kRequired))
    for (std::size_t i = 0; i < entries.value->size(); ++i)
      parts.push_back(read_part(r, element(entries, i), fleet));
  r.throw_if_failed();
  const Evaluation total = evaluate_fleet(fleet, parts);
  Json out = evaluation_to_json(total);
  Json each = Json::array();
  for (const FleetPart& part : parts)
    each.push_back({{"uav", part.uav},
                    {"battery_J", number_or_null(part.battery_J)},
                    {"within_battery", part.within_battery()},
                    {"evaluation", part.plan ? evaluation_to_json(part.plan->evaluation)
                                             : Json(nullptr)}});
  out["fleet"] = std::move(each);
  return out;
}

}  // namespace buoyplan::api
