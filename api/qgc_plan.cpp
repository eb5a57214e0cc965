#include "api/qgc_plan.h"

#include "api/text.h"

namespace buoyplan::api {
namespace {

using Json = nlohmann::json;

constexpr int kMavTypeFixedWing = 1, kMavAutopilotGeneric = 0;
constexpr int kQgcAltitudeModeRelative = 1;

Json item_json(const MissionItem& item, int sequence) {
  Json params = Json::array();
  for (double p : item.params) params.push_back(p);
  Json j = {{"type", "SimpleItem"}, {"autoContinue", true}, {"command", item.command},
            {"doJumpId", sequence}, {"frame", item.frame},  {"params", std::move(params)}};
  if (item.command == kMavCmdNavWaypoint) {
    j["AMSLAltAboveTerrain"] = nullptr;
    j["Altitude"] = item.params[6];
    j["AltitudeMode"] = kQgcAltitudeModeRelative;
  }
  return j;
}

Json comments_json(const Mission& m) {
  Json notes = Json::array();
  for (std::size_t i = 0; i < m.items.size(); ++i)
    notes.push_back({{"doJumpId", i + 1}, {"note", m.items[i].note}});
  return {{"comment",
           "Written by buoyplan from an energy-optimal plan. The autopilot reads none of "
           "this object: the TDMA schedule (which buoy the radio serves on the way to the "
           "next waypoint) is in the notes."},
          {"tolerance_m", m.report.tolerance_m},
          {"max_deviation_m", m.report.max_deviation_m},
          {"waypoints", m.report.waypoints},
          {"speed_step_mps", m.report.speed_step_mps},
          {"min_spacing_m", m.report.min_spacing_m},
          {"max_speed_departure_mps", m.report.max_speed_departure_mps},
          {"warnings", m.warnings},
          {"legs", m.legs},
          {"notes", std::move(notes)}};
}

}  // namespace

std::string render_qgc_plan(const Json& plan, const WaypointOptions& options,
                            WaypointReport* report) {
  const Mission m = plan_mission(plan, options, "qgc-plan");
  if (report) *report = m.report;
  Json items = Json::array();
  for (std::size_t i = 0; i < m.items.size(); ++i)
    items.push_back(item_json(m.items[i], static_cast<int>(i) + 1));
  const Json mission = {{"version", 2},
                        {"firmwareType", kMavAutopilotGeneric},
                        {"vehicleType", kMavTypeFixedWing},
                        {"cruiseSpeed", m.cruise_speed_mps},
                        {"hoverSpeed", m.cruise_speed_mps},
                        {"globalPlanAltitudeMode", kQgcAltitudeModeRelative},
                        {"plannedHomePosition", {m.home.lat, m.home.lon, 0}},
                        {"items", std::move(items)}};
  const Json file = {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "QGroundControl"},
      {"mission", mission},
      {"geoFence", {{"version", 2}, {"circles", Json::array()}, {"polygons", Json::array()}}},
      {"rallyPoints", {{"version", 2}, {"points", Json::array()}}},
      {"buoyplan", comments_json(m)}};
  return file.dump(2) + "\n";
}

}  // namespace buoyplan::api
