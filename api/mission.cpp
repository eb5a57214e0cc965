#include "api/mission.h"

#include <cmath>
#include <limits>
#include <optional>

#include "api/airframe.h"
#include "api/geo_output.h"
#include "api/plan_view.h"
#include "api/text.h"
#include "solver/flight_sim.h"

namespace buoyplan::api {
namespace {

constexpr double kSamePlaceM = 0.01;  // a leg that starts where the last one ended

Vec2 position(const PlanLeg& leg, std::size_t n) { return Vec2(leg.points[n].x, leg.points[n].y); }

// Each buoy's share of the time over slots [from, to) of the leg (time-weighted: the TDMA
// seconds it is served over the time those slots take).
std::vector<double> served_shares(const PlanView& view, const PlanLeg& leg, std::size_t from,
                                  std::size_t to) {
  std::vector<double> shares(view.buoys.size(), 0.0);
  const double time = static_cast<double>(to - from) * leg.slot_s;
  for (std::size_t k = 0; k < view.buoys.size() && time > 0; ++k) {
    double served = 0;
    for (std::size_t n = from; n < to && n < leg.tau_s.size(); ++n)
      if (k < leg.tau_s[n].size() && std::isfinite(leg.tau_s[n][k])) served += leg.tau_s[n][k];
    shares[k] = served / time;
  }
  return shares;
}

// "TDMA b1 40%, b2 60%": the shares of the buoys served at least 0.5 % of the time.
std::string tdma_text(const PlanView& view, const std::vector<double>& shares) {
  std::string out;
  for (std::size_t k = 0; k < shares.size(); ++k)
    if (shares[k] >= 0.005)
      out += (out.empty() ? "TDMA " : ", ") + view.buoys[k].id + " " +
             fixed_number(100 * shares[k], 0) + "%";
  return out.empty() ? "no TDMA slot" : out;
}

class MissionBuilder {
 public:
  MissionBuilder(const PlanView& view, const WaypointOptions& options, const GeoFrame& frame)
      : view_(view), options_(options), frame_(frame) {
    mission_.altitude_m = view.params.altitude_m;
    mission_.report.tolerance_m = options.tolerance_m;
    mission_.report.speed_step_mps = options.speed_step_mps;
    mission_.report.min_spacing_m = std::numeric_limits<double>::infinity();
  }

  void add_leg(std::size_t index) {
    const PlanLeg& leg = view_.legs[index];
    if (leg.points.empty()) return;
    const bool looped = leg.laps > 1;
    const LegWaypoints w = leg_waypoints(leg, view_.wind, view_.params.a_max, options_,
                                         looped ? std::nullopt : held_speed_);
    if (!held_speed_) command_speed(w.speed_mps.empty() ? 0 : w.speed_mps.front());
    const Vec2 start = position(leg, 0);
    if (!last_position_ || (start - *last_position_).norm() > kSamePlaceM)
      add_waypoint(leg, index, std::nullopt, 0, w.positions[0], w.points.size() > 1 ? w.points[1] : 0);
    const int body = static_cast<int>(mission_.items.size()) + 1;
    int speed_changes = 0;
    for (std::size_t s = 0; s + 1 < w.points.size(); ++s) {
      if ((looped && s == 0) || w.speed_mps[s] != *held_speed_) {
        command_speed(w.speed_mps[s]);
        ++speed_changes;
      }
      const std::size_t next = s + 2 < w.points.size() ? w.points[s + 2] : w.points[s + 1];
      add_waypoint(leg, index, w.points[s], w.points[s + 1], w.positions[s + 1], next);
    }
    if (looped) add_jump(body, leg.laps - 1);
    last_position_ = position(leg, leg.points.size() - 1);
    record_leg(leg, index, w, speed_changes);
  }

