#include "solver/patterns.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/evaluate.h"
#include "solver/golden_section.h"
#include "solver/paths.h"
#include "solver/schedule_lp.h"

namespace buoyplan {
namespace {

constexpr double kMinRadius = 10.0;      // m
constexpr double kRateSpeed = 30.0;      // m/s: the speed of the reference lap each LP rates
constexpr int kRateSlotsPerCircle = 48;  // the reference lap's grid: the rate hardly depends on it
constexpr int kMinSlotsPerLoop = 16;
constexpr double kNaN =
    std::numeric_limits<double>::quiet_NaN();  // a loop sampled coarser than this is no pattern

// Position and unit tangent of the shape at lap fraction s in [0, 1).
void trace(const LapShape& shape, double s, Vec2* position, Vec2* tangent) {
  const double u = std::fmod(s * shape.loops, 1.0);
  const double theta = shape.orientation_deg * M_PI / 180.0;
  const double r = shape.radius_m;
  const Vec2 axis(std::cos(theta), std::sin(theta));
  if (shape.pattern != Pattern::kEight) {  // counter-clockwise circle starting at the axis
    const double a = theta + 2 * M_PI * u;
    *position = shape.center + r * Vec2(std::cos(a), std::sin(a));
    *tangent = Vec2(-std::sin(a), std::cos(a));
  } else if (u < 0.5) {  // first circle, counter-clockwise, from the center point
    const double a = theta + M_PI + 4 * M_PI * u;
    *position = shape.center + r * axis + r * Vec2(std::cos(a), std::sin(a));
    *tangent = Vec2(-std::sin(a), std::cos(a));
  } else {  // second circle, clockwise, from the center point
    const double b = theta - 4 * M_PI * (u - 0.5);
    *position = shape.center - r * axis + r * Vec2(std::cos(b), std::sin(b));
    *tangent = Vec2(std::sin(b), -std::cos(b));
  }
}

// Slots per lap: a multiple of the shape's circles so that the samples of each circle are
// uniform, which makes the integrated lap close exactly.
int lap_slots(const LapShape& shape, double period_s, double nominal_slot_s) {
  const int circles = shape.loops * (shape.pattern == Pattern::kEight ? 2 : 1);
  const int per_circle =
      std::max(kMinSlotsPerLoop / (shape.pattern == Pattern::kEight ? 2 : 1),
               static_cast<int>(std::lround(period_s / nominal_slot_s / circles)));
  return per_circle * circles;
}

// Ground speeds a constant-ground-speed lap of this shape may fly: its airspeed |V t - w|
// must stay in [V*, V_max] for every heading t, and V^2 / r <= a_max.
std::pair<double, double> ground_speed_range(const LapShape& shape, const Vec2& wind,
                                             const Parameters& p) {
  const double w = wind.norm();
  const double lo = min_airspeed(p, wind) + w;
  const double hi = std::min(p.v_max - w, std::sqrt(p.a_max * shape.radius_m));
  return {lo, hi};
}

double lap_energy(const PatternSearch& s, const LapShape& shape, double period) {
  const Trajectory lap = pattern_lap(shape, period, s.wind, s.params.slot_s);
  const Schedule idle{Eigen::MatrixXd::Zero(lap.num_slots(), s.buoys.size())};
  Boundary closed;
  closed.closed = true;
  return evaluate(s.buoys, s.wind, s.params, closed, lap, idle).energy_J;
}

}  // namespace

double lap_length(const LapShape& shape) {
  return 2 * M_PI * shape.radius_m * shape.loops * (shape.pattern == Pattern::kEight ? 2 : 1);
}

Trajectory pattern_lap(const LapShape& shape, double period_s, const Vec2& wind,
                       double nominal_slot_s) {
  const int slots = lap_slots(shape, period_s, nominal_slot_s);
  const double speed = lap_length(shape) / period_s;
  Trajectory t;
  t.slot_s = period_s / slots;
  Vec2 position, tangent;
  for (int n = 0; n <= slots; ++n) {
    trace(shape, static_cast<double>(n % slots) / slots, &position, &tangent);
    t.v.push_back(speed * tangent - wind);
    if (n == 0) t.q.push_back(position);
  }
  for (int n = 0; n < slots; ++n) {
    t.a.push_back((t.v[n + 1] - t.v[n]) / t.slot_s);
    t.q.push_back(t.q[n] + (0.5 * (t.v[n] + t.v[n + 1]) + wind) * t.slot_s);
  }
  t.q.back() = t.q.front();  // the sum of uniform tangents is zero: closes to round-off
  return t;
}

std::vector<PatternSearch::RatedShape> PatternSearch::rate_shapes(Pattern pattern,
                                                                  int most_laps) const {
  double spread = 0;
  for (const Buoy& b : buoys) spread = std::max(spread, (b.position - center).norm());
  const double max_radius = std::max(6 * params.altitude_m, 2 * spread);
  std::vector<int> loops = {1};
  if (pattern == Pattern::kLoops) {
    loops.clear();
    for (int k = 2; k <= options.max_loops; ++k) loops.push_back(k);
  }
  const int orientations = pattern == Pattern::kEight ? options.orientations : 1;
  std::vector<RatedShape> rated;
  for (int i = 0; i < options.radii && !stopping(); ++i) {
    const double r = kMinRadius * std::pow(max_radius / kMinRadius, i / (options.radii - 1.0));
    for (int j = 0; j < orientations; ++j) {
      LapShape shape;
      shape.pattern = pattern == Pattern::kLoops ? Pattern::kLoops : pattern;
      shape.radius_m = r;
      shape.orientation_deg = 180.0 * j / orientations;
      shape.center = center;
      // The data rate does not depend on how many times the same circle is flown per lap.
      const double period = lap_length(shape) / kRateSpeed;
      const int circles = shape.pattern == Pattern::kEight ? 2 : 1;
      const Trajectory lap =
          pattern_lap(shape, period, wind, period / (kRateSlotsPerCircle * circles));
      const double ratio = max_min_ratio(buoys, params, lap);
      for (int k : loops) {
        shape.loops = k;
        // A shape that cannot collect the data even at most_laps at its slowest is never a
        // candidate: skip its period search.
        const double rate = ratio / lap.duration_s();
        const double slowest = lap_length(shape) / ground_speed_range(shape, wind, params).first;
        const bool fits = rate > 0 && 1.0 / (static_cast<double>(most_laps) * rate) <= slowest;
        rated.push_back({shape, rate, fits ? free_period(shape) : kNaN});
      }
    }
  }
  return rated;
}

double PatternSearch::free_period(const LapShape& shape) const {
  const auto [v_lo, v_hi] = ground_speed_range(shape, wind, params);
  const double length = lap_length(shape);
  if (!(v_lo <= v_hi)) return kNaN;
  auto energy = [&](double period) {
    return stopping() ? std::numeric_limits<double>::infinity() : lap_energy(*this, shape, period);
  };
  const double longest = std::min(length / v_lo, longest_period_s());
  if (!(length / v_hi <= longest)) return kNaN;
  const auto [a, b] = golden_section(energy, length / v_hi, longest, options.periods);
  return 0.5 * (a + b);
}

std::optional<PatternCandidate> PatternSearch::best_lap(const std::vector<RatedShape>& shapes,
                                                        int laps) const {
  std::vector<PatternCandidate> candidates;
  for (const RatedShape& rs : shapes) {
    if (stopping()) return std::nullopt;
    if (!(rs.ratio_per_second > 0)) continue;
    const auto [v_lo, v_hi] = ground_speed_range(rs.shape, wind, params);
    const double length = lap_length(rs.shape);
    // Collect Q / laps: a period of at least 1 / (laps * rate); speeds bound it both ways,
    // and so does the longest grid allowed.
    const double t_lo = std::max(1.0 / (laps * rs.ratio_per_second), length / v_hi);
    const double t_hi = std::min(length / v_lo, longest_period_s());
    if (!(t_lo <= t_hi)) continue;
    // The lap energy is unimodal in the period: either a bound (the data's t_lo, the grid's
    // t_hi) binds, or the least-energy period of the shape (the same for every M) is it.
    const double free = std::isfinite(rs.free_period_s) ? rs.free_period_s : t_lo;
    const double period = std::clamp(free, t_lo, t_hi);
    candidates.push_back({rs.shape, period, lap_energy(*this, rs.shape, period), {}, {}});
  }
  if (stopping()) return std::nullopt;
  std::sort(
      candidates.begin(), candidates.end(),
      [](const PatternCandidate& x, const PatternCandidate& y) { return x.energy_J < y.energy_J; });
  for (PatternCandidate& c : candidates)
    if (confirm(c, laps)) return c;
  return std::nullopt;
}

bool PatternSearch::confirm(PatternCandidate& c, int laps) const {
  // The rate scaling is near-exact, so a few nudges of the period make the LP feasible.
  const std::vector<Buoy> lap_buoys = per_lap(buoys, laps);
  Boundary closed;
  closed.closed = true;
  for (int attempt = 0; attempt < 6; ++attempt) {
    if (c.period_s > longest_period_s() || stopping()) return false;
    c.lap = pattern_lap(c.shape, c.period_s, wind, params.slot_s);
    const ScheduleResult lp = schedule_lp(lap_buoys, params, c.lap);
    c.schedule = lp.schedule;
    const Evaluation e = evaluate(lap_buoys, wind, params, closed, c.lap, c.schedule);
    c.energy_J = e.energy_J;
    if (e.feasible) return true;
    if (lp.feasible) return false;  // speed or acceleration limits: not a pattern here
    c.period_s /= std::max(lp.min_ratio, 0.5) * (1 - 1e-4);
  }
  return false;
}

Vec2 centroid(const std::vector<Buoy>& buoys) {
  Vec2 sum = Vec2::Zero();
  for (const Buoy& b : buoys) sum += b.position;
  return buoys.empty() ? sum : Vec2(sum / static_cast<double>(buoys.size()));
}

std::vector<Buoy> per_lap(const std::vector<Buoy>& buoys, int laps) {
  std::vector<Buoy> lap = buoys;
  for (Buoy& b : lap) b.data_bits /= laps;
  return lap;
}

}  // namespace buoyplan
