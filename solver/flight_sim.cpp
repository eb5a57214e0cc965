#include "solver/flight_sim.h"

#include <algorithm>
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

// The ground speed g along direction t that keeps the airspeed at `airspeed` in wind w, times
// |t|, given length2 = |t|^2 (1 for a unit t: g itself): |g t / |t| - w| = airspeed, the
// positive root g |t| = t.w + sqrt(airspeed^2 |t|^2 - (t x w)^2). Scaled so that the rate
// along a curve, g / |t| = g |t| / |t|^2, takes no |t|: each substep waits on two such rates
// in a row, and a square root and a division fewer each is a sixth of a flight's time.
// nullopt when the crosswind alone exceeds the airspeed or the headwind stops the aircraft:
// the path cannot be held.
std::optional<double> ground_speed_times_length(const Vec2& t, double length2, double airspeed,
                                                const Vec2& w) {
  const double cross = t.x() * w.y() - t.y() * w.x();
  const double root2 = airspeed * airspeed * length2 - cross * cross;
  if (root2 < 0) return std::nullopt;
  const double g = t.dot(w) + std::sqrt(root2);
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

// A circular arc: its points are center + radius (cos a, sin a), a from `from_angle` through
// `sweep` (radians, counter-clockwise positive).
struct Arc {
  Vec2 center;
  double radius, from_angle, sweep;
};

// One piece of the flown route: a segment of the path, or a part of one (a straight segment
// trimmed where the arcs of its corners take over), or half of a corner's arc (the half
// before the corner belongs to the segment that ends there, the other to the next).
struct Piece {
  Vec2 start, end;
  std::optional<Vec2> control;  // a plan's parabola
  std::optional<Arc> arc;
  Vec2 air_start, air_end;
  const std::vector<double>* shares;
  double step_s;
  // A waypoint segment's: the autopilot moves the airspeed toward the one asked at its
  // rate. A plan's own slot is flown at its airspeeds exactly.
  bool commanded;
};

using Route = std::vector<Piece>;

Route pieces(const PathPart& part) {
  Route route;
  for (std::size_t i = 0; i < part.segments.size(); ++i) {
    const PathSegment& s = part.segments[i];
    route.push_back({part.points[i], part.points[i + 1], s.control, std::nullopt, s.air_start,
                     s.air_end, &s.shares, s.step_s, !s.control});
  }
  return route;
}

bool is_line(const Piece& piece) { return !piece.control && !piece.arc; }

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Straight pieces in line, one after the other: one straight stretch of the flown path
// (the waypoints between them change the airspeed or the TDMA shares, not the heading).
// A piece that is not straight is a run of its own.
struct Run {
  std::size_t first, end;    // pieces [first, end)
  std::vector<double> from;  // where each piece starts along the run, m; from[end - first]: its length
  bool straight;
};

std::vector<Run> runs(const Route& route) {
  std::vector<Run> out;
  for (std::size_t i = 0; i < route.size(); ++i) {
    const Piece& p = route[i];
    const double length = (p.end - p.start).norm();
    Run* run = out.empty() ? nullptr : &out.back();
    const bool continues = run && run->straight && is_line(p) && [&] {
      const Piece& before = route[i - 1];
      const Vec2 d0 = (before.end - before.start).normalized(), d1 = (p.end - p.start) / length;
      return std::abs(cross(d0, d1)) < 1e-9 && d0.dot(d1) > 0;
    }();
    if (!continues) run = &out.emplace_back(Run{i, i, {0.0}, is_line(p)});
    run->end = i + 1;
    run->from.push_back(run->from.back() + length);
  }
  return out;
}

// The corner between straight runs `in` and `out` (in's end is out's start): the heading
// into it, the turn there and how far before and after the corner its arc meets the runs
// (0 where they are in line).
struct Corner {
  Vec2 at, d0;
  double turn = 0;
  double reach = 0;
};

Corner corner(const Route& route, const Run& in, const Run& out) {
  const Piece &last_in = route[in.end - 1], &first_out = route[out.first];
  const Vec2 d0 = (last_in.end - last_in.start).normalized();
  const Vec2 d1 = (first_out.end - first_out.start).normalized();
  return {last_in.end, d0, std::atan2(cross(d0, d1), d0.dot(d1))};
}

// The autopilot turns on the widest arc the waypoints leave room for: a run between two
// corners is shared between their arcs in proportion to tan(turn / 2), so both turn on the
// same radius where they meet (waypoints along a curve are flown along it); of a first or
// last run, its corner has half. How tight that is, the breaches tell.
void share_runs(const std::vector<Run>& rs, std::vector<Corner>& corners) {
  std::vector<double> wants;  // tan(turn / 2), short of a reversal's infinity
  for (Corner& c : corners) {
    wants.push_back(std::tan(std::min(std::abs(c.turn) / 2, M_PI / 2 - 1e-6)));
    c.reach = wants.back() > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  }
  for (std::size_t r = 0; r < rs.size(); ++r) {
    const double before = r > 0 ? wants[r - 1] : 0.0, after = r < wants.size() ? wants[r] : 0.0;
    // At the route's ends, as if a corner like this one were there.
    const double length = rs[r].from.back() / (r == 0 || r + 1 == rs.size() ? 2 : 1);
    if (before > 0)
      corners[r - 1].reach = std::min(corners[r - 1].reach, length * before / (before + after));
    if (after > 0) corners[r].reach = std::min(corners[r].reach, length * after / (before + after));
  }
}

Arc corner_arc(const Corner& c) {
  const double radius = c.reach / std::tan(std::min(std::abs(c.turn) / 2, M_PI / 2 - 1e-6));
  const Vec2 meets_in = c.at - c.reach * c.d0;
  const Vec2 to_center = c.turn > 0 ? Vec2(-c.d0.y(), c.d0.x()) : Vec2(c.d0.y(), -c.d0.x());
  const Vec2 center = meets_in + radius * to_center;
  const Vec2 from = meets_in - center;
  return Arc{center, radius, std::atan2(from.y(), from.x()), c.turn};
}

Vec2 arc_point(const Arc& arc, double u) {
  const double angle = arc.from_angle + arc.sweep * u;
  return arc.center + arc.radius * Vec2(std::cos(angle), std::sin(angle));
}

// Part [u0, u1] of an arc.
Arc sub_arc(const Arc& arc, double u0, double u1) {
  return {arc.center, arc.radius, arc.from_angle + arc.sweep * u0, arc.sweep * (u1 - u0)};
}

// A straight run flown between the arcs of its corners: along it, [0, reach_in] is the
// second half of the arc into it, [length - reach_out, length] the first half of the arc
// out of it, the rest its line.
struct FlownRun {
  const Run& run;
  Vec2 start, direction;
  std::optional<Arc> arc_in, arc_out;  // the halves
  double reach_in, reach_out;
};

// Piece `i` of a straight run, over the flown run: a piece for each part of it that lies on
// the arc in, the line, the arc out; each keeps the piece's command and shares.
void add_flown(const Route& route, std::size_t i, const FlownRun& f, Route& out) {
  const Piece& piece = route[i];
  const double s0 = f.run.from[i - f.run.first], s1 = f.run.from[i - f.run.first + 1];
  const double length = f.run.from.back();
  const auto air_at = [&](double s) {
    return Vec2(piece.air_start + (piece.air_end - piece.air_start) * ((s - s0) / (s1 - s0)));
  };
  const auto add = [&](double from, double to, const std::optional<Arc>& arc, double arc_from,
                       double arc_length) {
    from = std::max(from, s0), to = std::min(to, s1);
    if (!(to > from)) return;
    Piece part = piece;
    part.air_start = air_at(from), part.air_end = air_at(to);
    if (arc) {
      part.arc = sub_arc(*arc, (from - arc_from) / arc_length, (to - arc_from) / arc_length);
      part.start = arc_point(*part.arc, 0), part.end = arc_point(*part.arc, 1);
    } else {
      part.start = f.start + from * f.direction, part.end = f.start + to * f.direction;
    }
    out.push_back(part);
  };
  if (f.arc_in) add(0, f.reach_in, f.arc_in, 0, f.reach_in);
  add(f.reach_in, length - f.reach_out, std::nullopt, 0, 0);
  if (f.arc_out) add(length - f.reach_out, length, f.arc_out, length - f.reach_out, f.reach_out);
}

// The route with every corner between two straight runs flown as an arc, the half before
// the corner on the run into it, the other on the run out; straight pieces in line keep
// their own commands and shares along the arcs and lines that fly them.
Route with_corner_arcs(const Route& lines) {
  const std::vector<Run> rs = runs(lines);
  std::vector<Corner> corners(rs.empty() ? 0 : rs.size() - 1);  // [r]: at the end of run r
  for (std::size_t r = 0; r + 1 < rs.size(); ++r)
    if (rs[r].straight && rs[r + 1].straight)
      corners[r] = corner(lines, rs[r], rs[r + 1]);
  share_runs(rs, corners);
  std::vector<std::optional<Arc>> arcs(rs.size());
  std::vector<double> reach(rs.size(), 0.0);
  for (std::size_t r = 0; r < corners.size(); ++r)
    if (corners[r].reach > 0) arcs[r] = corner_arc(corners[r]), reach[r] = corners[r].reach;
  Route route;
  for (std::size_t r = 0; r < rs.size(); ++r) {
    const Run& run = rs[r];
    if (!run.straight) {
      route.push_back(lines[run.first]);
      continue;
    }
    const Piece& first = lines[run.first];
    FlownRun f{run, first.start, (first.end - first.start).normalized(), std::nullopt,
               std::nullopt, 0, reach[r]};
    if (r > 0 && arcs[r - 1]) f.arc_in = sub_arc(*arcs[r - 1], 0.5, 1), f.reach_in = reach[r - 1];
    if (arcs[r]) f.arc_out = sub_arc(*arcs[r], 0, 0.5);
    for (std::size_t i = run.first; i < run.end; ++i) add_flown(lines, i, f, route);
  }
  return route;
}

// Piece `index` of the route at its parameter u: where it is, its ground tangent dB/du and
// the airspeed asked there.
struct CurvePoint {
  Vec2 position, tangent;
  double airspeed;
};

CurvePoint on_piece(const Piece& piece, double u) {
  const double airspeed = (piece.air_start + (piece.air_end - piece.air_start) * u).norm();
  if (piece.arc) {
    const Arc& arc = *piece.arc;
    const double angle = arc.from_angle + arc.sweep * u;
    const Vec2 radial(std::cos(angle), std::sin(angle));
    return {arc.center + arc.radius * radial,
            arc.radius * arc.sweep * Vec2(-radial.y(), radial.x()), airspeed};
  }
  const Vec2& p0 = piece.start;
  const Vec2& p1 = piece.end;
  const Vec2 c = piece.control.value_or((p0 + p1) / 2);
  const Vec2 position = (1 - u) * (1 - u) * p0 + 2 * u * (1 - u) * c + u * u * p1;
  const Vec2 tangent = 2 * (1 - u) * (c - p0) + 2 * u * (p1 - c);
  return {position, tangent, airspeed};
}

// The airspeed after `dt` of moving from `airspeed` toward `asked` at `rate`.
double approach(double airspeed, double asked, double rate, double dt) {
  const double most = rate * dt;
  return airspeed + std::clamp(asked - airspeed, -most, most);
}

class Flight {
 public:
  Flight(const Route& route, const std::vector<Buoy>& buoys, const WindField& wind,
         const Parameters& params, const FlightOptions& options)
      : route_(route), buoys_(buoys), wind_(wind), params_(params), options_(options),
        here_(on_piece(route.front(), 0)), airspeed_(here_.airspeed) {
    result_.collected_bits.assign(buoys.size(), 0.0);
    rates_.resize(buoys.size());
  }

  // Steps until the route's end, until the wind makes the path impossible to hold, or until
  // the step cap.
  void fly() {
    bool flying = record_point(0.0);
    for (long steps = 0; flying && index_ < route_.size(); ++steps) {
      if (steps == options_.max_steps) {
        cannot_hold(result_.trajectory.t.back(), here_.position, here_.tangent.normalized(),
                    flown_airspeed(here_), sensed_);
        return;
      }
      flying = step();
    }
  }

  FlightResult& result() { return result_; }

 private:
  // On a waypoint segment, the airspeed the autopilot has reached; else the plan's.
  double flown_airspeed(const CurvePoint& p) const {
    return route_[std::min(index_, route_.size() - 1)].commanded ? airspeed_ : p.airspeed;
  }

  // du/dt at point p of `piece` in wind w: the ground speed that holds the airspeed (the
  // flown one of a waypoint segment when given), over |dB/du|.
  static std::optional<double> parameter_rate(const Piece& piece, const CurvePoint& p,
                                              const Vec2& w, double commanded_airspeed) {
    const double length2 = p.tangent.squaredNorm();
    // Where a curve stands still (a cusp): passed in no time.
    if (length2 == 0) return std::numeric_limits<double>::infinity();
    const double airspeed = piece.commanded ? commanded_airspeed : p.airspeed;
    const std::optional<double> g = ground_speed_times_length(p.tangent, length2, airspeed, w);
    if (!g) return std::nullopt;
    return *g / length2;
  }

  void skip_finished_pieces() {
    const std::size_t was_on = index_;
    while (index_ < route_.size() && u_ >= 1 - kAtEnd) {
      u_ = 0;
      ++index_;
    }
    if (index_ != was_on && index_ < route_.size()) here_ = on_piece(route_[index_], 0);
  }

  // The flown point at time t: where the aircraft is and its air velocity there.
  // The ground speed holds the airspeed against the wind the autopilot senses (sensed_);
  // the air velocity is against the wind that blows.
  bool record_point(double t) {
    const Vec2 w = wind_(t);
    sense_wind(t, w);
    const bool at_end = index_ == route_.size();
    const CurvePoint p = at_end ? on_piece(route_[index_ - 1], 1.0) : here_;
    const Vec2 d = p.tangent.normalized();
    const double airspeed = flown_airspeed(p);
    const std::optional<double> g = ground_speed_times_length(d, 1.0, airspeed, sensed_);
    if (!g) return cannot_hold(t, p.position, d, airspeed, sensed_);
    result_.trajectory.q.push_back(p.position);
    result_.trajectory.v.push_back(*g * d - w);
    result_.trajectory.t.push_back(t);
    result_.wind.push_back(w);
    return true;
  }

  // The autopilot's airspeed loop follows the wind with a first-order lag: gusts faster than
  // it move the airspeed, not the aircraft. In a constant wind the sensed wind is the wind.
  void sense_wind(double t, const Vec2& w) {
    if (result_.trajectory.t.empty()) {
      sensed_ = w;
      return;
    }
    const double dt = t - result_.trajectory.t.back();
    const double tau = options_.gust_response_s;
    sensed_ += (w - sensed_) * (tau > 0 ? -std::expm1(-dt / tau) : 1.0);
  }

  bool cannot_hold(double t, const Vec2& where, const Vec2& d, double airspeed, const Vec2& w) {
    const double cross = std::abs(d.x() * w.y() - d.y() * w.x());
    record(result_.breaches, BreachKind::kCannotHoldPath, std::max(cross - airspeed, 0.0), t,
           where);
    result_.completed = false;
    return false;
  }

  // One step of the clock of the piece it starts on: the buoys transmit by the shares of
  // each piece it passes, at the rate of the step's first point (as the evaluator takes
  // slot n's rate at q[n]). The ground speed follows the wind sensed at the step's first
  // instant. False when the path cannot be held.
  bool step() {
    const double t0 = result_.trajectory.t.back();
    const Vec2 q0 = result_.trajectory.q.back();
    const Vec2 w = sensed_;
    for (std::size_t k = 0; k < buoys_.size(); ++k)
      rates_[k] = rate(params_, q0, buoys_[k].position);

    const double step_s = route_[index_].step_s;
    const double substep_s = step_s / kSubsteps;
    const double ramp = options_.airspeed_rate_mps2;
    double remaining = step_s;
    while (remaining > 0 && index_ < route_.size()) {
      const Piece& piece = route_[index_];
      const double dt = std::min(substep_s, remaining);
      const CurvePoint here = here_;
      const double asked = here.airspeed;
      const std::optional<double> start_rate = parameter_rate(piece, here, w, airspeed_);
      std::optional<double> mid_rate;
      if (start_rate) {
        const CurvePoint mid = on_piece(piece, std::min(u_ + *start_rate * dt / 2, 1.0));
        mid_rate = parameter_rate(piece, mid, w, approach(airspeed_, asked, ramp, dt / 2));
      }
      if (!mid_rate)
        return cannot_hold(t0, here.position, here.tangent.normalized(), flown_airspeed(here), w);
      const bool reaches_end = u_ + *mid_rate * dt >= 1 - kAtEnd;
      const double time = reaches_end ? std::min(dt, (1 - u_) / *mid_rate) : dt;
      for (std::size_t k = 0; k < buoys_.size() && k < piece.shares->size(); ++k)
        result_.collected_bits[k] += time * (*piece.shares)[k] * rates_[k];
      remaining -= time;
      u_ = reaches_end ? 1.0 : u_ + *mid_rate * dt;
      here_ = on_piece(piece, u_);
      airspeed_ = piece.commanded ? approach(airspeed_, asked, ramp, time) : here_.airspeed;
      skip_finished_pieces();
    }
    return record_point(t0 + step_s - std::max(remaining, 0.0));
  }

  const Route& route_;
  const std::vector<Buoy>& buoys_;
  const WindField& wind_;
  const Parameters& params_;
  const FlightOptions& options_;
  std::size_t index_ = 0;  // the piece the aircraft is on
  double u_ = 0;           // and its curve parameter there
  CurvePoint here_;        // on_piece there, worked out once per place the aircraft reaches
  double airspeed_;        // flown: on a waypoint segment, where the ramp has got to
  Vec2 sensed_ = Vec2::Zero();  // the wind the airspeed is held against (sense_wind)
  std::vector<double> rates_;   // step()'s rate to each buoy, kept to spare an allocation a step
  FlightResult result_;
};

// Accelerations, energy and breaches of the flown points, by model.h's power (the
// evaluator's |P|) on each step. The acceleration is the aircraft's: the change of its
// ground velocity (of its air velocity in a constant wind, as the evaluator has it).
void judge(FlightResult& r, const Parameters& params, const Tolerances& tolerances) {
  Trajectory& t = r.trajectory;
  for (std::size_t n = 0; n + 1 < t.q.size(); ++n) {
    const double h = t.t[n + 1] - t.t[n];
    t.a.push_back((t.v[n + 1] + r.wind[n + 1] - t.v[n] - r.wind[n]) / h);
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

// The unrolled path and the pieces flown along it (a piece's shares point into its segment).
struct FlightRoute::Pieces {
  PathPart part;
  Route route;
};

FlightRoute::FlightRoute(const FlyablePath& path) {
  if (const std::string problem = check_path(path); !problem.empty())
    throw std::invalid_argument(problem);
  auto flown = std::make_shared<Pieces>();
  flown->part = unrolled(path);
  if (!flown->part.segments.empty()) flown->route = with_corner_arcs(pieces(flown->part));
  pieces_ = std::move(flown);
}

FlightResult fly(const FlyablePath& path, const std::vector<Buoy>& buoys, const WindField& wind,
                 const Parameters& params, const Tolerances& tolerances,
                 const FlightOptions& options) {
  return fly(FlightRoute(path), buoys, wind, params, tolerances, options);
}

FlightResult fly(const FlightRoute& flight_route, const std::vector<Buoy>& buoys,
                 const WindField& wind, const Parameters& params, const Tolerances& tolerances,
                 const FlightOptions& options) {
  const Route& route = flight_route.flown_pieces().route;
  if (route.empty()) return {};
  Flight flight(route, buoys, wind, params, options);
  flight.fly();
  FlightResult& r = flight.result();
  judge(r, params, tolerances);
  return std::move(r);
}

}  // namespace buoyplan
