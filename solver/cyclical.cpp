#include "solver/cyclical.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "solver/evaluate.h"
#include "solver/paths.h"
#include "solver/patterns.h"
#include "solver/progress.h"
#include "solver/refine.h"
#include "solver/schedule_lp.h"
#include "solver/solve.h"
#include "solver/transit.h"

namespace buoyplan {
namespace {

using internal::seconds_since;

constexpr double kMaxBitsPerLap = 1e9;
constexpr double kMinBitsPerLap = 1e8;
constexpr int kMaxLapsTried = 16;
constexpr std::size_t kRefinedPerPattern = 1;  // laps sweep: refine this many M per pattern
// Probing M goes on while a refined total stays within this fraction of the best one: the
// refined totals over M are not unimodal (wind, 8-shape: M = 6, 10, 15 gave 85.4, 88.5 and
// 84.9 kJ), so one worse probe must not end the search.
constexpr double kProbeSlack = 0.05;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A search over M refines its candidates on a grid of this many nominal slots and only its
// best lap at the nominal slot: refining costs about N per Ipopt iteration, and the coarse
// grid kept the order of the refined totals over M (wind, 8-shape, M = 6 … 18: at most 0.1 %
// below the nominal slot's, in the same order), at a third of the time. With M given, the
// few pattern laps are refined at the nominal slot at once (the second refinement of the
// winner would cost more than the coarse grid saves).
constexpr double kRankingSlots = 2.0;

std::vector<Pattern> patterns_of(Pattern requested) {
  if (requested == Pattern::kAuto) return {Pattern::kCircle, Pattern::kEight, Pattern::kLoops};
  return {requested};
}

Boundary closed_lap() {
  Boundary b;
  b.closed = true;
  return b;
}

// The laps sweep refines the best initial lap of each pattern and then the best ones whose
// M differs by a factor kDistinctLaps from every M refined so far: constant-speed patterns
// rank M poorly in wind (measured: the best initial 8-shape was M = 6 at 139 kJ, the best
// refined one M = 15 at 84.9 kJ), so the refined M should spread over the range.
constexpr double kDistinctLaps = 1.5;

bool worth_refining(int laps, const std::vector<int>& refined) {
  if (refined.size() >= kRefinedPerPattern) return false;
  for (int m : refined)
    if (std::max(m, laps) < kDistinctLaps * std::min(m, laps)) return false;
  return true;
}

struct RefinedLap {
  PatternCandidate initial;
  Refined lap;
  int laps = 0;
};

// Algorithm 1 for one M and one initial lap: refine, and never return worse than the start.
RefinedLap refine_lap(const Scenario& sc, const PatternCandidate& start, int laps, double slot_s,
                      const internal::RunLimits& limits) {
  Flight flight;
  flight.buoys = per_lap(sc.buoys, laps);
  flight.wind = sc.wind;
  flight.params = sc.params;
  flight.params.slot_s = slot_s;  // the grid a regrid rebuilds
  flight.boundary = closed_lap();
  flight.solver = sc.solver;
  flight.free_duration = true;
  RefinedLap r{start, refine(flight, start.lap, limits), laps};
  if (!r.lap.evaluation.feasible || r.lap.evaluation.energy_J > start.energy_J) {
    const Termination ended = r.lap.summary.termination;
    r.lap.trajectory = start.lap;
    r.lap.schedule = start.schedule;
    r.lap.evaluation =
        evaluate(flight.buoys, sc.wind, sc.params, flight.boundary, start.lap, start.schedule);
    r.lap.summary.termination = ended;
    r.lap.summary.message = "refinement found nothing better than the initial pattern";
  }
  return r;
}

// An airspeed of `speed` whose ground velocity in `wind` points along `direction`: the entry
// leaves its start heading for the lap, as fast as it will arrive, so that it is handed no
// kinetic energy (transit.h) and need not turn about first. Straight into the direction when
// the wind is too strong for that.
Vec2 heading_along(const Vec2& direction, double speed, const Vec2& wind) {
  const Vec2 d = direction.normalized();
  const double along = d.dot(wind), across_sq = wind.squaredNorm() - along * along;
  const double ground = along + std::sqrt(std::max(0.0, speed * speed - across_sq));
  return ground > 0 ? Vec2(ground * d - wind) : Vec2(speed * d);
}

// The entry leg: problem (P) from the mission's start to the lap's first point, arriving with
// the lap's first airspeed, refined by the transit solver. It owes no data (the laps collect
// it all), so it is planned for energy alone; then the schedule LP gives its slots to the
// buoys in range, and what it collects on the way counts in the mission's totals.
std::optional<Leg> entry_leg(const Scenario& sc, const Trajectory& lap, double time_limit_s,
                             const IterationCallback& progress) {
  const std::optional<Requirements> need = cyclical_module().entry_requirements(sc, lap);
  if (!needs_entry(need, lap)) return std::nullopt;
  Scenario leg = sc;
  leg.buoys = need->buoys;
  leg.solver.time_limit_s = time_limit_s;
  TransitMission& transit = leg.mission.emplace<TransitMission>();
  transit.start = *need->boundary.start;
  transit.end = lap.q.front();
  transit.end_velocity = lap.v.front();
  transit.start_velocity =
      heading_along(transit.end - transit.start, lap.v.front().norm(), sc.wind);
  Plan p = solve_transit(leg, progress);
  if (check_shapes(p.trajectory, p.schedule, sc.buoys.size()).empty()) {
    const ScheduleResult collected = schedule_lp(sc.buoys, sc.params, p.trajectory);
    if (collected.schedule.tau.rows() == p.trajectory.num_slots()) p.schedule = collected.schedule;
    p.evaluation =
        evaluate(need->buoys, sc.wind, sc.params, need->boundary, p.trajectory, p.schedule);
  }
  return Leg{"entry", p.trajectory, p.schedule, p.evaluation, need->buoys, 1, std::nullopt};
}

}  // namespace

std::vector<int> laps_to_try(const std::vector<Buoy>& buoys) {
  double most = 0;
  for (const Buoy& b : buoys) most = std::max(most, b.data_bits);
  const int lo = std::max(1, static_cast<int>(std::ceil(most / kMaxBitsPerLap)));
  const int hi = std::max(lo, static_cast<int>(std::ceil(most / kMinBitsPerLap)));
  std::vector<int> laps;
  for (int i = 0; i < kMaxLapsTried; ++i) {
    const double m = lo * std::pow(static_cast<double>(hi) / lo, i / (kMaxLapsTried - 1.0));
    const int rounded = static_cast<int>(std::lround(m));
    if (laps.empty() || rounded != laps.back()) laps.push_back(rounded);
  }
  return laps;
}

BadFields validate_cyclical(const Scenario& sc) {
  BadFields errors = validate_common(sc);
  const CyclicalMission& m = std::get<CyclicalMission>(sc.mission);
  if (m.laps && (*m.laps < 1 || *m.laps > 10000))
    errors.push_back({{"mission", "laps"}, "must be an integer in [1, 10000]"});
  if (m.center && !is_position(*m.center)) errors.push_back({{"mission", "center"}, kPositionRule});
  if (m.start && !is_position(*m.start)) errors.push_back({{"mission", "start"}, kPositionRule});
  double total = 0;
  for (const Buoy& b : sc.buoys) total += b.data_bits;
  if (!sc.buoys.empty() && !(total > 0))
    errors.push_back({{"buoys"}, "a cyclical mission needs some buoy with data_bits > 0"});
  return errors;
}

namespace {

Requirements lap_requirements(const Scenario& sc, int laps) {
  Requirements r{per_lap(sc.buoys, laps), {}};
  r.boundary.closed = true;
  return r;
}

std::optional<int> cyclical_laps(const Scenario& sc) {
  return std::get<CyclicalMission>(sc.mission).laps;
}

// From the mission's start to the lap's first point, arriving with its first airspeed. The
// leg owes no data; what it collects on the way counts toward the mission's.
std::optional<Requirements> entry_requirements(const Scenario& sc, const Trajectory& lap) {
  const std::optional<Vec2>& start = std::get<CyclicalMission>(sc.mission).start;
  if (!start || lap.q.empty()) return std::nullopt;
  Requirements r{sc.buoys, {}};
  for (Buoy& b : r.buoys) b.data_bits = 0;
  r.boundary.start = *start;
  r.boundary.end = lap.q.front();
  r.boundary.end_velocity = lap.v.front();
  return r;
}

}  // namespace

const MissionModule& cyclical_module() {
  static const MissionModule module{mission_index<CyclicalMission>(),
                                    "cyclical",
                                    validate_cyclical,
                                    estimate_cyclical,
                                    solve_cyclical,
                                    lap_requirements,
                                    cyclical_laps,
                                    entry_requirements};
  return module;
}

ResourceEstimate estimate_cyclical(const Scenario& sc) {
  const CyclicalMission& m = std::get<CyclicalMission>(sc.mission);
  const Vec2 center = m.center.value_or(centroid(sc.buoys));
  double distance = reaching_lap_m(sc.buoys, center);
  if (m.start) distance = std::max(distance, (*m.start - center).norm());
  return flight_estimate(sc, distance);
}

namespace {

// Initial laps by pattern: (M, the best lap of the pattern for M laps).
using InitialLaps = std::map<Pattern, std::vector<std::pair<int, PatternCandidate>>>;

// One cyclical search: Algorithm 2 for every pattern and M, then Algorithm 1 on the most
// promising. A cancel or the deadline cuts it short; the best lap so far is returned.
class CyclicalSearch {
 public:
  CyclicalSearch(const Scenario& sc, const IterationCallback& progress)
      : sc_(sc),
        mission_(std::get<CyclicalMission>(sc.mission)),
        progress_(progress),
        with_best_([this](const IterationSummary& it) {
          if (!progress_) return true;
          // A lap's refinement reports the lap's energy: the mission's is the best total.
          // With an entry leg still to plan, no whole plan exists yet.
          IterationSummary reported = it;
          reported.best_energy_J = best_total_J_;
          if (at_nominal_slot())
            reported.best_energy_J = std::fmin(best_total_J_, refining_laps_ * it.best_energy_J);
          if (mission_.start) reported.best_energy_J = IterationSummary::kUnknown;
          return progress_(reported);
        }),
        limits_(limits_for(sc.solver, with_best_)),
        laps_(mission_.laps ? std::vector<int>{*mission_.laps} : laps_to_try(sc.buoys)),
        slot_s_(laps_.size() > 1 ? kRankingSlots * sc.params.slot_s : sc.params.slot_s) {
    plan_.params = sc.params;
    plan_.summary.method = sc.solver.method;
  }

