// Tour plan documents for the renderers' tests, written leg by leg as a person would and
// joined as plan_to_json writes them: one trajectory for the whole flight.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace buoyplan::testing {

// For each column of a leg's schedule, the plan buoy it belongs to (-1: none). A leg
// without "buoys" has the plan's, in order.
inline std::vector<int> leg_columns(const nlohmann::json& plan, const nlohmann::json& leg) {
  std::vector<int> columns;
  if (!leg.contains("buoys")) {
    for (std::size_t k = 0; k < plan["buoys"].size(); ++k) columns.push_back(static_cast<int>(k));
    return columns;
  }
  for (const nlohmann::json& own : leg["buoys"]) {
    int column = -1;
    for (std::size_t k = 0; k < plan["buoys"].size(); ++k)
      if (plan["buoys"][k]["id"] == own["id"]) column = static_cast<int>(k);
    columns.push_back(column);
  }
  return columns;
}

// `plan` with legs that hold their own "trajectory" (t from 0), "schedule" and "power_W",
// joined: the plan's trajectory, schedule (0 where a leg names no buoy, null where it has
// no schedule) and power_W (null where a leg has none) are every leg's in order, a loiter's
// lap `laps` times, each leg's first point standing for the last of the one before; the
// legs keep their first_point and last_point; the plan has no slot_s.
inline nlohmann::json joined_tour(nlohmann::json plan) {
  using Json = nlohmann::json;
  Json points = Json::array(), rows = Json::array(), power = Json::array();
  double start_s = 0;
  Json last;
  for (Json& leg : plan["legs"]) {
    const Json trajectory = leg["trajectory"];
    const std::size_t slots = trajectory.size() - 1;
    const std::vector<int> columns = leg_columns(plan, leg);
    leg["first_point"] = points.size();
    for (int lap = 0; lap < leg.value("laps", 1); ++lap) {
      for (std::size_t n = 0; n < slots; ++n) {
        Json p = trajectory[n];
        p["t"] = start_s + p["t"].get<double>();
        points.push_back(p);
        Json row(plan["buoys"].size(), leg.contains("schedule") ? Json(0.0) : Json(nullptr));
        const Json own = leg.contains("schedule") ? leg["schedule"][n] : Json::array();
        for (std::size_t k = 0; k < own.size() && k < columns.size(); ++k)
          if (columns[k] >= 0) row[columns[k]] = own[k];
        rows.push_back(row);
        const bool powered = leg.contains("power_W") && n < leg["power_W"].size();
        power.push_back(powered ? leg["power_W"][n] : Json(nullptr));
      }
      start_s += trajectory.back()["t"].get<double>();
    }
    leg["last_point"] = points.size();
    last = trajectory.back();
    for (const char* key : {"trajectory", "schedule", "power_W"}) leg.erase(key);
  }
  last["t"] = start_s;
  points.push_back(last);
  plan["trajectory"] = points;
  plan["schedule"] = rows;
  plan["power_W"] = power;
  plan.erase("slot_s");
  return plan;
}

}  // namespace buoyplan::testing
