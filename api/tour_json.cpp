// The tour mission in JSON: start, end, loiter_bits and cluster_radius_m; a plan's legs.
#include "api/mission_json.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"

namespace buoyplan::api {
namespace {

// A lap to fly at a cluster: its buoys' ids, laps and shape, and one lap as a plan writes
// it (slot_s, trajectory, schedule: one column per buoy, in the ids' order).
KnownLoiter read_known_loiter(JsonReader& r, const Field& f) {
  KnownLoiter known;
  if (!r.object(f, {"buoys", "laps", "shape", "slot_s", "trajectory", "schedule"},
                Presence::kRequired))
    return known;
  const Field ids = member(f, "buoys");
  if (r.array(ids, Presence::kRequired))
    for (std::size_t k = 0; k < ids.value->size(); ++k)
      if (const auto id = r.string(element(ids, k), Presence::kRequired)) known.buoys.push_back(*id);
  assign_if(r.integer(member(f, "laps"), kAtLeastOne, Presence::kRequired), known.laps);
  if (const auto shape = read_lap_shape(r, member(f, "shape"))) known.shape = *shape;
  read_flight(r, f, known.buoys.size(), known.lap, known.schedule);
  return known;
}

Json known_loiter_json(const KnownLoiter& known) {
  return {{"buoys", known.buoys},
          {"laps", known.laps},
          {"shape", shape_json(known.shape)},
          {"slot_s", number_or_null(known.lap.slot_s)},
          {"trajectory", trajectory_json(known.lap)},
          {"schedule", schedule_json(known.schedule)}};
}

void read_tour(JsonReader& r, const Field& f, Scenario& s) {
  TourMission& m = s.mission.emplace<TourMission>();
  if (!r.object(f, {"type", "start", "end", "loiter_bits", "cluster_radius_m", "loiters"})) return;
  assign_if(r.vec2(member(f, "start"), Presence::kRequired), m.start);
  assign_if(r.vec2(member(f, "end"), Presence::kRequired), m.end);
  assign_if(r.number(member(f, "loiter_bits"), kPositive), m.loiter_bits);
  assign_if(r.number(member(f, "cluster_radius_m"), kNonNegative), m.cluster_radius_m);
  const Field loiters = member(f, "loiters");
  if (r.array(loiters))
    for (std::size_t i = 0; i < loiters.value->size(); ++i)
      m.loiters.push_back(read_known_loiter(r, element(loiters, i)));
}

Json echo_tour(const Scenario& s) {
  const TourMission& m = std::get<TourMission>(s.mission);
  Json out = {{"type", "tour"},
              {"start", vec2_json(m.start)},
              {"end", vec2_json(m.end)},
              {"loiter_bits", number_or_null(m.loiter_bits)},
              {"cluster_radius_m", number_or_null(m.cluster_radius_m)}};
  if (!m.loiters.empty()) {
    Json loiters = Json::array();
    for (const KnownLoiter& known : m.loiters) loiters.push_back(known_loiter_json(known));
    out["loiters"] = std::move(loiters);
  }
  return out;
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
