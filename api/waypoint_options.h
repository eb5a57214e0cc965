// What the waypoint formats (qgc-plan, mavlink-wpl) are asked for and what they report:
// plain data, free of Eigen, so that the service's HTTP code may include it. No HTTP here.
#pragma once

#include <string>

namespace buoyplan::api {

struct WaypointOptions {
  double tolerance_m = 5.0;     // largest distance of the planned track from the segments
  // Gap between commanded and planned airspeed, but within a slot of faster change. Small,
  // because the autopilot reaches each command at its own rate (about 1 m/s^2) and holds it:
  // a coarse staircase of commands flies braking and coasting steps the plan does not, which
  // |P| charges in full (at 1 m/s the chain_headwind_600M mission cost 41 % more energy
  // than its plan; at 0.05 m/s, 0.9 %).
  double speed_step_mps = 0.05;
  // The first bad field (named as the query parameter) in *field, what it must be in
  // *message ("must be ...").
  bool IsValid(std::string* field, std::string* message) const;
};

// What the files and the service's headers report about the waypoints.
struct WaypointReport {
  double tolerance_m = 0;
  double speed_step_mps = 0;
  double max_deviation_m = 0;          // measured: the planned track from the segments
  double min_spacing_m = 0;            // the shortest segment but a leg's last one
  double max_speed_departure_mps = 0;  // measured: planned from commanded airspeed
  int waypoints = 0;                   // NAV_WAYPOINT items in the file
};

}  // namespace buoyplan::api
