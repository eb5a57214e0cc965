// The flown simulator (issue 24): what the aircraft really does with a mission in a wind
// other than the planned one. It tracks a ground path, holds each segment's commanded
// airspeed, flies the lap `laps` times (as DO_JUMP does) and lets the buoys transmit by the
// plan's TDMA shares mapped to path position, so the bits follow the time actually spent at
// each place. Energy and bits go through the one evaluator's functions (model.h: power,
// rate), never a second formula.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solver/plan.h"

namespace buoyplan {

// One piece of ground path, from its point to the next: a straight line, or the parabola of
// a plan's constant-acceleration slot (a quadratic Bezier curve through `control`). The
// airspeed asked along it is |air_start + (air_end - air_start) u| at the curve's parameter u
// in [0, 1]: a DO_CHANGE_SPEED segment commands one airspeed (air_start = air_end), which
// the autopilot reaches at its rate (FlightOptions); a plan's slot holds its own air
// velocities v[n] to v[n+1] exactly.
struct PathSegment {
  std::optional<Vec2> control;  // straight when absent
  Vec2 air_start = Vec2::Zero(), air_end = Vec2::Zero();
  std::vector<double> shares;  // fraction of the time on it given to each buoy (TDMA)
  double step_s = 0.5;         // the simulator's clock while on it: the plan's slot here

  // A straight segment flown at one commanded airspeed.
  static PathSegment straight(double airspeed_mps, std::vector<double> shares, double step_s);
};

// Ground points and the segments between them (segments.size() == points.size() - 1).
struct PathPart {
  std::vector<Vec2> points;
  std::vector<PathSegment> segments;
};

// A flight as exported: an entry part flown once (may be empty), then the lap part flown
// `laps` times. A lap's last point is its first (a closed lap).
struct FlyablePath {
  PathPart entry;
  PathPart lap;
  int laps = 1;
};

// The air over the sea at time t (s from the start): constant, or gusts about a mean.
using WindField = std::function<Vec2(double t)>;
WindField constant_wind(const Vec2& wind);

// The path a plan flies when it is followed point by point (the undecimated track): its
// trajectory's points, each slot's ground curve in the planned wind and its air velocities,
// and the schedule's shares of that slot.
FlyablePath track_path(const FlownPlan& plan, const Vec2& planned_wind);

enum class BreachKind { kBelowStall, kAboveMaxAirspeed, kAboveMaxAcceleration, kCannotHoldPath };
const char* to_string(BreachKind kind);

// Every step that leaves the envelope, by kind: how many, and the worst one, where and when.
// `excess` is in the limit's unit (m/s below v_stall or above v_max, m/s^2 above a_max); for
// kCannotHoldPath, the crosswind beyond the commanded airspeed.
struct Breach {
  BreachKind kind;
  int steps = 0;
  double worst_excess = 0;
  double time_s = 0;
  Vec2 position = Vec2::Zero();
};

struct FlightResult {
  // The flown trajectory: points at the step boundaries (t holds their times), the air
  // velocity v at each point, and over step n the aircraft's acceleration a[n], the change of
  // its ground velocity v + wind: in a constant wind (v[n+1] - v[n]) / (t[n+1] - t[n]), the
  // form the evaluator judges.
  Trajectory trajectory;
  std::vector<Vec2> wind;  // the wind that blew at each point
  std::vector<double> collected_bits;  // per buoy, in FlyablePath shares' order
  double energy_J = 0;
  double duration_s = 0;
  std::vector<Breach> breaches;  // one per kind that occurred
  bool completed = true;         // false: the wind made the path impossible to hold
};

// How the autopilot flies a waypoint mission: its straight segments (a plan's own curves, the
// undecimated track, are flown as planned, so none of this changes them). A corner between
// two straight segments is flown on a circular arc tangent to both, the widest the
// waypoints leave room for (flight_sim.cpp, share_runs): waypoints along a curve are flown
// along it, and an arc tighter than a_max allows shows as a breach. Waypoints in line
// (where only the airspeed or the TDMA shares change) do not bend the path.
struct FlightOptions {
  // The airspeed moves toward a straight segment's commanded airspeed at this rate, m/s^2
  // (ArduPilot's and PX4's speed-change limits are of this order); a step would be an
  // infinite acceleration.
  double airspeed_rate_mps2 = 1.0;
  // The autopilot holds the airspeed against the wind lagged by this time constant, s:
  // ArduPlane's airspeed and height loop, TECS, defaults to TECS_TIME_CONST = 5 s. Gusts
  // faster than it change the airspeed, not the aircraft's ground speed. 0: against the
  // wind of the instant.
  double gust_response_s = 5.0;
  // A flight that has not reached its end after this many steps (a ground speed crawling
  // toward 0 in a headwind) ends there: not completed, reported as a path it cannot hold.
  long max_steps = 10'000'000;
};

// A FlyablePath as the autopilot flies it, worked out once: the whole flight as one route
// (the entry, then the lap `laps` times), each corner between straight segments rounded to
// its arc (FlightOptions). It depends on the path alone, not on the wind, so the many draws
// of a risk fly one route instead of building it again for each (a fifth of a draw's time).
// Copies share it. Throws std::invalid_argument when the path's shapes do not fit or a
// step_s is not positive and finite.
class FlightRoute {
 public:
  explicit FlightRoute(const FlyablePath& path);

  struct Pieces;  // flight_sim.cpp's
  const Pieces& flown_pieces() const { return *pieces_; }

 private:
  std::shared_ptr<const Pieces> pieces_;
};

// Flies `route` in `wind` with the airframe `params`, collecting from `buoys`. A breach is
// reported when beyond `tolerances` (the evaluator's own slack for a plan on its limits).
FlightResult fly(const FlightRoute& route, const std::vector<Buoy>& buoys, const WindField& wind,
                 const Parameters& params, const Tolerances& tolerances = {},
                 const FlightOptions& options = {});
// The same for a path flown once: fly(FlightRoute(path), ...), throwing as FlightRoute does.
FlightResult fly(const FlyablePath& path, const std::vector<Buoy>& buoys, const WindField& wind,
                 const Parameters& params, const Tolerances& tolerances = {},
                 const FlightOptions& options = {});

}  // namespace buoyplan
