#include "solver/flight_sim.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace buoyplan {
namespace {

// A segment's end is reached within this much of its parameter: it absorbs the rounding of a
// step that ends on a point, so the next step starts on the next segment with its clock.
constexpr double kAtEnd = 1e-9;
// Steps of the integration of the position along the path, per step of the clock. The
// midpoint rule is exact when the ground speed along the curve is constant in its parameter
// (any plan flown in its own wind), so few are needed.
constexpr int kSubsteps = 4;

PathPart track_part(const Trajectory& t, const Schedule& s, const Vec2& planned_wind) {
  PathPart part;
  part.points = t.q;
  for (int n = 0; n < t.num_slots(); ++n) {
    const double T = t.slot_length(n);
    PathSegment segment;
    // The slot's parabola q[n] + (v[n] + w) tau + a tau^2 / 2 as a Bezier curve: its control
    // point lies half a slot along the starting ground velocity.
    segment.control = t.q[n] + (t.v[n] + planned_wind) * T / 2;
    segment.air_start = t.v[n];
    segment.air_end = t.v[n + 1];
    segment.step_s = T;
    for (Eigen::Index k = 0; k < s.tau.cols(); ++k) segment.shares.push_back(s.tau(n, k) / T);
    part.segments.push_back(std::move(segment));
  }
  return part;
}

// Empty when every part has one segment between each two points, each with a positive,
// finite clock; else what is wrong. A step of no time would never end the flight.
std::string check_path(const FlyablePath& path) {
  for (const PathPart* part : {&path.entry, &path.lap}) {
    if (!part->points.empty() && part->segments.size() + 1 != part->points.size())
      return "a path part needs one segment between each two points";
    for (const PathSegment& segment : part->segments)
      if (!(std::isfinite(segment.step_s) && segment.step_s > 0))
        return "step_s must be positive and finite";
  }
  if (path.laps < 0) return "laps must not be negative";
  return {};
}

// Two points in one place with no curve between them: nothing to fly.
bool stands_still(const PathPart& part, std::size_t i) {
  const PathSegment& segment = part.segments[i];
  return part.points[i] == part.points[i + 1] &&
         (!segment.control || *segment.control == part.points[i]);
}

// The whole flight as one part: the entry, then the lap `laps` times, each lap joined at its
// first point (the last of the part before), without segments that stand still.
PathPart unrolled(const FlyablePath& path) {
  PathPart route;
  auto append = [&route](const PathPart& part) {
    if (part.points.empty()) return;
    if (route.points.empty()) route.points.push_back(part.points.front());
    for (std::size_t i = 0; i < part.segments.size(); ++i) {
      if (stands_still(part, i)) continue;
      route.points.push_back(part.points[i + 1]);
      route.segments.push_back(part.segments[i]);
    }
  };
  append(path.entry);
  for (int lap = 0; lap < path.laps; ++lap) append(path.lap);
  return route;
}

// The ground speed along direction d that keeps the airspeed at `airspeed` in wind w:
// |g d - w| = airspeed, the positive root. nullopt when the crosswind alone exceeds the
// airspeed or the headwind stops the aircraft: the path cannot be held.
std::optional<double> ground_speed(const Vec2& d, double airspeed, const Vec2& w) {
  const double cross = d.x() * w.y() - d.y() * w.x();
  const double root2 = airspeed * airspeed - cross * cross;
  if (root2 < 0) return std::nullopt;
  const double g = d.dot(w) + std::sqrt(root2);
  if (!(g > 0)) return std::nullopt;  // a NaN wind too: never a flight that cannot end
  return g;
}

void record(std::vector<Breach>& breaches, BreachKind kind, double excess, double time_s,
            const Vec2& position) {
  Breach* breach = nullptr;
  for (Breach& b : breaches)
    if (b.kind == kind) breach = &b;
  if (!breach) breach = &breaches.emplace_back(Breach{kind});
  ++breach->steps;
  if (excess > breach->worst_excess) {
    breach->worst_excess = excess;
    breach->time_s = time_s;
    breach->position = position;
  }
}

// Segment `index` of the route at its parameter u: where it is, its ground tangent dB/du and
// the airspeed held there.
struct CurvePoint {
  Vec2 position, tangent;
  double airspeed;
};

CurvePoint on_segment(const PathPart& route, std::size_t index, double u) {
  const Vec2& p0 = route.points[index];
  const Vec2& p1 = route.points[index + 1];
  const PathSegment& segment = route.segments[index];
  const Vec2 c = segment.control.value_or((p0 + p1) / 2);
  const Vec2 position = (1 - u) * (1 - u) * p0 + 2 * u * (1 - u) * c + u * u * p1;
  const Vec2 tangent = 2 * (1 - u) * (c - p0) + 2 * u * (p1 - c);
  const double airspeed = (segment.air_start + (segment.air_end - segment.air_start) * u).norm();
  return {position, tangent, airspeed};
}

class Flight {
 public:
  Flight(const PathPart& route, const std::vector<Buoy>& buoys, const WindField& wind,
         const Parameters& params)
      : route_(route), buoys_(buoys), wind_(wind), params_(params) {
    result_.collected_bits.assign(buoys.size(), 0.0);
  }

