// The fleet mission in JSON: uavs (id, start, end, battery_J, params overrides), objective,
// loiter_bits and cluster_radius_m; a plan's fleet: every aircraft's buoys and tour plan,
// the makespan, and the baseline it is measured against.
#include "api/mission_json.h"
#include "api/plan_json.h"

namespace buoyplan::api {
namespace {

void read_objective(JsonReader& r, const Field& f, FleetObjective& objective) {
  const std::optional<std::string> name = r.string(f);
  if (!name) return;
  for (FleetObjective o : {FleetObjective::kEnergy, FleetObjective::kMakespan})
    if (*name == to_string(o)) {
      objective = o;
      return;
    }
  r.fail(f.at, "must be \"energy\" or \"makespan\"");
}

// One aircraft: its params are the scenario's (read before the mission), with its own
// overrides; its battery_J may stand beside them or inside them.
FleetAircraft read_aircraft(JsonReader& r, const Field& f, const Parameters& defaults) {
  FleetAircraft uav;
  uav.params = defaults;
  uav.params.battery_J.reset();
  if (!r.object(f, {"id", "start", "end", "battery_J", "params"}, Presence::kRequired)) return uav;
  assign_if(r.string(member(f, "id"), Presence::kRequired), uav.id);
  assign_if(r.vec2(member(f, "start"), Presence::kRequired), uav.start);
  uav.end = r.vec2(member(f, "end")).value_or(uav.start);
  read_params(r, member(f, "params"), uav.params);
  if (const std::optional<double> battery = r.number(member(f, "battery_J"), kPositive))
    uav.params.battery_J = battery;
  return uav;
}

void read_fleet(JsonReader& r, const Field& f, Scenario& s) {
  FleetMission& m = s.mission.emplace<FleetMission>();
  if (!r.object(f, {"type", "uavs", "objective", "loiter_bits", "cluster_radius_m"})) return;
  const Field uavs = member(f, "uavs");
  if (r.array(uavs, Presence::kRequired))
    for (std::size_t i = 0; i < uavs.value->size(); ++i)
      m.uavs.push_back(read_aircraft(r, element(uavs, i), s.params));
  read_objective(r, member(f, "objective"), m.objective);
  assign_if(r.number(member(f, "loiter_bits"), kPositive), m.loiter_bits);
  assign_if(r.number(member(f, "cluster_radius_m"), kNonNegative), m.cluster_radius_m);
}

Json echo_fleet(const Scenario& s) {
  const FleetMission& m = std::get<FleetMission>(s.mission);
  Json uavs = Json::array();
  for (const FleetAircraft& uav : m.uavs) {
    Parameters airframe = uav.params;
    airframe.battery_J.reset();
    uavs.push_back({{"id", uav.id},
                    {"start", vec2_json(uav.start)},
                    {"end", vec2_json(uav.end)},
                    {"battery_J", uav.params.battery_J ? number_or_null(*uav.params.battery_J)
                                                       : Json(nullptr)},
                    {"params", params_json(airframe)}});
  }
  return {{"type", "fleet"},
          {"uavs", std::move(uavs)},
          {"objective", to_string(m.objective)},
          {"loiter_bits", number_or_null(m.loiter_bits)},
          {"cluster_radius_m", number_or_null(m.cluster_radius_m)}};
}

Json part_json(const FleetPart& part) {
  Json j = {{"uav", part.uav}, {"buoys", part.buoys}, {"battery_J", number_or_null(part.battery_J)}};
  if (!part.plan) {
    j["energy_J"] = 0;
    j["duration_s"] = 0;
    j["within_battery"] = true;
    j["message"] = "nothing to collect: it stays at its launch point";
    j["plan"] = nullptr;
    return j;
  }
  j["energy_J"] = number_or_null(part.plan->energy_J);
  j["duration_s"] = number_or_null(part.plan->evaluation.duration_s);
  j["within_battery"] = part.within_battery();
  j["battery_used"] = number_or_null(part.plan->energy_J / part.battery_J);
  j["plan"] = plan_to_json(*part.plan, part.tour);
  return j;
}

// The fleet's parts, its makespan, and the baseline's figures with the plan's gain over it.
void add_fleet(Json& out, const Plan& plan) {
  out.erase("slot_s");
  if (!plan.fleet) return;
  const FleetResult& f = *plan.fleet;
  Json parts = Json::array();
  for (const FleetPart& part : f.aircraft) parts.push_back(part_json(part));
  out["fleet"] = std::move(parts);
  out["objective"] = to_string(f.objective);
  out["makespan_s"] = number_or_null(f.makespan_s);
  const auto gain = [](double plan_x, double baseline_x) {
    return number_or_null(1 - plan_x / baseline_x);
  };
  out["baseline"] = {{"energy_J", number_or_null(f.baseline_energy_J)},
                     {"makespan_s", number_or_null(f.baseline_makespan_s)},
                     {"fits", f.baseline_fits},
                     {"energy_gain", gain(plan.energy_J, f.baseline_energy_J)},
                     {"makespan_gain", gain(f.makespan_s, f.baseline_makespan_s)}};
  out["search"] = {{"assignments_priced", f.assignments_priced},
                   {"tours_solved", f.tours_solved},
                   {"loiters_solved", f.loiters_solved}};
}

}  // namespace

const MissionJson& fleet_json() {
  static const MissionJson module{mission_index<FleetMission>(), read_fleet, echo_fleet, add_fleet};
  return module;
}

}  // namespace buoyplan::api
