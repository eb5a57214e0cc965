#include "solver/loiter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/evaluate.h"
#include "solver/paths.h"
#include "solver/refine.h"
#include "solver/schedule_lp.h"

namespace buoyplan {
namespace {

constexpr double kMinRadius = 10.0;  // m
// The circle's turn uses this share of a_max, leaving the optimiser room to steer.
constexpr double kTurnShare = 0.6;
// Ground speeds tried: the endurance speed, then slower (tighter circles, closer to the
// buoys, more data per second) by this factor each.
constexpr double kSpeedStep = 0.8;
constexpr int kSpeeds = 6;
// A loiter sized by its data collects this much more than it needs, so the LP has slack.
constexpr double kDataMargin = 1.05;

Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
Vec2 ccw_tangent(double angle) { return {-std::sin(angle), std::cos(angle)}; }

// The data-weighted centre of the buoys holding data; the middle of the line if none does.
Vec2 loiter_centre(const LoiterRequest& r) {
  Vec2 sum = Vec2::Zero();
  double bits = 0;
  for (const Buoy& b : r.buoys) sum += b.data_bits * b.position, bits += b.data_bits;
  return bits > 0 ? Vec2(sum / bits) : Vec2(0.5 * (r.start + r.end));
}

// Where a straight leg through p touches the counter-clockwise circle (c, radius): the leg
// arrives there (entry) or leaves from there (exit). p inside the circle: its nearest point.
double tangent_angle(const Vec2& c, double radius, const Vec2& p, bool entry) {
  const Vec2 d = p - c;
  const double beta = std::atan2(d.y(), d.x());
  if (d.norm() <= radius) return beta;
  const double alpha = std::acos(radius / d.norm());
  for (double phi : {beta + alpha, beta - alpha}) {
    const Vec2 touch = c + radius * unit(phi);
    if ((entry ? touch - p : p - touch).dot(ccw_tangent(phi)) > 0) return phi;
  }
  return beta;
}

// Start -> entry leg -> `turn` radians counter-clockwise on the circle -> exit leg -> end.
struct Route {
  Vec2 start, centre, end;
  double radius = 0, phi_in = 0, turn = 0;
  double leg_in = 0, leg_out = 0;  // m

  double length() const { return leg_in + radius * turn + leg_out; }