  Mission finish() {
    WaypointReport& r = mission_.report;
    if (r.waypoints == 0)
      throw InvalidInput(
          std::vector<InputError>{{"/trajectory", "has no points: the plan has nothing to fly"}});
    if (!std::isfinite(r.min_spacing_m)) r.min_spacing_m = 0;
    mission_.warnings = airframe_warnings(view_.params);
    if (r.max_deviation_m > r.tolerance_m)
      mission_.warnings.push_back(
          "the planned track departs " + fixed_number(r.max_deviation_m, 1) +
          " m from the waypoints' segments, more than the tolerance of " +
          shortest_number(r.tolerance_m) + " m: one slot of it turns harder than that");
    if (too_close_ > 0)
      mission_.warnings.push_back(
          std::to_string(too_close_) + " segments are shorter than a turn at a_max needs " +
          "within the tolerance (the ground track turns harder): the autopilot may cut them");
    if (ramps_ > 0)
      mission_.warnings.push_back(
          std::to_string(ramps_) + " segments of one slot hold one airspeed where the plan " +
          "changes it faster than an autopilot's " +
          shortest_number(FlightOptions{}.airspeed_rate_mps2) + " m/s^2, up to " +
          fixed_number(r.max_speed_departure_mps, 1) + " m/s from the plan (more than the " +
          "step of " + shortest_number(r.speed_step_mps) + " m/s): the autopilot lags");
    return std::move(mission_);
  }

 private:
  void command_speed(double speed) {
    MissionItem item;
    item.command = kMavCmdDoChangeSpeed;
    item.frame = kMavFrameMission;
    item.params = {kSpeedTypeAirspeed, speed, -1, 0, 0, 0, 0};
    item.note = "airspeed " + fixed_number(speed, 1) + " m/s";
    mission_.items.push_back(item);
    if (!held_speed_) mission_.cruise_speed_mps = speed;
    held_speed_ = speed;
  }

  // Waypoint at point n of the leg, flown to from point `from` of it (none: from outside the
  // leg); its note tells the TDMA shares up to point `next`.
  void add_waypoint(const PlanLeg& leg, std::size_t index, std::optional<std::size_t> from,
                    std::size_t n, const Vec2& at, std::size_t next) {
    const LatLon p = output_lat_lon(frame_, at);
    MissionItem item;
    item.params = {0, 0, 0, 0, p.lat, p.lon, view_.params.altitude_m};
    item.note = leg.kind + " " + std::to_string(index) + " t=" + fixed_number(leg.points[n].t, 1) +
                " s" +
                (next > n ? ", then " + tdma_text(view_, served_shares(view_, leg, n, next))
                          : std::string());
    item.position_m = at;
    if (from) item.shares = served_shares(view_, leg, *from, n);
    item.slot_s = leg.slot_s;
    if (mission_.report.waypoints == 0) mission_.home = {p.lat, p.lon};
    mission_.items.push_back(item);
    ++mission_.report.waypoints;
  }

  void add_jump(int target, int repeats) {
    MissionItem item;
    item.command = kMavCmdDoJump;
    item.frame = kMavFrameMission;
    item.params = {static_cast<double>(target), static_cast<double>(repeats), 0, 0, 0, 0, 0};
    item.note =
        "back to item " + std::to_string(target) + ", " + std::to_string(repeats) + " more laps";
    mission_.items.push_back(item);
  }

  void record_leg(const PlanLeg& leg, std::size_t index, const LegWaypoints& w, int speed_changes) {
    WaypointReport& r = mission_.report;
    r.max_deviation_m = std::max(r.max_deviation_m, w.max_deviation_m);
    too_close_ += w.too_close;
    ramps_ += w.ramps;
    r.max_speed_departure_mps = std::max(r.max_speed_departure_mps, w.max_speed_departure_mps);
    if (w.min_spacing_m > 0) r.min_spacing_m = std::min(r.min_spacing_m, w.min_spacing_m);
    mission_.legs.push_back(
        "leg " + std::to_string(index) + " " + leg.kind +
        (leg.laps > 1 ? ", " + std::to_string(leg.laps) + " laps" : std::string()) + ": " +
        std::to_string(w.points.size()) + " waypoints, " + std::to_string(speed_changes) +
        " airspeed commands, largest deviation " + fixed_number(w.max_deviation_m, 2) + " m");
  }

  const PlanView& view_;
  const WaypointOptions& options_;
  const GeoFrame& frame_;
  Mission mission_;
  std::optional<double> held_speed_;
  std::optional<Vec2> last_position_;
  int too_close_ = 0;
  int ramps_ = 0;
};

}  // namespace

Mission plan_mission(const nlohmann::json& plan, const WaypointOptions& options,
                     const std::string& format) {
  const PlanView view = read_plan_view(plan);
  const GeoFrame frame = plan_frame(view, format);
  MissionBuilder builder(view, options, frame);
  for (std::size_t leg = 0; leg < view.legs.size(); ++leg) builder.add_leg(leg);
  return builder.finish();
}

}  // namespace buoyplan::api
