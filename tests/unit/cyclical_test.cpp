// The cyclical framework (Algorithms 1 and 2) against the paper and the reference figures of
// docs/model.md.
#include <doctest/doctest.h>

#include <cmath>

#include "solver/cyclical.h"
#include "solver/evaluate.h"
#include "solver/patterns.h"
#include "solver/schedule_lp.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::kNoWallClockLimit_s;

namespace {

Scenario one_buoy_laps(double data_bits, std::optional<int> laps, Pattern pattern,
                       Vec2 wind = Vec2::Zero()) {
  Scenario s;
  s.mission = CyclicalMission{};
  s.buoys = {{"b1", Vec2(0, 0), data_bits}};
  s.wind = wind;
  std::get<CyclicalMission>(s.mission).laps = laps;
  std::get<CyclicalMission>(s.mission).pattern = pattern;
  s.solver.time_limit_s = kNoWallClockLimit_s;
  return s;
}

void check_closed_and_evaluated(const Scenario& s, const Plan& p) {
  REQUIRE(p.cyclical);
  const Requirements need = requirements(s, p.cyclical->laps);
  const Evaluation e =
      evaluate(need.buoys, s.wind, s.params, need.boundary, p.trajectory, p.schedule);
  CHECK(e.feasible);
  CHECK((p.trajectory.q.back() - p.trajectory.q.front()).norm() < 1e-3);
  CHECK((p.trajectory.v.back() - p.trajectory.v.front()).norm() < 1e-3);
  CHECK(e.energy_J == doctest::Approx(p.evaluation.energy_J));
  CHECK(p.energy_J == doctest::Approx(p.cyclical->laps * e.energy_J));
}

PatternSearch calm_search(double data_bits) {
  PatternSearch search;
  search.buoys = {{"b1", Vec2(0, 0), data_bits}};
  return search;
}

}  // namespace

TEST_CASE("a pattern lap satisfies the dynamics exactly and closes") {
  for (Pattern pattern : {Pattern::kCircle, Pattern::kEight, Pattern::kLoops}) {
    CAPTURE(to_string(pattern));
    LapShape shape;
    shape.pattern = pattern;
    shape.loops = pattern == Pattern::kLoops ? 3 : 1;
    shape.radius_m = 150;
    shape.orientation_deg = 30;
    const Vec2 wind(0, 10);
    const Trajectory lap = pattern_lap(shape, lap_length(shape) / 25.0, wind, 0.5);
    Boundary closed;
    closed.closed = true;
    const Evaluation e = evaluate({}, wind, Parameters{}, closed, lap,
                                  Schedule{Eigen::MatrixXd::Zero(lap.num_slots(), 0)});
    CHECK(e.feasible);
    CHECK(e.violations.position_dynamics_m < 1e-9);
    CHECK(lap.duration_s() == doctest::Approx(lap_length(shape) / 25.0));
  }
}

TEST_CASE("the initial-pattern search is deterministic and its laps pass the LP") {
  const PatternSearch search = calm_search(6e9);
  for (Pattern pattern : {Pattern::kCircle, Pattern::kEight}) {
    const auto shapes = search.rate_shapes(pattern);
    for (int laps : {8, 20}) {
      const auto a = search.best_lap(shapes, laps),
                 b = search.best_lap(search.rate_shapes(pattern), laps);
      REQUIRE(a);
      REQUIRE(b);
      CHECK(a->energy_J == b->energy_J);
      CHECK(a->period_s == b->period_s);
      const std::vector<Buoy> lap_buoys = per_lap(search.buoys, laps);
      const ScheduleResult lp =
          schedule_lp(lap_buoys, search.params,
                      std::vector<Vec2>(a->lap.q.begin(), a->lap.q.end() - 1), a->lap.slot_s);
      CHECK(lp.feasible);
    }
  }
}

TEST_CASE("calm air: the best circle is docs/model.md's (about 158 m, 25 m/s, 68.5 kbit/J)") {
  const PatternSearch search = calm_search(6e9);
  const auto c = search.best_lap(search.rate_shapes(Pattern::kCircle), 20);
  REQUIRE(c);
  CHECK(c->shape.radius_m == doctest::Approx(158).epsilon(0.1));
  CHECK(lap_length(c->shape) / c->period_s == doctest::Approx(25.2).epsilon(0.1));
  CHECK(3e8 / c->energy_J == doctest::Approx(68.5e3).epsilon(0.02));
}