  // Steps until the route's end, or until the wind makes the path impossible to hold.
  void fly() {
    bool flying = record_point(0.0);
    while (flying && index_ < route_.segments.size()) flying = step();
  }

  FlightResult& result() { return result_; }

 private:
  // du/dt at (index_, u) in wind w: the ground speed that holds the airspeed, over |dB/du|.
  std::optional<double> parameter_rate(double u, const Vec2& w) const {
    const CurvePoint p = on_segment(route_, index_, u);
    const double tangent_norm = p.tangent.norm();
    // Where a curve stands still (a cusp): passed in no time.
    if (tangent_norm == 0) return std::numeric_limits<double>::infinity();
    const std::optional<double> g = ground_speed(p.tangent / tangent_norm, p.airspeed, w);
    if (!g) return std::nullopt;
    return *g / tangent_norm;
  }

  void skip_finished_segments() {
    while (index_ < route_.segments.size() && u_ >= 1 - kAtEnd) {
      u_ = 0;
      ++index_;
    }
  }

  // The flown point at time t: where the aircraft is and its air velocity there.
  bool record_point(double t) {
    const Vec2 w = wind_(t);
    const bool at_end = index_ == route_.segments.size();
    const CurvePoint p = on_segment(route_, at_end ? index_ - 1 : index_, at_end ? 1.0 : u_);
    const Vec2 d = p.tangent.normalized();
    const std::optional<double> g = ground_speed(d, p.airspeed, w);
    if (!g) return cannot_hold(t, p.position, d, p.airspeed, w);
    result_.trajectory.q.push_back(p.position);
    result_.trajectory.v.push_back(*g * d - w);
    result_.trajectory.t.push_back(t);
    return true;
  }

  bool cannot_hold(double t, const Vec2& where, const Vec2& d, double airspeed, const Vec2& w) {
    const double cross = std::abs(d.x() * w.y() - d.y() * w.x());
    record(result_.breaches, BreachKind::kCannotHoldPath, std::max(cross - airspeed, 0.0), t,
           where);
    result_.completed = false;
    return false;
  }

  // One step of the clock of the segment it starts on: the buoys transmit by the shares of
  // each segment it passes, at the rate of the step's first point (as the evaluator takes
  // slot n's rate at q[n]). The wind is the step's first instant's. False when the path
  // cannot be held.
  bool step() {
    const double t0 = result_.trajectory.t.back();
    const Vec2 q0 = result_.trajectory.q.back();
    const Vec2 w = wind_(t0);
    std::vector<double> rates;
    for (const Buoy& b : buoys_) rates.push_back(rate(params_, q0, b.position));

    const double step_s = route_.segments[index_].step_s;
    const double substep_s = step_s / kSubsteps;
    double remaining = step_s;
    while (remaining > 0 && index_ < route_.segments.size()) {
      const double dt = std::min(substep_s, remaining);
      const std::optional<double> start_rate = parameter_rate(u_, w);
      const std::optional<double> mid_rate =
          start_rate ? parameter_rate(std::min(u_ + *start_rate * dt / 2, 1.0), w) : start_rate;
      if (!mid_rate) {
        const CurvePoint p = on_segment(route_, index_, u_);
        return cannot_hold(t0, p.position, p.tangent.normalized(), p.airspeed, w);
      }
      const bool reaches_end = u_ + *mid_rate * dt >= 1 - kAtEnd;
      const double time = reaches_end ? std::min(dt, (1 - u_) / *mid_rate) : dt;
      const std::vector<double>& shares = route_.segments[index_].shares;
      for (std::size_t k = 0; k < buoys_.size() && k < shares.size(); ++k)
        result_.collected_bits[k] += time * shares[k] * rates[k];
      remaining -= time;
      u_ = reaches_end ? 1.0 : u_ + *mid_rate * dt;
      skip_finished_segments();
    }
    return record_point(t0 + step_s - std::max(remaining, 0.0));
  }