  // Algorithm 2 for every pattern and M: LPs only, one per shape.
  InitialLaps initial_laps() {
    PatternSearch search;
    search.buoys = sc_.buoys;
    search.wind = sc_.wind;
    search.params = sc_.params;
    search.center = mission_.center.value_or(centroid(sc_.buoys));
    search.options.max_slots = sc_.solver.max_slots;
    search.keep_going = [this] { return still_searching(); };
    InitialLaps initial;
    for (Pattern pattern : patterns_of(mission_.pattern)) {
      if (!still_searching()) break;
      const auto shapes = search.rate_shapes(pattern, laps_.back());
      for (int M : laps_) {
        if (auto c = search.best_lap(shapes, M)) {
          keep_if_best(M * c->energy_J);
          initial[pattern].emplace_back(M, std::move(*c));
        }
        if (!still_searching()) return initial;
      }
    }
    return initial;
  }

  // Algorithm 1 on the best few initial totals of each pattern; every (pattern, M) gets a
  // row of the sweep.
  void refine_most_promising(InitialLaps& initial) {
    for (auto& [pattern, candidates] : initial) {
      std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
        return a.first * a.second.energy_J < b.first * b.second.energy_J;
      });
      std::vector<int> refined_laps;
      for (const auto& [M, c] : candidates) {
        SweepEntry row{M, c.shape, M * c.energy_J, kNaN};
        if (!stopped_ && internal::Clock::now() >= limits_.deadline)
          stopped_ = Termination::kTimeLimit;
        if (!stopped_ && worth_refining(M, refined_laps)) {
          refined_laps.push_back(M);
          refined_.insert({pattern, M});
          const double total = refine_pattern(c, M);
          if (at_nominal_slot()) row.energy_J = total;
        }
        result_.sweep.push_back(row);
      }
    }
    std::sort(result_.sweep.begin(), result_.sweep.end(),
              [](const SweepEntry& a, const SweepEntry& b) {
                return a.laps != b.laps ? a.laps < b.laps : a.shape.pattern < b.shape.pattern;
              });
  }

