#include "api/mission_json.h"

#include <stdexcept>

namespace buoyplan::api {

const std::vector<MissionJson>& mission_json_modules() {
  static const std::vector<MissionJson> modules = {transit_json(), cyclical_json(), tour_json(),
                                                   fleet_json()};
  return modules;
}

const MissionJson& mission_json(const MissionOptions& mission) {
  for (const MissionJson& m : mission_json_modules())
    if (m.index == mission.index()) return m;
  throw std::logic_error("no JSON module for a mission type");
}

}  // namespace buoyplan::api
