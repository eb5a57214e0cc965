// The tour mission in JSON: start, end, loiter_bits and cluster_radius_m; a plan's legs.
#include "api/mission_json.h"
#include "api/plan_json.h"

namespace buoyplan::api {
namespace {

void read_tour(JsonReader& r, const Field& f, Scenario& s) {
  TourMission& m = s.mission.emplace<TourMission>();
  if (!r.object(f, {"type", "start", "end", "loiter_bits", "cluster_radius_m"})) return;
  assign_if(r.vec2(member(f, "start"), Presence::kRequired), m.start);
  assign_if(r.vec2(member(f, "end"), Presence::kRequired), m.end);
  assign_if(r.number(member(f, "loiter_bits"), kPositive), m.loiter_bits);
  assign_if(r.number(member(f, "cluster_radius_m"), kNonNegative), m.cluster_radius_m);
}

Json echo_tour(const Scenario& s) {
  const TourMission& m = std::get<TourMission>(s.mission);
  return {{"type", "tour"},
          {"start", vec2_json(m.start)},
          {"end", vec2_json(m.end)},
          {"loiter_bits", number_or_null(m.loiter_bits)},
          {"cluster_radius_m", number_or_null(m.cluster_radius_m)}};
}

// The legs in order: where each lies in the plan's trajectory and its own figures. A
// tour has no one slot length (each leg has its own): the points' t give every slot's.
void add_legs(Json& out, const Plan& plan) {
  out.erase("slot_s");
  if (plan.legs.empty()) return;
  Json legs = Json::array();
  for (const Leg& leg : plan.legs) {
    Json j = evaluation_to_json(leg.evaluation);
    j["kind"] = leg.name;
    j["laps"] = leg.laps;
    j["total_energy_J"] = number_or_null(leg.laps * leg.evaluation.energy_J);
    j["slot_s"] = number_or_null(leg.trajectory.slot_s);
    j["first_point"] = leg.first_point;
    j["last_point"] = leg.first_point + leg.laps * leg.trajectory.num_slots();
    j["buoys"] = buoys_json(leg.buoys);
    if (leg.shape) j["shape"] = shape_json(*leg.shape);
    legs.push_back(std::move(j));
  }
  out["legs"] = std::move(legs);
}

}  // namespace

const MissionJson& tour_json() {
  static const MissionJson module{mission_index<TourMission>(), read_tour, echo_tour, add_legs};
  return module;
}

}  // namespace buoyplan::api