  // Refines the initial laps of the best refined lap's pattern at M a factor kDistinctLaps
  // apart, up and then down from the best M, while each refined total stays within
  // kProbeSlack of the best: refined energies, not initial ones, choose the region of M.
  void probe_laps(const InitialLaps& initial) {
    if (!best_ || laps_.size() < 2) return;
    const Pattern pattern = best_->initial.shape.pattern;
    const auto found = initial.find(pattern);
    if (found == initial.end()) return;
    const int from = best_->laps;
    for (double factor : {kDistinctLaps, 1 / kDistinctLaps}) {
      int last = from;
      while (!stopped_) {
        const auto* next = nearest_beyond(found->second, last, last * factor);
        if (!next) break;
        last = next->first;
        if (internal::Clock::now() >= limits_.deadline) stopped_ = Termination::kTimeLimit;
        if (stopped_ || refined_.count({pattern, last})) continue;
        refined_.insert({pattern, last});
        const double total = refine_pattern(next->second, last);
        record(pattern, last, total);
        if (!(total <= (1 + kProbeSlack) * best_->laps * best_->lap.evaluation.energy_J)) break;
      }
    }
  }

  // Refining steers the search over M: from the best refined lap, step to the next M of the
  // sweep (up, then down) warm-started from the refined lap, and go on while the refined
  // total falls. Constant-speed patterns rank M poorly in wind (the best initial 8-shape
  // was M = 6, the best refined one M = 15); refined laps of adjacent M are close.
  void descend_over_laps() {
    if (laps_.size() < 2) return;
    for (int direction : {+1, -1}) {
      bool improved = true;
      while (improved && best_ && !stopped_) {
        const auto at = std::find(laps_.begin(), laps_.end(), best_->laps) - laps_.begin();
        const long next = at + direction;
        if (next < 0 || next >= static_cast<long>(laps_.size())) break;
        if (internal::Clock::now() >= limits_.deadline) stopped_ = Termination::kTimeLimit;
        if (stopped_) break;
        const double before = best_->laps * best_->lap.evaluation.energy_J;
        const int M = laps_[next];
        record(best_->initial.shape.pattern, M, refine(warm_start(*best_, M), M));
        improved = best_->laps * best_->lap.evaluation.energy_J < before;
      }
    }
  }

