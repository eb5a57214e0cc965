// A waypoint mission (mission.h: the items qgc-plan and mavlink-wpl write) as the path the
// flown simulator flies (solver/flight_sim.h), read as an autopilot reads it: each
// NAV_WAYPOINT is a point, the straight segment to it is flown at the airspeed of the last
// DO_CHANGE_SPEED before it, and DO_JUMP repeats its body. Built from the same in-memory
// items the files are written from, so the path is the files' mission, not a re-parse of
// them. A mission that ends with a DO_JUMP is its items before that body (the entry, any
// earlier jump flown out) and the body as the lap, flown repeats + 1 times; else it is all
// entry. Each segment carries the TDMA shares of the plan's slots it spans (MissionItem::
// shares), so the bits follow the time actually spent there. No HTTP here.
#pragma once

#include "api/mission.h"
#include "solver/flight_sim.h"

namespace buoyplan::api {

FlyablePath mission_path(const Mission& mission);

}  // namespace buoyplan::api
