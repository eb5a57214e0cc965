// One mission type as the scenario and plan documents hold it: how its "mission" object is
// read, how a plan echoes it, and the type's own part of the plan. Each type's module
// (transit_json.cpp, cyclical_json.cpp, tour_json.cpp) defines one; mission_json.cpp lists
// them. The type's name is the solver's (solver/mission.h). No HTTP here.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "api/scenario_json.h"

namespace buoyplan::api {

struct MissionJson {
  std::size_t index;  // of its mission in MissionOptions, as its solver module's
  // Reads the "mission" object, its "type" already read, into the scenario's mission.
  void (*read)(JsonReader& r, const Field& mission, Scenario& s);
  // The plan's "mission": optional fields left out stay out, so it parses back the same.
  Json (*echo)(const Scenario& s);
  // The type's own members of the plan document (a cyclical plan's laps and sweep, ...).
  void (*add_result)(Json& plan_json, const Plan& plan);
};

const std::vector<MissionJson>& mission_json_modules();
const MissionJson& mission_json(const MissionOptions& mission);

const MissionJson& transit_json();
const MissionJson& cyclical_json();
const MissionJson& tour_json();
const MissionJson& fleet_json();

}  // namespace buoyplan::api