TEST_CASE("calm air crossover: the 8-shape is better at M = 6, the circle at M = 20" *
          doctest::test_suite("slow")) {
  const PatternSearch search = calm_search(6e9);
  const auto circles = search.rate_shapes(Pattern::kCircle),
             eights = search.rate_shapes(Pattern::kEight);
  CHECK(search.best_lap(eights, 6)->energy_J < search.best_lap(circles, 6)->energy_J);
  CHECK(search.best_lap(circles, 20)->energy_J < search.best_lap(eights, 20)->energy_J);
  // ... and after refinement, as the paper's Fig. MVE.
  const Plan eight6 = solve(one_buoy_laps(6e9, 6, Pattern::kEight));
  const Plan circle6 = solve(one_buoy_laps(6e9, 6, Pattern::kCircle));
  const Plan eight20 = solve(one_buoy_laps(6e9, 20, Pattern::kEight));
  const Plan circle20 = solve(one_buoy_laps(6e9, 20, Pattern::kCircle));
  CHECK(eight6.energy_J < circle6.energy_J);
  CHECK(circle20.energy_J < eight20.energy_J);
}

TEST_CASE("every returned lap is closed, passes the evaluator, and is no worse than its pattern") {
  for (const Scenario& s : {one_buoy_laps(6e9, 20, Pattern::kCircle),
                            one_buoy_laps(6e9, 15, Pattern::kEight, Vec2(0, 10)),
                            one_buoy_laps(4e9, 8, Pattern::kLoops)}) {
    const Plan p = solve(s);
    CHECK(p.status == PlanStatus::kOptimal);
    check_closed_and_evaluated(s, p);
    CHECK(p.evaluation.energy_J <= p.cyclical->initial_lap_energy_J * (1 + 1e-9));
  }
}

TEST_CASE("calm air: no cyclical plan beats the bits-per-joule bounds of docs/model.md") {
  const Plan p = solve(one_buoy_laps(6e9, 20, Pattern::kCircle));
  const double bits_per_joule = 6e9 / p.energy_J;
  CHECK(bits_per_joule < 99.7e3);  // max rate over min power: no path can beat it
  CHECK(bits_per_joule == doctest::Approx(68.5e3).epsilon(0.03));
}

TEST_CASE("10 m/s wind: the refined 8-shape lap flies its axis across the wind") {
  const Plan p = solve(one_buoy_laps(6e9, 15, Pattern::kEight, Vec2(0, 10)));
  REQUIRE(p.cyclical);
  const double axis = p.cyclical->shape.orientation_deg;  // wind blows along +y (90 deg)
  CHECK(std::abs(std::remainder(axis - 90.0, 180.0)) >= 45.0);
  // The lap is wider across the wind (x) than along it (y).
  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
  for (const Vec2& q : p.trajectory.q)
    x_lo = std::min(x_lo, q.x()), x_hi = std::max(x_hi, q.x()), y_lo = std::min(y_lo, q.y()),
    y_hi = std::max(y_hi, q.y());
  CHECK(x_hi - x_lo > y_hi - y_lo);
}

