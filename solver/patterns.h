// Algorithm 2 (InitialTrajectory): closed laps of a fixed pattern at constant ground speed,
// and the cheap search over their period, radius and orientation. It solves LPs only.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "solver/plan.h"

namespace buoyplan {

// The lap of a shape flown at constant ground speed in period_s, on a grid of about
// nominal_slot_s. Airspeed follows in the wind; a[n] and q come from the discrete dynamics,
// so the lap satisfies them exactly and closes.
Trajectory pattern_lap(const LapShape& shape, double period_s, const Vec2& wind,
                       double nominal_slot_s);

// Length of one lap of the shape: 2 pi r per circle loop, 4 pi r per 8-shape loop.
double lap_length(const LapShape& shape);

// A candidate initial lap for per-lap data Q_k / laps.
struct PatternCandidate {
  LapShape shape;
  double period_s = 0;
  double energy_J = 0;  // exact energy of one lap (evaluator)
  Trajectory lap;
  Schedule schedule;
};

// Bounds of the search, the paper's l1 (periods), l2 (radii), l3 (orientations).
struct PatternSearchOptions {
  int radii = 16;         // log-spaced, from kMinRadius to the largest sensible radius
  int orientations = 8;   // 8-shape axis angles in [0, 180) degrees
  int max_loops = 4;      // kLoops tries 2 .. max_loops circles per lap
  int periods = 18;       // golden-section steps on the period per shape
  int max_slots = 20000;  // a lap on a longer grid is not tried (SolverOptions::max_slots)
};

// What one pattern search sees: buoys (with their whole data), wind, parameters, center.
struct PatternSearch {
  std::vector<Buoy> buoys;
  Vec2 wind = Vec2::Zero();
  Parameters params;
  Vec2 center = Vec2::Zero();
  PatternSearchOptions options;
  // Polled before every lap it builds: false (a cancel, the deadline) ends the search,
  // which returns what it has. Empty: it never stops early.
  std::function<bool()> keep_going;

  // Every shape of the pattern family, each with the LP's data rate measured once: the
  // max-min data ratio a lap collects grows in proportion to its period, so one LP per
  // shape serves every period and every number of laps.
  struct RatedShape {
    LapShape shape;
    double ratio_per_second = 0;  // min_k collected_k / Q_k per second of lap, whole data
    double free_period_s = 0;     // the least-energy period when the data do not bind
  };
  // Shapes that cannot collect the data in most_laps laps get no free period (never chosen).
  std::vector<RatedShape> rate_shapes(Pattern pattern,
                                      int most_laps = std::numeric_limits<int>::max()) const;

  // The least-energy feasible lap over the rated shapes for `laps` laps; nullopt if none.
  // Candidates are confirmed in order of energy by an exact LP (the period nudged up until
  // it is feasible) and by the evaluator's speed and acceleration limits.
  std::optional<PatternCandidate> best_lap(const std::vector<RatedShape>& shapes, int laps) const;

 private:
  // The period of least lap energy within the speed limits (golden section), data aside.
  double free_period(const LapShape& shape) const;
  // Fills c.lap and c.schedule; true when the exact LP and the evaluator accept the lap.
  bool confirm(PatternCandidate& c, int laps) const;
  bool stopping() const { return keep_going && !keep_going(); }
  double longest_period_s() const { return options.max_slots * params.slot_s; }
};

// The geometric centre of the buoys.
Vec2 centroid(const std::vector<Buoy>& buoys);

// The buoys with each one's data divided by laps (Q0 = Q / M).
std::vector<Buoy> per_lap(const std::vector<Buoy>& buoys, int laps);

}  // namespace buoyplan