  const PathPart& route_;
  const std::vector<Buoy>& buoys_;
  const WindField& wind_;
  const Parameters& params_;
  std::size_t index_ = 0;  // the segment the aircraft is on
  double u_ = 0;           // and its curve parameter there
  FlightResult result_;
};

// Accelerations, energy and breaches of the flown points, by model.h's power (the
// evaluator's |P|) on each step.
void judge(FlightResult& r, const Parameters& params, const Tolerances& tolerances) {
  Trajectory& t = r.trajectory;
  for (std::size_t n = 0; n + 1 < t.q.size(); ++n) {
    const double h = t.t[n + 1] - t.t[n];
    t.a.push_back((t.v[n + 1] - t.v[n]) / h);
    r.energy_J += power(params, t.v[n], t.a[n], h) * h;
    const double excess = t.a[n].norm() - params.a_max;
    if (excess > tolerances.acceleration_mps2)
      record(r.breaches, BreachKind::kAboveMaxAcceleration, excess, t.t[n], t.q[n]);
  }
  for (std::size_t n = 0; n < t.v.size(); ++n) {
    const double speed = t.v[n].norm();
    if (params.v_stall - speed > tolerances.velocity_mps)
      record(r.breaches, BreachKind::kBelowStall, params.v_stall - speed, t.t[n], t.q[n]);
    if (speed - params.v_max > tolerances.velocity_mps)
      record(r.breaches, BreachKind::kAboveMaxAirspeed, speed - params.v_max, t.t[n], t.q[n]);
  }
  if (!t.t.empty()) r.duration_s = t.t.back() - t.t.front();
}

}  // namespace

PathSegment PathSegment::straight(double airspeed_mps, std::vector<double> shares,
                                  double step_s) {
  PathSegment segment;
  segment.air_start = segment.air_end = Vec2(airspeed_mps, 0);
  segment.shares = std::move(shares);
  segment.step_s = step_s;
  return segment;
}

WindField constant_wind(const Vec2& wind) {
  return [wind](double) { return wind; };
}

FlyablePath track_path(const FlownPlan& plan, const Vec2& planned_wind) {
  FlyablePath path;
  if (plan.entry) path.entry = track_part(*plan.entry, plan.entry_schedule, planned_wind);
  path.lap = track_part(plan.trajectory, plan.schedule, planned_wind);
  path.laps = plan.laps;
  return path;
}

const char* to_string(BreachKind kind) {
  switch (kind) {
    case BreachKind::kBelowStall: return "below_stall";
    case BreachKind::kAboveMaxAirspeed: return "above_max_airspeed";
    case BreachKind::kAboveMaxAcceleration: return "above_max_acceleration";
    case BreachKind::kCannotHoldPath: return "cannot_hold_path";
  }
  return "unknown";
}

FlightResult fly(const FlyablePath& path, const std::vector<Buoy>& buoys, const WindField& wind,
                 const Parameters& params, const Tolerances& tolerances) {
  if (const std::string problem = check_path(path); !problem.empty())
    throw std::invalid_argument(problem);
  const PathPart route = unrolled(path);
  if (route.segments.empty()) return {};
  Flight flight(route, buoys, wind, params);
  flight.fly();
  FlightResult& r = flight.result();
  judge(r, params, tolerances);
  return std::move(r);
}

}  // namespace buoyplan
