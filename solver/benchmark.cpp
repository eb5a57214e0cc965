#include "solver/benchmark.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "solver/evaluate.h"
#include "solver/golden_section.h"
#include "solver/transit.h"

namespace buoyplan {
namespace {

// Ground speeds below these are not searched: a slower line hovers in a headwind, and its
// LP would need more than the solver's max_slots.
constexpr double kMinGroundSpeed = 1.0;  // m/s
constexpr int kMaxSecantSteps = 12;

bool past(Deadline deadline) { return std::chrono::steady_clock::now() > deadline; }

double line_energy(const Scenario& s, double ground_speed) {
  const TransitMission& m = std::get<TransitMission>(s.mission);
  const Vec2 d = m.end - m.start;
  const Vec2 air = ground_speed * d.normalized() - s.wind;
  return d.norm() / ground_speed * level_flight_power(s.params, air.norm());
}

}  // namespace

std::pair<double, double> straight_line_ground_speeds(const Scenario& s) {
  // The airspeed |V u - w|^2 = (V - w_par)^2 + w_perp^2 must lie in [V*^2, V_max^2], V > 0.
  // Since V* >= |w|, the low-airspeed gap always covers V <= w_par: one interval remains.
  const TransitMission& m = std::get<TransitMission>(s.mission);
  const Vec2 d = m.end - m.start;
  const double w_par = d.normalized().dot(s.wind);
  const double w_perp2 = std::max(0.0, s.wind.squaredNorm() - w_par * w_par);
  const double v_min = min_airspeed(s.params, s.wind);
  const double floor =
      std::max(kMinGroundSpeed, d.norm() / (s.solver.max_slots * s.params.slot_s));
  const double reach = s.params.v_max * s.params.v_max - w_perp2;
  if (reach <= 0) return {1.0, 0.0};
  const double lo = w_par + std::sqrt(std::max(0.0, v_min * v_min - w_perp2));
  return {std::max(lo, floor), w_par + std::sqrt(reach)};
}

BenchmarkResult benchmark(const Scenario& s, BenchmarkLine* line, Deadline deadline) {
  BenchmarkResult r;
  const TransitMission& mission = std::get<TransitMission>(s.mission);
  const Vec2 d = mission.end - mission.start;
  if (d.norm() < 1e-9) {
    r.message = "start and end coincide: no straight line";
    return r;
  }
  auto [lo, hi] = straight_line_ground_speeds(s);
  if (mission.duration_s) lo = hi = d.norm() / *mission.duration_s;
  auto make = [&](double speed) {
    return straight_line(mission.start, mission.end, s.wind, speed, s.params.slot_s);
  };
  auto schedule_line = [&](const Trajectory& t) {
    return schedule_lp(s.buoys, s.params, t, deadline);
  };
  // The LP's optimum alone, where no schedule is kept: the dual's, without Ipopt for up to
  // three buoys (the slowest line of a 5 km leg has 2700 slots: its LP took seconds).
  struct Ratio {
    double min_ratio;
    bool feasible;
  };
  auto rate_line = [&](const Trajectory& t) {
    const double ratio = max_min_ratio(s.buoys, s.params, t, deadline);
    return Ratio{ratio, ratio >= 1.0 - 1e-9};
  };
  const double v_min = min_airspeed(s.params, s.wind);
  const Vec2 air_at_lo = lo * d.normalized() - s.wind;
  if (lo > hi || air_at_lo.norm() > s.params.v_max + 1e-9 || air_at_lo.norm() < v_min - 1e-9) {
    std::ostringstream m;
    m << "no constant airspeed in [" << v_min << ", " << s.params.v_max << "] m/s flies this line"
      << (mission.duration_s ? " in the given duration" : "");
    r.message = m.str();
    return r;
  }

  // Capacity: slower is more time over the buoys, so the slowest allowed speed collects most.
  const Ratio slowest = rate_line(make(lo));
  double total_bits = 0;
  for (const Buoy& b : s.buoys) total_bits += b.data_bits;
  r.capacity_bits = std::isfinite(slowest.min_ratio) ? slowest.min_ratio * total_bits : 0.0;

  // The fastest feasible speed. The data a line collects scales nearly as 1 / speed, so the
  // fixed point of V <- V * ratio(V) finds it in a few LPs (bisection took 14).
  double feasible_hi = hi;
  if (!slowest.feasible) {
    r.message = "the straight line cannot collect the data at any allowed airspeed";
    r.ground_speed_mps = lo;
  } else {
    Ratio at = rate_line(make(hi));
    for (int i = 0; i < kMaxSecantSteps && !(at.feasible && at.min_ratio < 1 + 1e-4) &&
                    !past(deadline);
         ++i) {
      // Aim just below the fixed point so that the last step lands on the feasible side.
      feasible_hi = std::clamp(feasible_hi * at.min_ratio * (1 - 1e-5), lo, hi);
      at = rate_line(make(feasible_hi));
    }
    if (!at.feasible) feasible_hi = lo;  // the secant did not settle: the slowest line is safe
  }
  double best = lo;
  if (slowest.feasible) {
    // Energy along the line is cheap to compute: a dense scan, then golden-section polish.
    const int samples = 400;
    for (int i = 0; i <= samples; ++i) {
      const double v = lo + (feasible_hi - lo) * i / samples;
      if (line_energy(s, v) < line_energy(s, best)) best = v;
    }
    const auto [a, b] =
        golden_section([&](double v) { return line_energy(s, v); },
                       std::max(lo, best - (feasible_hi - lo) / samples),
                       std::min(feasible_hi, best + (feasible_hi - lo) / samples), 60, 1e-9);
    best = 0.5 * (a + b);
  }
  const Trajectory t = make(best);
  ScheduleResult sched = schedule_line(t);
  const Evaluation e = evaluate(s.buoys, s.wind, s.params, boundary_of(mission), t, sched.schedule);
  r.feasible = slowest.feasible && sched.feasible;
  r.energy_J = e.energy_J;
  r.ground_speed_mps = best;
  r.airspeed_mps = t.v.front().norm();
  r.duration_s = t.duration_s();
  if (past(deadline))
    r.message = "stopped at the time limit: the speed is the best found so far" +
                (r.message.empty() ? std::string() : "; " + r.message);
  else if (!r.feasible && r.message.empty())
    r.message = "the straight line cannot collect the data";
  if (line) *line = {t, std::move(sched)};
  return r;
}

}  // namespace buoyplan