  // The best lap of the search refined again at the nominal slot, from itself resampled and
  // from its pattern lap (the start a fixed M and pattern refine, so the plan is never worse
  // than that: calm, M = 18 circle, 87 566.6 J from the resampled lap, 87 565.0 J from the
  // pattern's). The plan's lap is on the nominal grid unless a cancel or the deadline came
  // first; then it is the coarse lap, which the evaluator has checked as it is.
  void refine_at_nominal_slot(const InitialLaps& initial) {
    if (at_nominal_slot() || !best_ || stopped_) return;
    slot_s_ = sc_.params.slot_s;
    RefinedLap coarse = std::move(*best_);
    best_.reset();
    const int M = coarse.laps;
    const Pattern pattern = coarse.initial.shape.pattern;
    const Trajectory& lap = coarse.lap.trajectory;
    record(pattern, M,
           refine(with_lap(coarse.initial, resample(lap, slots_for(lap.duration_s(), slot_s_)), M),
                  M));
    const PatternCandidate* pattern_start = pattern_lap_of(initial, pattern, M);
    if (pattern_start && !stopped_) record(pattern, M, refine(*pattern_start, M));
    if (!best_) best_ = std::move(coarse);
    if (pattern_start) best_->initial = *pattern_start;  // report the pattern's lap
  }

  // What the plan flies: its lap, after the entry leg.
  FlownPlan flown() const {
    FlownPlan f{plan_.trajectory, plan_.schedule, result_.laps, std::nullopt, {}};
    if (result_.entry)
      f.entry = result_.entry->trajectory, f.entry_schedule = result_.entry->schedule;
    return f;
  }

  // The plan of the best refined lap, with its entry leg; or why there is none.
  Plan finish() {
    plan_.summary.wall_s = elapsed_s();
    if (!sweeping()) result_.sweep.clear();
    if (!best_) return without_lap();
    result_.laps = best_->laps;
    result_.shape = best_->initial.shape;
    result_.initial_lap_energy_J = best_->initial.energy_J;
    result_.initial_period_s = best_->initial.period_s;
    plan_.trajectory = best_->lap.trajectory;
    plan_.schedule = best_->lap.schedule;
    plan_.evaluation = best_->lap.evaluation;
    const Summary& lap = best_->lap.summary;
    plan_.summary.termination = lap.termination;
    plan_.summary.raw_status = lap.raw_status;
    plan_.summary.records = lap.records;
    plan_.summary.energy_history = lap.energy_history;
    plan_.summary.message = lap.message;
    // A stopped search returns its best lap at once, without the entry leg: the plan then
    // says it does not fly from the start.
    if (!stopped_)
      result_.entry = entry_leg(sc_, plan_.trajectory, remaining_s(), part_of(progress_, "entry"));
    result_.mission = evaluate_mission(sc_, flown()).total;
    plan_.energy_J = result_.mission.energy_J;
    plan_.status = status_of(stopped_.value_or(lap.termination), result_.mission.feasible);
    if (stopped_)
      plan_.message = *stopped_ == Termination::kCancelled ? "cancelled; the best lap so far"
                                                           : "time limit; the best lap so far";
    else if (result_.entry && !result_.entry->evaluation.feasible)
      plan_.message = "the entry leg from mission.start " +
                      describe_violation(sc_.buoys, result_.entry->evaluation);
    plan_.cyclical = result_;
    plan_.summary.wall_s = elapsed_s();
    return std::move(plan_);
  }

