// A plan as a MAVLink mission, the items that the qgc-plan and mavlink-wpl formats write:
// - NAV_WAYPOINT (16) in GLOBAL_RELATIVE_ALT (3) at the waypoints of waypoints.h, at the
//   plan's altitude H above home (home: the first waypoint, at sea level);
// - DO_CHANGE_SPEED (178, airspeed) before the first waypoint and wherever the commanded
//   airspeed changes;
// - legs in flight order (a cyclical plan's entry, then its lap; a tour's legs). A leg flown
//   more than once (laps, a loiter) is its start waypoint, then its lap body (a speed
//   command, the waypoints after the start up to the one back at it), then DO_JUMP (177)
//   to the body's first item, repeated laps - 1 times.
// The mission starts airborne and ends at the plan's last point: take-off, landing or
// return are the operator's to add. Notes (time, TDMA shares) are for the files' comments,
// never for fields the autopilot reads. No HTTP here.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/geo.h"
#include "api/waypoints.h"

namespace buoyplan::api {

// MAVLink common.xml.
constexpr int kMavCmdNavWaypoint = 16, kMavCmdDoJump = 177, kMavCmdDoChangeSpeed = 178;
constexpr int kMavFrameGlobal = 0, kMavFrameMission = 2, kMavFrameGlobalRelativeAlt = 3;
constexpr int kSpeedTypeAirspeed = 0;

struct MissionItem {
  int command = kMavCmdNavWaypoint;
  int frame = kMavFrameGlobalRelativeAlt;
  std::array<double, 7> params{};  // a waypoint's: 0, 0, 0, 0, lat, lon, altitude
  std::string note;                // for comments only
  // A waypoint's, for flying the mission (mission_path.h), never written to the files: where
  // it is in the plan's frame (m east, north), each buoy's share of the time flying to it
  // from the waypoint before (of the plan's slots that stretch spans, time-weighted; empty
  // where the plan has no such stretch), and the plan's slot there.
  Vec2 position_m = Vec2::Zero();
  std::vector<double> shares;
  double slot_s = 0;
};

struct Mission {
  std::vector<MissionItem> items;  // items[i] has sequence number (and doJumpId) i + 1
  LatLon home;
  double altitude_m = 0;
  double cruise_speed_mps = 0;  // the first commanded airspeed
  WaypointReport report;
  std::vector<std::string> legs;      // one line per leg: its waypoints, laps, deviation
  std::vector<std::string> warnings;  // airframe.h's, and a tolerance the spacing broke
};

// Throws InvalidInput at /origin without an origin ("<format> needs ..."), and when the
// plan cannot be read or flown (a non-finite point).
Mission plan_mission(const nlohmann::json& plan, const WaypointOptions& options,
                     const std::string& format);

}  // namespace buoyplan::api
