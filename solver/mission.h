// One mission type as the solver knows it: what it checks, what it will ask of the machine,
// how it is planned and what a plan of it must meet. Each type's module (transit, cyclical,
// tour) defines its MissionModule; solve.h dispatches through mission_module(). README.md,
// "How to add a mission type", lists the steps.
#pragma once

#include <optional>
#include <vector>

#include "solver/plan.h"
#include "solver/resources.h"

namespace buoyplan {

// What a plan's trajectory and schedule must meet: the buoys with the data the trajectory
// itself collects (Q_k / laps for a cyclical lap) and its boundary (closed for a lap).
struct Requirements {
  std::vector<Buoy> buoys;
  Boundary boundary;
};

struct MissionModule {
  std::size_t index;  // of its mission in MissionOptions: mission_index<TransitMission>()
  const char* name;   // as the scenario document names it ("transit")
  BadFields (*validate)(const Scenario&);
  ResourceEstimate (*estimate)(const Scenario&);
  Plan (*solve)(const Scenario&, const IterationCallback&);
  Requirements (*requirements)(const Scenario&, int laps);
  std::optional<int> (*stated_laps)(const Scenario&);  // the laps the mission fixes, if any
};

// Every mission type, in the order the documentation lists them.
const std::vector<MissionModule>& mission_modules();
const MissionModule& mission_module(std::size_t index);
inline const MissionModule& mission_module(const MissionOptions& mission) {
  return mission_module(mission.index());
}

// For modules whose mission states no laps.
inline std::optional<int> no_stated_laps(const Scenario&) { return std::nullopt; }

}  // namespace buoyplan