 private:
  double elapsed_s() const { return seconds_since(limits_.start); }
  double remaining_s() const { return std::max(1e-3, sc_.solver.time_limit_s - elapsed_s()); }
  bool sweeping() const { return laps_.size() > 1 || mission_.pattern == Pattern::kAuto; }
  bool at_nominal_slot() const { return slot_s_ == sc_.params.slot_s; }

  // The pattern search's poll, between laps and between M: a progress report at once and
  // then every kPatternReportS (which passes a cancel on, and the best total so far), and the
  // deadline. So a dashboard hears from the search from its first second.
  bool still_searching() {
    constexpr double kPatternReportS = 0.5;
    if (stopped_) return false;
    if (internal::Clock::now() >= limits_.deadline) {
      stopped_ = Termination::kTimeLimit;
      return false;
    }
    const double now = elapsed_s();
    if (progress_ && (!patterns_reported_ || now - last_report_s_ >= kPatternReportS)) {
      last_report_s_ = now;
      patterns_reported_ = true;
      if (!with_best_(IterationSummary::of_phase("patterns", 0, kNaN, now))) {
        stopped_ = Termination::kCancelled;
        return false;
      }
    }
    return true;
  }

  // Refines one initial lap for M laps; keeps it when it is the best total so far. Returns
  // its total energy, NaN when infeasible.
  double refine(const PatternCandidate& c, int M) {
    refining_laps_ = M;
    RefinedLap r = refine_lap(sc_, c, M, slot_s_, limits_);
    const Termination t = r.lap.summary.termination;
    if (t == Termination::kCancelled || t == Termination::kTimeLimit) stopped_ = t;
    plan_.summary.ipopt_solves += r.lap.summary.ipopt_solves;
    plan_.summary.iterations += r.lap.summary.iterations;
    plan_.summary.inner_iterations += r.lap.summary.inner_iterations;
    if (!r.lap.evaluation.feasible) return kNaN;
    const double total = M * r.lap.evaluation.energy_J;
    if (at_nominal_slot()) keep_if_best(total);
    if (!best_ || total < best_->laps * best_->lap.evaluation.energy_J) best_ = std::move(r);
    return total;
  }

  // Refines the pattern lap c for M laps; on the coarse grid, an 8-shape also from its axis
  // turned by 90 degrees: the refined lap depends on the start (wind, M = 15, 8-shape on 1 s
  // slots: 131.5 kJ from the axis at 0 degrees, 84.8 kJ from 45, 90 or 135 degrees). Returns
  // the better total, NaN when neither is feasible.
  double refine_pattern(const PatternCandidate& c, int M) {
    const double total = refine(on_grid(c, M), M);
    if (at_nominal_slot() || c.shape.pattern != Pattern::kEight) return total;
    PatternCandidate turned = c;
    turned.shape.orientation_deg = std::fmod(c.shape.orientation_deg + 90, 180);
    return std::fmin(total, refine(on_grid(turned, M), M));
  }

  // The refined lap for `from.laps` as the start for M laps: the same lap when it needs less
  // data (it stays feasible), stretched by from.laps / M when it needs more.
  PatternCandidate warm_start(const RefinedLap& from, int M) const {
    const Trajectory& lap = from.lap.trajectory;
    return with_lap(
        from.initial,
        M >= from.laps ? lap : retime(lap, lap.duration_s() * from.laps / M, sc_.wind, slot_s_), M);
  }

  // The pattern lap of c (same shape and period) on the grid being searched.
  PatternCandidate on_grid(const PatternCandidate& c, int M) const {
    if (at_nominal_slot()) return c;
    return with_lap(c, pattern_lap(c.shape, c.period_s, sc_.wind, slot_s_), M);
  }

