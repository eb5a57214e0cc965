#include "api/waypoints.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "api/scenario_json.h"
#include "solver/flight_sim.h"

namespace buoyplan::api {
namespace {

constexpr std::size_t kSamplesPerSlot = 4;
// The most the planned track may turn between two bends. A corner is flown on one radius,
// while in wind the track's radius changes with the heading (a turn at a_max is tighter
// into the wind than across it): over a wide turn, one radius is too tight at one end and too
// wide at the other. Where the plan glides (|P| = 0: slowing down pays for the drag) that
// costs in full, whichever way the induced power departs; short arcs follow the plan's
// curvature (measured with the flown simulator, the M = 15 8-shape in 10 m/s: at 15 degrees
// 0.9 % more energy, 0.5 % fewer bits than planned and up to 6.7 m/s^2 against a_max 5; at
// 3, -0.1 %, -0.1 % and 5.1 m/s^2, 98 waypoints against 88). The autopilot's arcs then cut
// inside the track by little (where the tolerance and not the turn bounds a segment, the
// track is all but straight), so the bends stay on it: moved out to where the neighbouring
// segments' lines meet, lines a few degrees apart would slide them metres along the track,
// and the airspeed commands with them (chain_headwind_600M: +1.2 % energy).
constexpr double kMostTurnPerBendRad = 3.0 * M_PI / 180.0;
constexpr double kLargestToleranceM = 10000.0, kLargestSpeedStepMps = 100.0;

struct Sample {
  Vec2 q;
  double airspeed;
};

bool finite(const PlanPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.vx) && std::isfinite(p.vy);
}

// Point n of the leg is samples[n * kSamplesPerSlot]. A slot without a finite acceleration
// is taken as a straight line at its start's airspeed.
std::vector<Sample> track_samples(const PlanLeg& leg, const Vec2& wind) {
  std::vector<Sample> samples;
  for (std::size_t n = 0; n < leg.points.size(); ++n) {
    const PlanPoint& p = leg.points[n];
    if (!finite(p))
      throw InvalidInput(std::vector<InputError>{
          {"/trajectory", leg.kind + " point " + std::to_string(n) +
                              " has no finite position and airspeed: it cannot be flown"}});
    const Vec2 q(p.x, p.y), v(p.vx, p.vy);
    if (n + 1 == leg.points.size()) {
      samples.push_back({q, v.norm()});
      break;
    }
    const PlanPoint& next = leg.points[n + 1];
    const bool accelerates = std::isfinite(p.ax) && std::isfinite(p.ay);
    const Vec2 a = accelerates ? Vec2(p.ax, p.ay) : Vec2::Zero();
    for (std::size_t k = 0; k < kSamplesPerSlot; ++k) {
      const double f = static_cast<double>(k) / kSamplesPerSlot, t = f * leg.slot_s;
      const Vec2 along = accelerates ? Vec2(q + (v + wind) * t + 0.5 * a * t * t)
                                     : Vec2(q + f * (Vec2(next.x, next.y) - q));
      samples.push_back({along, (v + a * t).norm()});
    }
  }
  return samples;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double f = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + f * ab)).norm();
}

// The largest distance of samples [from, to] from the segment a-b.
double deviation(const std::vector<Sample>& s, std::size_t from, std::size_t to, const Vec2& a,
                 const Vec2& b) {
  double worst = 0;
  for (std::size_t i = from; i <= to; ++i)
    worst = std::max(worst, distance_to_segment(s[i].q, a, b));
  return worst;
}

// The largest distance of samples [from, to] from the segment between the two.
double deviation(const std::vector<Sample>& s, std::size_t from, std::size_t to) {
  return deviation(s, from, to, s[from].q, s[to].q);
}

// The airspeed that one segment is flown at: the one in force while every planned airspeed
// is within the step of it, else the middle of their range, if that is within the step.
std::optional<double> commanded_speed(double lowest, double highest, std::optional<double> held,
                                      double step) {
  if (held && highest - *held <= step && *held - lowest <= step) return held;
  if (highest - lowest <= 2 * step) return 0.5 * (lowest + highest);
  return std::nullopt;
}

