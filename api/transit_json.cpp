// The transit mission in JSON: start, end, and the optional duration and end velocities.
#include "api/mission_json.h"
#include "api/plan_json.h"

namespace buoyplan::api {
namespace {

void read_transit(JsonReader& r, const Field& f, Scenario& s) {
  TransitMission& m = s.mission.emplace<TransitMission>();
  if (!r.object(f, {"type", "start", "end", "duration_s", "start_velocity", "end_velocity"}))
    return;
  assign_if(r.vec2(member(f, "start"), Presence::kRequired), m.start);
  assign_if(r.vec2(member(f, "end"), Presence::kRequired), m.end);
  m.duration_s = r.number(member(f, "duration_s"), kPositive);
  m.start_velocity = r.vec2(member(f, "start_velocity"));
  m.end_velocity = r.vec2(member(f, "end_velocity"));
}

Json echo_transit(const Scenario& s) {
  const TransitMission& m = std::get<TransitMission>(s.mission);
  Json out = {{"type", "transit"}, {"start", vec2_json(m.start)}, {"end", vec2_json(m.end)}};
  if (m.duration_s) out["duration_s"] = number_or_null(*m.duration_s);
  if (m.start_velocity) out["start_velocity"] = vec2_json(*m.start_velocity);
  if (m.end_velocity) out["end_velocity"] = vec2_json(*m.end_velocity);
  return out;
}

// A transit plan is its trajectory and schedule: nothing of its own beyond them.
void no_result(Json&, const Plan&) {}

}  // namespace

const MissionJson& transit_json() {
  static const MissionJson module{mission_index<TransitMission>(), read_transit, echo_transit,
                                  no_result};
  return module;
}

}  // namespace buoyplan::api