  // `from` with another lap for M laps: its TDMA schedule and exact energy (infinite when
  // the evaluator rejects it).
  PatternCandidate with_lap(const PatternCandidate& from, Trajectory lap, int M) const {
    PatternCandidate start = from;
    start.lap = std::move(lap);
    const std::vector<Buoy> buoys = per_lap(sc_.buoys, M);
    start.schedule = schedule_lp(buoys, sc_.params, start.lap).schedule;
    start.period_s = start.lap.duration_s();
    const Evaluation e =
        evaluate(buoys, sc_.wind, sc_.params, closed_lap(), start.lap, start.schedule);
    start.energy_J = e.feasible ? e.energy_J : std::numeric_limits<double>::infinity();
    return start;
  }

  static const PatternCandidate* pattern_lap_of(const InitialLaps& initial, Pattern pattern,
                                                int M) {
    const auto found = initial.find(pattern);
    if (found == initial.end()) return nullptr;
    for (const auto& [laps, c] : found->second)
      if (laps == M) return &c;
    return nullptr;
  }

  // The candidate past `last` (in the direction of target) whose M is nearest target.
  static const std::pair<int, PatternCandidate>* nearest_beyond(
      const std::vector<std::pair<int, PatternCandidate>>& candidates, int last, double target) {
    const std::pair<int, PatternCandidate>* best = nullptr;
    for (const auto& c : candidates) {
      const bool beyond = target > last ? c.first > last : c.first < last;
      if (beyond && (!best || std::abs(std::log(c.first / target)) <
                                  std::abs(std::log(best->first / target))))
        best = &c;
    }
    return best;
  }

  // Keeps the better refined total of a (pattern, M) row of the sweep: totals at the
  // nominal slot only, those of the plan's grid.
  void record(Pattern pattern, int M, double total) {
    if (!at_nominal_slot()) return;
    for (SweepEntry& row : result_.sweep)
      if (row.laps == M && row.shape.pattern == pattern &&
          !(row.energy_J <= total))  // NaN rows take any total
        row.energy_J = std::isnan(total) ? row.energy_J : total;
  }

  // The best mission energy of a lap the evaluator found feasible (a pattern lap or a
  // refined one) on the plan's grid: every progress report carries it once there is one. A
  // lap of the coarse grid the search ranks M on is another grid's (about 0.1 % below the
  // nominal grid's), as a transit's screening plans are.
  void keep_if_best(double total_J) {
    if (std::isnan(best_total_J_) || total_J < best_total_J_) best_total_J_ = total_J;
  }

  Plan without_lap() {
    plan_.status = stopped_ ? status_of(*stopped_, false) : PlanStatus::kFailed;
    plan_.message = stopped_ ? "stopped before any lap was refined"
                             : "failed (not proven infeasible): no pattern lap collects the "
                               "data within the speed and acceleration limits";
    plan_.summary.termination = stopped_.value_or(Termination::kFailure);
    plan_.summary.message = plan_.message;
    result_.laps = laps_.front();
    plan_.cyclical = result_;
    return std::move(plan_);
  }

  const Scenario& sc_;
  const CyclicalMission& mission_;
  const IterationCallback& progress_;
  double best_total_J_ = kNaN;
  int refining_laps_ = 1;  // M of the lap being refined: a probed lap's mission is M laps
  const IterationCallback with_best_;
  const internal::RunLimits limits_;
  const std::vector<int> laps_;
  double slot_s_;  // the grid refined on: kRankingSlots nominal slots while searching M
  Plan plan_;
  CyclicalResult result_;
  std::optional<RefinedLap> best_;
  std::optional<Termination> stopped_;         // set when a cancel or the deadline cut the search
  std::set<std::pair<Pattern, int>> refined_;  // (pattern, M) refined from the pattern's lap
  double last_report_s_ = 0;                   // elapsed_s() of the last "patterns" report
  bool patterns_reported_ = false;
};

}  // namespace

Plan solve_cyclical(const Scenario& sc, const IterationCallback& progress) {
  if (BadFields errors = validate_cyclical(sc); !errors.empty()) throw InvalidScenario(errors);
  CyclicalSearch search(sc, progress);
  InitialLaps initial = search.initial_laps();
  search.refine_most_promising(initial);
  search.probe_laps(initial);
  search.descend_over_laps();
  search.refine_at_nominal_slot(initial);
  return search.finish();
}

}  // namespace buoyplan
