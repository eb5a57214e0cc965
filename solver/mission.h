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
  // What the entry leg to a plan's first lap must meet; nullopt when the mission has none.
  std::optional<Requirements> (*entry_requirements)(const Scenario&, const Trajectory& lap);
};

// Every mission type, in the order the documentation lists them.
const std::vector<MissionModule>& mission_modules();
const MissionModule& mission_module(std::size_t index);
inline const MissionModule& mission_module(const MissionOptions& mission) {
  return mission_module(mission.index());
}

// For modules whose mission states no laps.
inline std::optional<int> no_stated_laps(const Scenario&) { return std::nullopt; }

// An entry leg is flown when the mission's start lies at least this far from the first lap's
// first point; closer, the lap starts there.
inline constexpr double kEntryFromM = 1.0;

// Whether a plan whose requirements for an entry leg are `entry` must fly one before `lap`.
inline bool needs_entry(const std::optional<Requirements>& entry, const Trajectory& lap) {
  return entry && entry->boundary.start && !lap.q.empty() &&
         (*entry->boundary.start - lap.q.front()).norm() >= kEntryFromM;
}

// For modules whose plans fly no entry leg before their trajectory.
inline std::optional<Requirements> no_entry(const Scenario&, const Trajectory&) {
  return std::nullopt;
}

}  // namespace buoyplan
