#include "api/mavlink_wpl.h"

#include "api/text.h"

namespace buoyplan::api {
namespace {

constexpr int kDegreeDecimals = 7;  // as every format writes them (geo_output.h)

std::string row(int sequence, bool current, int frame, int command,
                const std::array<double, 7>& params) {
  std::string out = std::to_string(sequence) + "\t" + (current ? "1" : "0") + "\t" +
                    std::to_string(frame) + "\t" + std::to_string(command);
  for (std::size_t i = 0; i < params.size(); ++i) {
    const bool degrees = command == kMavCmdNavWaypoint && (i == 4 || i == 5);
    out += "\t" + (degrees ? fixed_number(params[i], kDegreeDecimals) : shortest_number(params[i]));
  }
  return out + "\t1\n";
}

}  // namespace

std::string render_mavlink_wpl(const nlohmann::json& plan, const WaypointOptions& options,
                               WaypointReport* report) {
  const Mission m = plan_mission(plan, options, "mavlink-wpl");
  if (report) *report = m.report;
  std::string out = "QGC WPL 110\n";
  out += row(0, true, kMavFrameGlobal, kMavCmdNavWaypoint, {0, 0, 0, 0, m.home.lat, m.home.lon, 0});
  for (std::size_t i = 0; i < m.items.size(); ++i)
    out += row(static_cast<int>(i) + 1, false, m.items[i].frame, m.items[i].command,
               m.items[i].params);
  return out;
}

}  // namespace buoyplan::api
