#include "solver/loiter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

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

// A leg from p0 heading d0 to p1 heading d1 (unit vectors): a cubic Hermite curve, a
// straight line when the headings agree with the chord. Curved legs let a loiter leave the
// start and reach the end with the same velocity, as a transit without stated end
// velocities requires (v[0] = v[N]): with straight tangent legs the loiter violated that
// tie by 2 v sin(alpha), 15.4 m/s on the 6 Gbit flight, and no loiter passed the evaluator.
class Leg {
 public:
  Leg() = default;
  Leg(const Vec2& p0, const Vec2& d0, const Vec2& p1, const Vec2& d1)
      : p0_(p0), p1_(p1), m0_((p1 - p0).norm() * d0), m1_((p1 - p0).norm() * d1) {
    arc_.push_back(0);
    Vec2 last = p0;
    for (int i = 1; i <= kPieces; ++i) {
      const Vec2 p = position(static_cast<double>(i) / kPieces);
      arc_.push_back(arc_.back() + (p - last).norm());
      last = p;
    }
  }
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }

  // Position and unit tangent at arc length s along the leg.
  void at(double s, Vec2* position_out, Vec2* tangent) const {
    const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
    const int i = std::clamp(static_cast<int>(it - arc_.begin()) - 1, 0, kPieces - 1);
    const double piece = arc_[i + 1] - arc_[i];
    const double f = piece > 0 ? std::clamp((s - arc_[i]) / piece, 0.0, 1.0) : 0.0;
    const double u = (i + f) / kPieces;
    *position_out = position(u);
    const Vec2 d = derivative(u);
    *tangent = d.norm() > 0 ? Vec2(d.normalized()) : Vec2((p1_ - p0_).normalized());
  }

 private:
  static constexpr int kPieces = 256;  // arc length to well below a slot's flight
  Vec2 position(double u) const {
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * p0_ + (u3 - 2 * u2 + u) * m0_ + (3 * u2 - 2 * u3) * p1_ +
           (u3 - u2) * m1_;
  }
  Vec2 derivative(double u) const {
    const double u2 = u * u;
    return (6 * u2 - 6 * u) * p0_ + (3 * u2 - 4 * u + 1) * m0_ + (6 * u - 6 * u2) * p1_ +
           (3 * u2 - 2 * u) * m1_;
  }
  Vec2 p0_ = Vec2::Zero(), p1_ = Vec2::Zero(), m0_ = Vec2::Zero(), m1_ = Vec2::Zero();
  std::vector<double> arc_;
};

// Start -> entry leg -> `turn` radians counter-clockwise on the circle -> exit leg -> end.
struct Route {
  Vec2 centre;
  double radius = 0, phi_in = 0, turn = 0;
  Leg in, out;

  double arc() const { return radius * turn; }
  double length() const { return in.length() + arc() + out.length(); }

  // Position and unit tangent at arc length s from the start.
  void at(double s, Vec2* position, Vec2* tangent) const {
    if (s < in.length()) return in.at(s, position, tangent);
    if (s < in.length() + arc()) {
      const double phi = phi_in + (s - in.length()) / radius;
      *position = centre + radius * unit(phi);
      *tangent = ccw_tangent(phi);
      return;
    }
    out.at(std::min(s - in.length() - arc(), out.length()), position, tangent);
  }
};

// The ground headings at the start and at the end: the stated end velocities', else one
// heading for both ends (the tie v[0] = v[N]), the mean of the straight tangent legs'.
std::pair<Vec2, Vec2> end_headings(const LoiterRequest& r, const Vec2& leg_in,
                                   const Vec2& leg_out) {
  const Boundary& b = r.boundary;
  const auto ground = [&](const Vec2& air) { return Vec2((air + r.wind).normalized()); };
  if (b.start_velocity && b.end_velocity)
    return {ground(*b.start_velocity), ground(*b.end_velocity)};
  if (b.start_velocity || b.end_velocity) {
    const Vec2 d = ground(b.start_velocity ? *b.start_velocity : *b.end_velocity);
    return {d, d};
  }
  const Vec2 mean = leg_in + leg_out;
  const Vec2 d =
      mean.norm() > 1e-6 ? Vec2(mean.normalized()) : Vec2((r.end - r.start).normalized());
  return {d, d};
}