// Shortest spacing for a segment over points [from, to]: the chord that the tightest turn
// needs within the tolerance, or over kMostTurnPerBendRad, at the slowest ground speed on
// the way (the tightest turn).
double spacing_bound(const PlanLeg& leg, std::size_t from, std::size_t to, const Vec2& wind,
                     double a_max, double tolerance) {
  double ground_speed = std::numeric_limits<double>::infinity();
  for (std::size_t n = from; n <= to; ++n) {
    const Vec2 air(leg.points[n].vx, leg.points[n].vy);
    ground_speed = std::min(ground_speed, (air + wind).norm());
  }
  const double radius = ground_speed * ground_speed / a_max;
  const double sagitta = std::min(tolerance, radius);
  return std::min(2 * std::sqrt(std::max(0.0, 2 * radius * sagitta - sagitta * sagitta)),
                  2 * radius * std::sin(kMostTurnPerBendRad / 2));
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// How far the planned track turns from its heading at sample i to its heading at sample j.
double track_turn(const std::vector<Sample>& s, std::size_t i, std::size_t j) {
  const Vec2 d0 = s[i + 1].q - s[i].q, d1 = s[j].q - s[j - 1].q;
  return std::abs(std::atan2(cross(d0, d1), d0.dot(d1)));
}

// From point `from`, the farthest next point that keeps the straight segment between them
// within the tolerance of the planned track, over a turn of at most kMostTurnPerBendRad:
// the next bend.
std::size_t next_bend(const std::vector<Sample>& s, std::size_t from, std::size_t last,
                      double tolerance) {
  std::size_t bend = from + 1;
  for (std::size_t to = from + 2; to <= last; ++to) {
    const std::size_t i = from * kSamplesPerSlot, j = to * kSamplesPerSlot;
    if (deviation(s, i, j) > tolerance || track_turn(s, i, j) > kMostTurnPerBendRad) break;
    bend = to;
  }
  return bend;
}

// How far along the segment a-b point p is seen: its projection's fraction of it.
double fraction_along(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  return length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
}

struct SpeedSegment {
  std::size_t end;
  double speed;
  double speed_departure;  // the largest |planned - commanded| airspeed along it
  double speed_range;      // the largest planned airspeed less the least
};

// From point `from`, the farthest next point up to `bend` over which one commanded airspeed
// stays within the step of every planned one (at least one slot).
SpeedSegment longest_at_one_speed(const std::vector<Sample>& s, std::size_t from,
                                  std::size_t bend, std::optional<double> held, double step) {
  const std::size_t k = kSamplesPerSlot;
  double lowest = s[from * k].airspeed, highest = lowest;
  SpeedSegment best{from + 1, 0, 0, 0};
  for (std::size_t to = from + 1; to <= bend; ++to) {
    for (std::size_t i = (to - 1) * k + 1; i <= to * k; ++i) {
      lowest = std::min(lowest, s[i].airspeed);
      highest = std::max(highest, s[i].airspeed);
    }
    const std::optional<double> speed = commanded_speed(lowest, highest, held, step);
    if (!speed && to > from + 1) break;
    const double commanded = speed.value_or(0.5 * (lowest + highest));
    best = {to, commanded, std::max(highest - commanded, commanded - lowest), highest - lowest};
  }
  return best;
}

}  // namespace

bool WaypointOptions::IsValid(std::string* field, std::string* message) const {
  if (!(tolerance_m > 0 && tolerance_m <= kLargestToleranceM)) {
    *field = "tolerance_m";
    *message = "must be a number of metres in (0, 10000]";
    return false;
  }
  if (!(speed_step_mps > 0 && speed_step_mps <= kLargestSpeedStepMps)) {
    *field = "speed_step_mps";
    *message = "must be a number of m/s in (0, 100]";
    return false;
  }
  return true;
}

LegWaypoints leg_waypoints(const PlanLeg& leg, const Vec2& wind, double a_max,
                           const WaypointOptions& options, std::optional<double> speed_in_force) {
  LegWaypoints out;
  if (leg.points.empty()) return out;
  const std::vector<Sample> s = track_samples(leg, wind);
  const std::size_t last = leg.points.size() - 1, k = kSamplesPerSlot;
  std::vector<std::size_t> bends = {0};
  while (bends.back() < last) bends.push_back(next_bend(s, bends.back(), last, options.tolerance_m));

  out.points.push_back(0);
  out.positions.push_back(s[0].q);
  std::optional<double> held = speed_in_force;
  for (std::size_t j = 0; j + 1 < bends.size(); ++j) {
    const std::size_t from = bends[j], bend = bends[j + 1];
    const Vec2 &a = s[from * k].q, &b = s[bend * k].q;
    if (bend < last) {
      // Bends are slot points: a segment may fall short of the bound by one slot.
      const double length = (b - a).norm(), next_slot = (s[(bend + 1) * k].q - s[bend * k].q).norm();
      if (length + next_slot < spacing_bound(leg, from, bend, wind, a_max, options.tolerance_m))
        ++out.too_close;
    }
    out.max_deviation_m = std::max(out.max_deviation_m, deviation(s, from * k, bend * k, a, b));
    // Where the airspeed changes, a waypoint on the segment, so the path stays straight.
    for (std::size_t at = from; at < bend;) {
      const SpeedSegment segment = longest_at_one_speed(s, at, bend, held, options.speed_step_mps);
      out.max_speed_departure_mps = std::max(out.max_speed_departure_mps, segment.speed_departure);
      // Beyond the step where the plan changes speed faster than the autopilot can.
      const double duration = static_cast<double>(segment.end - at) * leg.slot_s;
      out.ramps += segment.speed_departure > options.speed_step_mps + 1e-9 &&
                   segment.speed_range > FlightOptions{}.airspeed_rate_mps2 * duration;
      out.points.push_back(segment.end);
      // Where the plan's point is seen on the segment.
      const double f = fraction_along(s[segment.end * k].q, a, b);
      out.positions.push_back(segment.end == bend ? b : Vec2(a + f * (b - a)));
      out.speed_mps.push_back(segment.speed);
      held = segment.speed;
      at = segment.end;
    }
  }
  out.min_spacing_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 2 < out.positions.size(); ++i)  // every segment but the last
    out.min_spacing_m = std::min(out.min_spacing_m, (out.positions[i + 1] - out.positions[i]).norm());
  if (!std::isfinite(out.min_spacing_m)) out.min_spacing_m = 0;
  return out;
}

}  // namespace buoyplan::api
