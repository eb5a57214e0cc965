#include "api/mission_path.h"

#include <cstddef>

namespace buoyplan::api {
namespace {

// A DO_JUMP's target is a sequence number: items[i] has i + 1.
std::size_t jump_target(const MissionItem& jump) {
  return static_cast<std::size_t>(jump.params[0]) - 1;
}

// Flies items as the autopilot does, appending each waypoint to `part`.
class ItemReader {
 public:
  ItemReader(const std::vector<MissionItem>& items, PathPart& part) : items_(items), part_(&part) {}

  void read(std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) {
      const MissionItem& item = items_[i];
      if (item.command == kMavCmdDoChangeSpeed) airspeed_ = item.params[1];
      if (item.command == kMavCmdNavWaypoint) waypoint(item);
      if (item.command == kMavCmdDoJump)
        for (int lap = 0; lap < static_cast<int>(item.params[1]); ++lap) read(jump_target(item), i);
    }
  }

  // The lap goes on from where the entry ends.
  void continue_in(PathPart& part) {
    if (!part_->points.empty()) part.points.push_back(part_->points.back());
    part_ = &part;
  }

 private:
  void waypoint(const MissionItem& item) {
    if (!part_->points.empty())
      part_->segments.push_back(PathSegment::straight(airspeed_, item.shares, item.slot_s));
    part_->points.push_back(item.position_m);
  }

  const std::vector<MissionItem>& items_;
  PathPart* part_;
  double airspeed_ = 0;
};

}  // namespace

FlyablePath mission_path(const Mission& mission) {
  const std::vector<MissionItem>& items = mission.items;
  FlyablePath path;
  ItemReader reader(items, path.entry);
  const bool ends_in_laps = !items.empty() && items.back().command == kMavCmdDoJump;
  if (!ends_in_laps) {
    reader.read(0, items.size());
    return path;
  }
  const MissionItem& jump = items.back();
  const std::size_t body = jump_target(jump);
  reader.read(0, body);
  reader.continue_in(path.lap);
  reader.read(body, items.size() - 1);
  path.laps = static_cast<int>(jump.params[1]) + 1;
  return path;
}

}  // namespace buoyplan::api