TEST_CASE("five buoys on a line: the lap is longer along the line than across it" *
          doctest::test_suite("slow")) {
  Scenario s;
  s.mission = CyclicalMission{};
  for (int k = 0; k < 5; ++k)
    s.buoys.push_back({"b" + std::to_string(k), Vec2(-400 + 200.0 * k, 0), 1e9});
  std::get<CyclicalMission>(s.mission).laps = 5;  // 200 Mbit per buoy and lap
  s.solver.time_limit_s = kNoWallClockLimit_s;
  const Plan p = solve(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  check_closed_and_evaluated(s, p);
  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
  for (const Vec2& q : p.trajectory.q)
    x_lo = std::min(x_lo, q.x()), x_hi = std::max(x_hi, q.x()), y_lo = std::min(y_lo, q.y()),
    y_hi = std::max(y_hi, q.y());
  CHECK(x_hi - x_lo > 1.5 * (y_hi - y_lo));
  for (std::size_t k = 0; k < 5; ++k) CHECK(p.evaluation.collected_bits[k] >= 2e8 * (1 - 1e-6));
}

TEST_CASE("laps searched: the sweep covers 100 Mbit to 1 Gbit per lap and the plan is its best") {
  const Scenario s = one_buoy_laps(6e9, std::nullopt, Pattern::kCircle);
  const std::vector<int> laps = laps_to_try(s.buoys);
  CHECK(laps.front() == 6);
  CHECK(laps.back() == 60);
  const Plan p = solve(s);
  REQUIRE(p.cyclical);
  CHECK(p.cyclical->sweep.size() == laps.size());
  for (const SweepEntry& row : p.cyclical->sweep)
    if (std::isfinite(row.energy_J)) CHECK(p.energy_J <= row.energy_J * (1 + 1e-9));
  CHECK(p.cyclical->laps >= 15);  // the paper: the circle's best total is near M = 20
  CHECK(p.cyclical->laps <= 25);
}

// The paper's 6 Gbit cases: auto, told neither M nor pattern, against fixed-M refinements
// of the circle and the 8-shape over the M where the best laps lie (calm: M near 20; wind:
// the best fixed-M lap found was the 8-shape at M = 15, where auto once returned M = 6).
namespace {

void check_auto_beats_fixed_laps(Vec2 wind) {
  const Scenario s = one_buoy_laps(6e9, std::nullopt, Pattern::kAuto, wind);
  const Plan automatic = solve(s);
  check_closed_and_evaluated(s, automatic);
  // The search ranks on a coarser grid; the plan's lap is refined at the nominal slot, which
  // a free duration stretches by at most 1.5 (solver/refine.cpp).
  CHECK(automatic.trajectory.slot_s <= 1.5 * s.params.slot_s);
  // Never worse than the fixed-M run at its own M and pattern either.
  const Plan same =
      solve(one_buoy_laps(6e9, automatic.cyclical->laps, automatic.cyclical->shape.pattern, wind));
  CHECK(automatic.energy_J <= same.energy_J * (1 + 1e-6));
  for (Pattern pattern : {Pattern::kCircle, Pattern::kEight})
    for (int laps : {6, 10, 15, 20}) {
      const Plan fixed = solve(one_buoy_laps(6e9, laps, pattern, wind));
      if (!fixed.evaluation.feasible) continue;
      INFO("M = " << laps << ", pattern " << static_cast<int>(pattern));
      CHECK(automatic.energy_J <= fixed.energy_J * (1 + 1e-6));
    }
}

}  // namespace

TEST_CASE("auto is never worse than the best fixed-M refinement: calm air" *
          doctest::test_suite("slow")) {
  check_auto_beats_fixed_laps(Vec2::Zero());
}

TEST_CASE("auto is never worse than the best fixed-M refinement: 10 m/s wind" *
          doctest::test_suite("slow")) {
  check_auto_beats_fixed_laps(Vec2(0, 10));
}

TEST_CASE("an entry leg from the mission's start joins the lap at its first point and speed") {
  Scenario s = one_buoy_laps(3e9, 10, Pattern::kCircle);
  std::get<CyclicalMission>(s.mission).start = Vec2(-1500, 300);
  const Plan p = solve(s);
  REQUIRE(p.cyclical);
  REQUIRE(p.cyclical->entry);
  const Leg& leg = *p.cyclical->entry;
  CHECK(leg.evaluation.feasible);
  CHECK((leg.trajectory.q.front() - Vec2(-1500, 300)).norm() < 1e-3);
  CHECK((leg.trajectory.q.back() - p.trajectory.q.front()).norm() < 1e-3);
  CHECK((leg.trajectory.v.back() - p.trajectory.v.front()).norm() < 1e-3);
  CHECK(leg.evaluation.energy_J > 0);
}

namespace {

FlownPlan flown(const Plan& p) {
  FlownPlan f{p.trajectory, p.schedule, p.cyclical->laps, std::nullopt, {}};
  if (p.cyclical->entry)
    f.entry = p.cyclical->entry->trajectory, f.entry_schedule = p.cyclical->entry->schedule;
  return f;
}

// Issue 21's reproducer: the 6 Gbit, 15-lap 8-shape in a 10 m/s wind from the south, entered
// from (-800, -300). Its entry was the pattern's connector, at 3 to 66 m/s, 47.9 kJ uncounted.
Scenario entered_eight() {
  Scenario s = one_buoy_laps(6e9, 15, Pattern::kEight, Vec2(0, 10));
  std::get<CyclicalMission>(s.mission).start = Vec2(-800, -300);
  return s;
}

// Solved once for the tests below.
const Plan& entered_eight_plan() {
  static const Plan plan = solve(entered_eight());
  return plan;
}

}  // namespace

TEST_CASE("the entry leg is refined, flies within the envelope and costs a few kJ") {
  const Scenario s = entered_eight();
  const Plan& p = entered_eight_plan();
  REQUIRE(p.cyclical);
  REQUIRE(p.cyclical->entry);
  const Leg& entry = *p.cyclical->entry;
  CHECK(p.status == PlanStatus::kOptimal);
  CHECK(entry.evaluation.feasible);
  CHECK(entry.evaluation.violations.min_airspeed_mps == 0);
  // About 850 m: the straight line at the best constant airspeed costs about 3 kJ in calm
  // air (docs/model.md, "Reference figures"); the connector cost 47.9 kJ.
  CHECK(entry.evaluation.energy_J < 8e3);
  CHECK(entry.trajectory.q.front() == Vec2(-800, -300));
  CHECK((entry.trajectory.q.back() - p.trajectory.q.front()).norm() < 1e-3);
  CHECK((entry.trajectory.v.back() - p.trajectory.v.front()).norm() < 1e-3);
  // It collects on the way: the buoy is within 900 m of its whole path.
  CHECK(entry.evaluation.collected_bits[0] > 0);
}

TEST_CASE("a cyclical plan's totals are its entry plus laps times its lap, as check finds") {
  const Scenario s = entered_eight();
  const Plan& p = entered_eight_plan();
  REQUIRE(p.cyclical);
  REQUIRE(p.cyclical->entry);
  const Evaluation& entry = p.cyclical->entry->evaluation;
  const Evaluation& lap = p.evaluation;
  const Evaluation& total = p.cyclical->mission;
  const int M = p.cyclical->laps;
  CHECK(M == 15);
  CHECK(p.energy_J == doctest::Approx(entry.energy_J + M * lap.energy_J).epsilon(1e-12));
  CHECK(total.energy_J == p.energy_J);
  CHECK(total.duration_s == doctest::Approx(entry.duration_s + M * lap.duration_s).epsilon(1e-12));
  CHECK(total.lower_bound_J ==
        doctest::Approx(entry.lower_bound_J + M * lap.lower_bound_J).epsilon(1e-12));
  CHECK(total.collected_bits[0] ==
        doctest::Approx(entry.collected_bits[0] + M * lap.collected_bits[0]).epsilon(1e-12));
  CHECK(total.feasible);

  // The plan read back is judged the same way, entry included.
  const MissionEvaluation again = evaluate_mission(s, flown(p));
  REQUIRE(again.entry);
  CHECK(again.total.energy_J == doctest::Approx(p.energy_J).epsilon(1e-12));
  CHECK(again.total.feasible);
}

TEST_CASE("an entry leg that breaks the envelope, or none where one is needed, fails the plan") {
  const Scenario s = entered_eight();
  const Plan& p = entered_eight_plan();
  REQUIRE(p.cyclical);
  REQUIRE(p.cyclical->entry);

  FlownPlan slow = flown(p);
  const int n = slow.entry->num_slots() / 2;
  slow.entry->v[n] *= 0.2;  // below V* (10 m/s in this wind) and off the dynamics
  const MissionEvaluation broken = evaluate_mission(s, slow);
  REQUIRE(broken.entry);
  CHECK_FALSE(broken.entry->feasible);
  CHECK(broken.entry->violations.min_airspeed_mps > 1.0);
  CHECK(broken.main.feasible);
  CHECK_FALSE(broken.total.feasible);
  CHECK(broken.total.violations.min_airspeed_mps == broken.entry->violations.min_airspeed_mps);

  FlownPlan without = flown(p);
  without.entry.reset();
  const MissionEvaluation missing = evaluate_mission(s, without);
  REQUIRE(missing.entry);
  CHECK_FALSE(missing.total.feasible);
  CHECK(missing.total.violations.boundary_m ==
        doctest::Approx((Vec2(-800, -300) - p.trajectory.q.front()).norm()));
}

TEST_CASE("sca refines a lap too, never rising, never worse than the pattern") {
  Scenario s = one_buoy_laps(6e9, 20, Pattern::kCircle);
  s.solver.method = Method::kSca;
  s.solver.max_iterations = 20;
  const Plan p = solve(s);
  check_closed_and_evaluated(s, p);
  CHECK(p.evaluation.energy_J <= p.cyclical->initial_lap_energy_J * (1 + 1e-9));
}

TEST_CASE("cyclical bad input names the field") {
  Scenario s = one_buoy_laps(6e9, 0, Pattern::kCircle);
  CHECK_THROWS_WITH_AS(solve(s), doctest::Contains("mission.laps"), std::invalid_argument);
  s = one_buoy_laps(0, 5, Pattern::kCircle);
  CHECK_THROWS_WITH_AS(solve(s), doctest::Contains("buoys"), std::invalid_argument);
}

TEST_CASE("a cyclical search stops on cancel and on its time limit, returning what it has") {
  Scenario s = one_buoy_laps(6e9, std::nullopt, Pattern::kAuto);
  int calls = 0;
  const Plan cancelled = solve(s, [&](const IterationSummary&) { return ++calls < 3; });
  CHECK(cancelled.status == PlanStatus::kCancelled);
  s.solver.time_limit_s = 0.3;
  const Plan limited = solve(s);
  CHECK(limited.status == PlanStatus::kTimeLimit);
}