// The route with `laps` whole turns beyond the least turn from the entry to the exit point.
Route route_with_laps(const LoiterRequest& r, const Vec2& centre, double radius, int laps) {
  Route route;
  route.centre = centre;
  route.radius = radius;
  route.phi_in = tangent_angle(centre, radius, r.start, true);
  const double phi_out = tangent_angle(centre, radius, r.end, false);
  route.turn = std::fmod(phi_out - route.phi_in + 4 * M_PI, 2 * M_PI) + 2 * M_PI * laps;
  const Vec2 entry = centre + radius * unit(route.phi_in), exit = centre + radius * unit(phi_out);
  const Vec2 t_in = ccw_tangent(route.phi_in), t_out = ccw_tangent(phi_out);
  const auto [d_start, d_end] = end_headings(r, t_in, t_out);
  route.in = Leg(r.start, d_start, entry, t_in);
  route.out = Leg(exit, t_out, r.end, d_end);
  return route;
}

// The route flown at one ground speed in `duration`, sampled on the nominal grid. The
// positions integrate the velocities as the dynamics rows do (trapezoids), so the path
// meets the evaluator's 1 mm tolerance, which positions sampled on the curve missed (by up
// to 9 cm on the 6 Gbit flight); where the integration misses the end point, one constant
// ground velocity added at every point closes the gap and keeps v[0] = v[N].
Trajectory fly(const Route& route, const Vec2& end, double duration, const Vec2& wind,
               double nominal_slot_s) {
  const int slots = slots_for(duration, nominal_slot_s);
  const double speed = route.length() / duration;
  Trajectory t;
  t.slot_s = duration / slots;
  Vec2 position, tangent;
  for (int n = 0; n <= slots; ++n) {
    route.at(route.length() * n / slots, &position, &tangent);
    if (n == 0) t.q.push_back(position);
    t.v.push_back(speed * tangent - wind);
  }
  for (int n = 0; n < slots; ++n)
    t.q.push_back(t.q[n] + 0.5 * t.slot_s * (t.v[n] + t.v[n + 1] + 2 * wind));
  const Vec2 drift = (end - t.q.back()) / duration;
  for (int n = 0; n <= slots; ++n) {
    t.v[n] += drift;
    t.q[n] += n * t.slot_s * drift;
  }
  accelerations_from_airspeed(t);
  return t;
}

struct Candidate {
  Trajectory trajectory;
  double ranked_energy = std::numeric_limits<double>::infinity();
};

Candidate rank(const LoiterRequest& r, Trajectory t) {
  const ScheduleResult lp = schedule_lp(r.buoys, r.params, t, r.deadline);
  const Evaluation e = evaluate(r.buoys, r.wind, r.params, r.boundary, t, lp.schedule);
  return {std::move(t), ranked_energy(e)};
}

// Whether a flight of that duration stays within the grid the solver allows.
bool fits(const LoiterRequest& r, double duration_s) {
  return duration_s / r.params.slot_s <= r.max_slots;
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
    if (!fits(r, one.length() / speed)) return std::nullopt;
    const Trajectory t = fly(one, r.end, one.length() / speed, r.wind, r.params.slot_s);
    const double ratio = max_min_ratio(r.buoys, r.params, t, r.deadline);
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
  if (!airspeed_ok || flown * flown > r.params.a_max * radius || !fits(r, duration))
    return std::nullopt;
  return fly(route, r.end, duration, r.wind, r.params.slot_s);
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
  for (int i = 0; i < kSpeeds && std::chrono::steady_clock::now() <= r.deadline; ++i) {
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
