// The cyclical mission in JSON: laps, pattern, center and start; a plan's laps, lap,
// initial pattern, sweep and entry leg.
#include "api/mission_json.h"
#include "api/plan_json.h"

namespace buoyplan::api {
namespace {

void read_pattern(JsonReader& r, const Field& f, Pattern& pattern) {
  const std::optional<std::string> name = r.string(f);
  if (!name) return;
  for (Pattern p : {Pattern::kCircle, Pattern::kEight, Pattern::kLoops, Pattern::kAuto}) {
    if (*name == to_string(p)) {
      pattern = p;
      return;
    }
  }
  r.fail(f.at, "must be \"circle\", \"eight\", \"loops\" or \"auto\"");
}

void read_cyclical(JsonReader& r, const Field& f, Scenario& s) {
  CyclicalMission& m = s.mission.emplace<CyclicalMission>();
  if (!r.object(f, {"type", "laps", "pattern", "center", "start"})) return;
  m.laps = r.integer(member(f, "laps"), kAtLeastOne);
  read_pattern(r, member(f, "pattern"), m.pattern);
  m.center = r.vec2(member(f, "center"));
  m.start = r.vec2(member(f, "start"));
}

Json echo_cyclical(const Scenario& s) {
  const CyclicalMission& c = std::get<CyclicalMission>(s.mission);
  Json out = {{"type", "cyclical"}, {"pattern", to_string(c.pattern)}};
  if (c.laps) out["laps"] = *c.laps;
  if (c.center) out["center"] = vec2_json(*c.center);
  if (c.start) out["start"] = vec2_json(*c.start);
  return out;
}

Json sweep_json(const std::vector<SweepEntry>& sweep) {
  Json rows = Json::array();
  for (const SweepEntry& row : sweep)
    rows.push_back({{"laps", row.laps},
                    {"pattern", to_string(row.shape.pattern)},
                    {"loops", row.shape.loops},
                    {"initial_energy_J", number_or_null(row.initial_energy_J)},
                    {"energy_J", number_or_null(row.energy_J)}});
  return rows;
}

// The entry leg as flown: its points, schedule and power, and its own verdict.
Json entry_json(const Leg& entry) {
  Json out = evaluation_to_json(entry.evaluation);
  out["trajectory"] = trajectory_json(entry.trajectory);
  if (entry.trajectory.uniform()) out["slot_s"] = number_or_null(entry.trajectory.slot_s);
  out["schedule"] = schedule_json(entry.schedule);
  out["power_W"] = numbers_json(entry.evaluation.power_W);
  return out;
}

// The cyclical contract: laps, the lap, the pattern it was refined from, the sweep.
void add_cyclical(Json& out, const Plan& plan) {
  if (!plan.cyclical) return;
  const CyclicalResult& c = *plan.cyclical;
  // The mission's totals at the top (entry + laps), the one lap's (the trajectory's) under
  // "lap". energy_J is the plan's, which is the totals'.
  const Json mission = evaluation_to_json(c.mission);
  for (const char* key : {"collected_bits", "lower_bound_J", "duration_s", "violations"})
    out[key] = mission[key];
  out["gap_to_lower_bound"] = gap_to_lower_bound(c.mission);
  out["laps"] = c.laps;
  out["lap"] = lap_json(plan.evaluation);
  out["pattern"] = to_string(c.shape.pattern);
  out["loops"] = c.shape.loops;
  if (c.shape.pattern == Pattern::kEight)
    out["orientation_deg"] = number_or_null(c.shape.orientation_deg);
  out["initial"] = {{"shape", shape_json(c.shape)},
                    {"period_s", number_or_null(c.initial_period_s)},
                    {"energy_J", number_or_null(c.initial_lap_energy_J)},
                    {"total_energy_J", number_or_null(c.laps * c.initial_lap_energy_J)}};
  if (!c.sweep.empty()) out["sweep"] = sweep_json(c.sweep);
  if (c.entry) out["entry"] = entry_json(*c.entry);
}

}  // namespace

const MissionJson& cyclical_json() {
  static const MissionJson module{mission_index<CyclicalMission>(), read_cyclical, echo_cyclical,
                                  add_cyclical};
  return module;
}

}  // namespace buoyplan::api