  // Position and unit tangent at arc length s from the start.
  void at(double s, Vec2* position, Vec2* tangent) const {
    const Vec2 entry = centre + radius * unit(phi_in);
    const double phi_out = phi_in + turn;
    const Vec2 exit = centre + radius * unit(phi_out);
    if (s < leg_in) {
      *tangent = (entry - start).normalized();
      *position = start + s * *tangent;
    } else if (s < leg_in + radius * turn) {
      const double phi = phi_in + (s - leg_in) / radius;
      *position = centre + radius * unit(phi);
      *tangent = ccw_tangent(phi);
    } else {
      *tangent = leg_out > 0 ? Vec2((end - exit).normalized()) : ccw_tangent(phi_out);
      *position = exit + std::min(s - leg_in - radius * turn, leg_out) * *tangent;
    }
  }
};

// The route with `laps` whole turns beyond the least turn from the entry to the exit point.
Route route_with_laps(const LoiterRequest& r, const Vec2& centre, double radius, int laps) {
  Route route{r.start, centre, r.end, radius};
  route.phi_in = tangent_angle(centre, radius, r.start, true);
  const double phi_out = tangent_angle(centre, radius, r.end, false);
  route.turn = std::fmod(phi_out - route.phi_in + 4 * M_PI, 2 * M_PI) + 2 * M_PI * laps;
  route.leg_in = (centre + radius * unit(route.phi_in) - r.start).norm();
  route.leg_out = (centre + radius * unit(phi_out) - r.end).norm();
  return route;
}

// The route flown at one ground speed in `duration`, sampled on the nominal grid.
Trajectory fly(const Route& route, double duration, const Vec2& wind, double nominal_slot_s) {
  const int slots = slots_for(duration, nominal_slot_s);
  const double speed = route.length() / duration;
  Trajectory t;
  t.slot_s = duration / slots;
  Vec2 position, tangent;
  for (int n = 0; n <= slots; ++n) {
    route.at(route.length() * n / slots, &position, &tangent);
    t.q.push_back(position);
    t.v.push_back(speed * tangent - wind);
  }
  t.q.back() = route.end;
  accelerations_from_airspeed(t);
  return t;
}

struct Candidate {
  Trajectory trajectory;
  double ranked_energy = std::numeric_limits<double>::infinity();
};

Candidate rank(const LoiterRequest& r, Trajectory t) {
  const ScheduleResult lp = schedule_lp(r.buoys, r.params, t);
  const Evaluation e = evaluate(r.buoys, r.wind, r.params, r.boundary, t, lp.schedule);
  return {std::move(t), ranked_energy(e)};
}

// The loiter at ground speed `speed` about a circle of `radius`: in the fixed duration
// (whole laps, the speed adjusted to fit), or as many laps as the data needs.
std::optional<Trajectory> loiter_at(const LoiterRequest& r, const Vec2& centre, double radius,
                                    double speed) {
  const Route bare = route_with_laps(r, centre, radius, 0);
  int laps = 0;
  double duration = 0;
  if (r.duration_s) {
    const double spare = speed * *r.duration_s - bare.length();
    laps = std::max(0, static_cast<int>(std::lround(spare / (2 * M_PI * radius))));
    duration = *r.duration_s;
  } else {
    // One lap rated by the LP; the data collected grows about in proportion to the laps.
    const Route one = route_with_laps(r, centre, radius, 1);
    const Trajectory t = fly(one, one.length() / speed, r.wind, r.params.slot_s);
    const double ratio = schedule_lp(r.buoys, r.params, t).min_ratio;
    if (!(ratio > 0)) return std::nullopt;
    const double needed = kDataMargin * t.duration_s() / ratio;
    const double lap_s = 2 * M_PI * radius / speed;
    laps = std::max(0, static_cast<int>(std::ceil((needed - bare.length() / speed) / lap_s)));
    duration = route_with_laps(r, centre, radius, laps).length() / speed;
  }
  const Route route = route_with_laps(r, centre, radius, laps);
  const double flown = route.length() / duration;  // the ground speed that fits
  const double w = r.wind.norm();
  const bool airspeed_ok =
      flown >= min_airspeed(r.params, r.wind) + w - 1e-9 && flown <= r.params.v_max - w + 1e-9;
  if (!airspeed_ok || flown * flown > r.params.a_max * radius) return std::nullopt;
  return fly(route, duration, r.wind, r.params.slot_s);
}

std::optional<Candidate> best_loiter(const LoiterRequest& r) {
  const Parameters& p = r.params;
  const double w = r.wind.norm();
  const double lo = min_airspeed(p, r.wind) + w, hi = p.v_max - w;
  if (!(lo <= hi)) return std::nullopt;
  const Vec2 centre = loiter_centre(r);
  double spread = 0;
  for (const Buoy& b : r.buoys)
    if (b.data_bits > 0) spread = std::max(spread, (b.position - centre).norm());
  const double endurance = std::pow(p.C / (3 * p.A), 0.25);  // least A v^3 + C / v
  std::optional<Candidate> best;
  for (int i = 0; i < kSpeeds; ++i) {
    const double speed = std::clamp(endurance * std::pow(kSpeedStep, i), lo, hi);
    const double radius = std::max({kMinRadius, spread, speed * speed / (kTurnShare * p.a_max)});
    std::optional<Trajectory> t = loiter_at(r, centre, radius, speed);
    if (!t) continue;
    Candidate c = rank(r, std::move(*t));
    if (!best || c.ranked_energy < best->ranked_energy) best = std::move(c);
    if (speed <= lo) break;
  }
  return best;
}

}  // namespace

std::optional<Trajectory> loiter_path(const LoiterRequest& r) {
  std::optional<Candidate> best = best_loiter(r);
  if (!best) return std::nullopt;
  return std::move(best->trajectory);
}

std::optional<InfeasibilityBound> infeasibility_bound(const Scenario& sc) {
  const TransitMission& m = std::get<TransitMission>(sc.mission);
  if (!m.duration_s) return std::nullopt;  // a free duration can always be longer
  const double T = *m.duration_s;
  const Parameters& p = sc.params;
  // The evaluator's tolerances widen what a flight may do, so they widen the bounds too.
  const Tolerances tol;
  const int slots = slots_for(T, p.slot_s);
  double bits = 0;
  for (const Buoy& b : sc.buoys) bits += b.data_bits;
  const double most_bits = (T + slots * tol.time_s) * rate_at_squared_distance(p, 0.0);
  if (bits * (1 - tol.throughput_relative) > most_bits)
    return InfeasibilityBound{"data_volume", "bit", bits, most_bits};
  const double reach = (m.end - m.start - sc.wind * T).norm();
  const double most_reach = (p.v_max + tol.velocity_mps) * T + (slots + 2) * tol.position_m;
  if (reach > most_reach) return InfeasibilityBound{"reach", "m", reach, most_reach};
  return std::nullopt;
}

}  // namespace buoyplan
