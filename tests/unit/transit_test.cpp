// Problem (P), one flight, by both methods: feasible, better than the benchmark, honest.
#include <doctest/doctest.h>

#include <cmath>

#include "solver/benchmark.h"
#include "solver/evaluate.h"
#include "solver/internal/sca_subproblem.h"
#include "solver/loiter.h"
#include "solver/paths.h"
#include "solver/refine.h"
#include "solver/schedule_lp.h"
#include "solver/transit.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::chain_flight;

namespace {

// The evaluator's verdict, recomputed here from the plan's own trajectory and schedule.
Evaluation recheck(const Scenario& s, const Plan& p) {
  return evaluate(s.buoys, s.wind, s.params, boundary_of(std::get<TransitMission>(s.mission)),
                  p.trajectory, p.schedule);
}

// SCA with the benchmark's duration and a bounded number of steps keeps the test short.
Scenario sca_flight(double data_bits, double wind_x) {
  Scenario s = chain_flight(data_bits, wind_x, Method::kSca);
  s.solver.max_iterations = 25;
  return s;
}

// The flight refined from its bent benchmark line alone (solve_transit may start elsewhere).
Refined refined_from_line(const Scenario& s) {
  BenchmarkLine line;
  benchmark(s, &line);
  const TransitMission& m = std::get<TransitMission>(s.mission);
  Flight f{s.buoys, s.wind, s.params, boundary_of(m), s.solver};
  f.free_duration = !m.duration_s;
  return refine(f, bent(line.trajectory), limits_for(s.solver, {}));
}

}  // namespace

TEST_CASE("nlp beats the benchmark at 600 Mbit in calm air, tailwind and headwind") {
  for (double wind : {0.0, 5.0, -5.0}) {
    CAPTURE(wind);
    const Scenario s = chain_flight(6e8, wind);
    const Plan p = solve_transit(s);
    CHECK(p.status == PlanStatus::kOptimal);
    CHECK(p.evaluation.feasible);
    CHECK(recheck(s, p).energy_J == doctest::Approx(p.evaluation.energy_J));
    REQUIRE(p.benchmark.feasible);
    CHECK(p.evaluation.energy_J < 0.9 * p.benchmark.energy_J);
    CHECK(p.evaluation.energy_J > p.evaluation.lower_bound_J);
    CHECK(p.evaluation.collected_bits[0] >= 6e8 * (1 - 1e-6));
  }
}

TEST_CASE("sca beats the benchmark at 600 Mbit in all three winds, its bound never rising") {
  for (double wind : {0.0, 5.0, -5.0}) {
    CAPTURE(wind);
    Scenario s = sca_flight(6e8, wind);
    std::get<TransitMission>(s.mission).duration_s =
        86;  // near the benchmark's own duration in each wind
    const Plan p = solve_transit(s);
    CHECK(p.evaluation.feasible);
    REQUIRE(p.benchmark.energy_J > 0);
    const Plan free_line = solve_transit(chain_flight(6e8, wind));  // benchmark at its best speed
    CHECK(p.evaluation.energy_J < free_line.benchmark.energy_J);
    // Two steps at least: the nominal grid's run starts from the coarse screening's plan.
    REQUIRE(p.summary.records.size() >= 2);
    for (std::size_t i = 1; i < p.summary.records.size(); ++i) {
      CAPTURE(i);
      // The SCA objective (an upper bound on the exact energy) never rises...
      CHECK(p.summary.records[i].objective <= p.summary.records[i - 1].objective * (1 + 1e-7));
    }
    for (const IterationSummary& r : p.summary.records)
      CHECK(r.energy_J <= r.objective * (1 + 1e-7));
  }
}

TEST_CASE("the SCA bound with y = |v| is never below the exact energy, even when braking") {
  Trajectory t;
  t.slot_s = 0.5;
  Vec2 q(0, 0), v(40, 0);
  for (int n = 0; n < 40; ++n) {
    const Vec2 a(n % 10 < 5 ? -4.0 : 3.0, n % 7 < 3 ? 2.0 : -1.0);  // hard braking slots
    t.q.push_back(q), t.v.push_back(v), t.a.push_back(a);
    q += v * 0.5 + 0.125 * a;
    v += 0.5 * a;
  }
  t.q.push_back(q), t.v.push_back(v);
  const Parameters p;
  const Schedule none{Eigen::MatrixXd::Zero(40, 0)};
  const double exact = evaluate({}, Vec2::Zero(), p, {}, t, none).energy_J;
  CHECK(internal::sca_energy_bound(p, t) >= exact);
}

TEST_CASE("a free flight time grows over regrids until the data fits (tailwind, 3 Gbit)" *
          doctest::test_suite("slow")) {
  // The first grid's slot stretches to its bound short of the data; each regrid must start
  // from the run before it. Regridding from the best run so far re-solved that short first
  // run unchanged and returned it, failed (seen in make bench, tailwind 2.6 and 3 Gbit).
  // Refined from the bent line: solve_transit starts this flight from a loiter alone, whose
  // slot no longer reaches its bound.
  const Scenario s = chain_flight(3e9, 5);
  const Refined r = refined_from_line(s);
  CHECK(r.summary.termination == Termination::kConverged);
  CHECK(r.evaluation.feasible);
  CHECK(r.summary.ipopt_solves >= 2);
  CHECK(r.evaluation.collected_bits[0] >= 3e9 * (1 - 1e-6));
}

TEST_CASE("halving the slot changes the optimum energy by well under 1 %") {
  Scenario coarse = chain_flight(6e8, 0);
  Scenario fine = coarse;
  fine.params.slot_s = 0.25;
  const Plan a = solve_transit(coarse), b = solve_transit(fine);
  REQUIRE(a.evaluation.feasible);
  REQUIRE(b.evaluation.feasible);
  CHECK(std::abs(a.evaluation.energy_J - b.evaluation.energy_J) < 0.005 * a.evaluation.energy_J);
}

TEST_CASE("a given duration is met exactly, with the slot stretched to fit") {
  Scenario s = chain_flight(2e8, 0);
  std::get<TransitMission>(s.mission).duration_s = 40.1;
  const Plan p = solve_transit(s);
  CHECK(p.evaluation.feasible);
  CHECK(p.trajectory.duration_s() == doctest::Approx(40.1));
  CHECK(p.trajectory.num_slots() == 80);
  CHECK(p.trajectory.slot_s == doctest::Approx(40.1 / 80));
}

TEST_CASE("given end velocities are met; a free one equals the other end's") {
  Scenario s = chain_flight(4e8, 0);
  std::get<TransitMission>(s.mission).start_velocity = Vec2(30, 0);
  std::get<TransitMission>(s.mission).end_velocity = Vec2(20, 10);
  const Plan p = solve_transit(s);
  CHECK(p.evaluation.feasible);
  CHECK((p.trajectory.v.front() - Vec2(30, 0)).norm() < 1e-4);
  CHECK((p.trajectory.v.back() - Vec2(20, 10)).norm() < 1e-4);
  std::get<TransitMission>(s.mission).end_velocity.reset();
  const Plan q = solve_transit(s);
  CHECK((q.trajectory.v.back() - Vec2(30, 0)).norm() < 1e-4);
}

TEST_CASE("more data than the duration times the best rate is infeasible, with its bound") {
  Scenario s = chain_flight(1.2e9, 5);
  std::get<TransitMission>(s.mission).duration_s = 60;
  const Plan p = solve_transit(s);
  CHECK(p.status == PlanStatus::kInfeasible);
  REQUIRE(p.infeasibility);
  CHECK(p.infeasibility->bound == "data_volume");
  CHECK(p.infeasibility->needed == doctest::Approx(1.2e9));
  // 60 s directly above the buoy: log2(1 + 1e7 / 100^2) Mbit/s.
  CHECK(p.infeasibility->limit == doctest::Approx(60e6 * std::log2(1001.0)).epsilon(1e-4));
  CHECK(p.message.find("proven") != std::string::npos);
}

TEST_CASE("an end beyond reach in the given time is infeasible, with its bound") {
  Scenario s = chain_flight(1e7, 0);  // within the data bound of 5 s
  std::get<TransitMission>(s.mission).duration_s = 5;
  const Plan p = solve_transit(s);
  CHECK(p.status == PlanStatus::kInfeasible);
  REQUIRE(p.infeasibility);
  CHECK(p.infeasibility->bound == "reach");
  CHECK(p.infeasibility->needed == doctest::Approx(1200));
  CHECK(p.infeasibility->limit == doctest::Approx(500).epsilon(1e-3));
}

// The reach bound by hand: the wind carries the start w T along the line in the duration T,
// so the end is |end - start - w T| away in the air, against v_max T = 100 T m (and the
// evaluator's tolerances: (100 + 1e-3) T + (slots + 2) 1e-3 m).
TEST_CASE("the reach bound counts the wind: a headwind puts an end beyond reach, a tailwind "
          "brings one within it") {
  Scenario head = chain_flight(1e7, -10);  // 1200 m to fly, into 10 m/s
  std::get<TransitMission>(head.mission).duration_s = 13;
  const Plan p = solve_transit(head);
  CHECK(p.status == PlanStatus::kInfeasible);
  REQUIRE(p.infeasibility);
  CHECK(p.infeasibility->bound == "reach");
  CHECK(p.infeasibility->needed == doctest::Approx(1200 + 10 * 13));  // calm: 1200, in reach
  CHECK(p.infeasibility->limit == doctest::Approx(1300).epsilon(1e-4));

  Scenario tail = chain_flight(1e7, 10);
  std::get<TransitMission>(tail.mission).duration_s = 11;  // 1100 m: short of 1200 in calm air
  CHECK_FALSE(infeasibility_bound(tail));                  // 1200 - 10 x 11 = 1090 m
  Scenario calm = tail;
  calm.wind = Vec2::Zero();
  const std::optional<InfeasibilityBound> beyond = infeasibility_bound(calm);
  REQUIRE(beyond);
  CHECK(beyond->needed == doctest::Approx(1200));
  const Plan flown = solve_transit(tail);
  CHECK(flown.status == PlanStatus::kOptimal);
  CHECK(flown.evaluation.duration_s == doctest::Approx(11));
}

TEST_CASE("a plan the solver cannot make feasible without a proof is failed, not infeasible") {
  // Under the data bound (6.0e8 bit in 60 s) but far more than 1200 m of flight in 60 s
  // lets the solver collect: nothing proves it infeasible.
  Scenario s = chain_flight(5.5e8, 0);
  std::get<TransitMission>(s.mission).duration_s = 60;
  const Plan p = solve_transit(s);
  CHECK_FALSE(p.infeasibility);
  CHECK(p.status != PlanStatus::kInfeasible);
  if (!p.evaluation.feasible) {
    CHECK(p.status == PlanStatus::kFailed);
    CHECK(p.message.find("not proven infeasible") != std::string::npos);
  }
}

TEST_CASE("a fixed duration longer than the straight line can use is flown by loitering") {
  Scenario s = chain_flight(1e8, 0);
  std::get<TransitMission>(s.mission).start = Vec2(-200, 0),
  std::get<TransitMission>(s.mission).end = Vec2(200, 0);
  std::get<TransitMission>(s.mission).duration_s = 300;  // 400 m at 1.3 m/s: below the stall speed
  s.params.slot_s = 1.0;
  const Plan p = solve_transit(s);
  CHECK_FALSE(p.benchmark.feasible);
  CHECK(p.status == PlanStatus::kOptimal);
  const Evaluation e = recheck(s, p);
  CHECK(e.feasible);
  CHECK(e.energy_J == doctest::Approx(p.evaluation.energy_J));
  CHECK(e.duration_s == doctest::Approx(300));
  double flown = 0;
  for (std::size_t n = 0; n + 1 < p.trajectory.q.size(); ++n)
    flown += (p.trajectory.q[n + 1] - p.trajectory.q[n]).norm();
  CHECK(flown > 3 * 400);  // it circled
}

TEST_CASE(
    "nlp refines a data flight from a loiter too when it starts cheaper, and keeps the "
    "better plan") {
  // The data family's N = 200 flight (T = 100 s, 6 Mbit/s): from the bent line alone nlp
  // stops at a local optimum about 1 % above the one the loiter start leads to.
  Scenario s = chain_flight(6e8, 0);
  std::get<TransitMission>(s.mission).duration_s = 100;
  const Plan p = solve_transit(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  CHECK(p.summary.ipopt_solves >= 3);  // both starts on the coarse grid, then the finalists
  const Refined from_line = refined_from_line(s);
  REQUIRE(from_line.evaluation.feasible);
  CHECK(p.evaluation.energy_J < 0.995 * from_line.evaluation.energy_J);
}

TEST_CASE("nlp screens both starts on a coarse grid, and reports no coarse plan's energy") {
  Scenario s = chain_flight(6e8, 0);
  std::get<TransitMission>(s.mission).duration_s = 100;
  double least_reported = INFINITY;
  const Plan p = solve_transit(s, [&](const IterationSummary& it) {
    least_reported = std::fmin(least_reported, it.best_energy_J);
    return true;
  });
  REQUIRE(p.status == PlanStatus::kOptimal);
  CHECK(p.trajectory.num_slots() == 200);
  // The coarse plans' energies are another grid's (lower here): never reported as the best.
  CHECK(least_reported >= p.energy_J * (1 - 1e-9));
}

TEST_CASE("sca from one start steps first on a coarse grid, then ends within 1 % of nlp") {
  const Scenario s = chain_flight(6e8, 5, Method::kSca);  // the loiter alone, duration free
  const Plan p = solve_transit(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  CHECK(p.trajectory.slot_s < 2 * s.params.slot_s);  // on the nominal grid, not the coarse
  // The nominal grid's steps start from the coarse plan: from the loiter itself the first
  // step's bound was 9 % above the last (9676 vs 8870 J), now the coarse run took that fall.
  REQUIRE(!p.summary.records.empty());
  CHECK(p.summary.records.front().objective <= 1.01 * p.summary.records.back().objective);
  CHECK(p.summary.iterations > static_cast<int>(p.summary.records.size()));  // coarse steps
  const Plan nlp = solve_transit(chain_flight(6e8, 5));
  REQUIRE(nlp.status == PlanStatus::kOptimal);
  CHECK(p.energy_J <= 1.01 * nlp.energy_J);
}

TEST_CASE("from the bent line, the data family's N = 100 flight takes at most twice the Ipopt "
          "iterations of N = 200") {
  // Issue 15: N = 100 reached its optimum by iteration 21, then wandered for 276 more.
  int iterations[2];
  for (int i : {0, 1}) {
    Scenario s = chain_flight(3e8 * (i + 1), 0);
    std::get<TransitMission>(s.mission).duration_s = 50.0 * (i + 1);
    const Refined r = refined_from_line(s);
    REQUIRE(r.evaluation.feasible);
    REQUIRE(r.summary.termination == Termination::kConverged);
    iterations[i] = r.summary.iterations;
  }
  CHECK(iterations[0] <= 2 * iterations[1]);
}

TEST_CASE("a loiter path fits the duration, the ends and the airspeed limits") {
  const Scenario s = chain_flight(6e9, 5);
  const TransitMission& m = std::get<TransitMission>(s.mission);
  LoiterRequest r{m.start, m.end, s.buoys, s.wind, s.params, boundary_of(m), 1000.0};
  const std::optional<Trajectory> t = loiter_path(r);
  REQUIRE(t);
  CHECK(t->duration_s() == doctest::Approx(1000));
  CHECK((t->q.front() - std::get<TransitMission>(s.mission).start).norm() < 1e-9);
  CHECK((t->q.back() - std::get<TransitMission>(s.mission).end).norm() < 1e-9);
  for (const Vec2& v : t->v) {
    CHECK(v.norm() >= min_airspeed(s.params, s.wind) - 1e-9);
    CHECK(v.norm() <= s.params.v_max + 1e-9);
  }
  // Sized by the data: the LP finds every bit on it.
  CHECK(schedule_lp(s.buoys, s.params, *t).feasible);
  r.duration_s.reset();  // as long as the data needs
  const std::optional<Trajectory> free = loiter_path(r);
  REQUIRE(free);
  CHECK(schedule_lp(s.buoys, s.params, *free).feasible);
  CHECK(free->duration_s() < 1000);
}

TEST_CASE("a loiter start passes the evaluator, with the same velocity at both ends") {
  // Straight tangent legs left the start and reached the end with headings 2 alpha apart
  // (15.4 m/s of v[0] - v[N] on this flight), and sampling the circle missed the dynamics
  // by up to 9 cm: no loiter passed, and a data flight started from a line far short of it.
  for (const double wind_x : {0.0, 5.0, -5.0}) {
    const Scenario s = chain_flight(6e9, wind_x);
    const TransitMission& m = std::get<TransitMission>(s.mission);
    const Boundary b = boundary_of(m);
    const std::optional<Trajectory> t =
        loiter_path({m.start, m.end, s.buoys, s.wind, s.params, b, std::nullopt});
    REQUIRE(t);
    CHECK((t->v.front() - t->v.back()).norm() < 1e-9);
    const Evaluation e =
        evaluate(s.buoys, s.wind, s.params, b, *t, schedule_lp(s.buoys, s.params, *t).schedule);
    CHECK(e.feasible);
  }
}

TEST_CASE("a free-duration data flight whose bent line falls short refines its loiter alone") {
  // 1 Gbit in calm air: the line collects too little, the loiter all of it; from the loiter
  // nlp reaches the line's optimum or better in one solve (measured: 14.63 vs 14.83 kJ).
  const Scenario s = chain_flight(1e9, 0);
  const Plan p = solve_transit(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  CHECK(p.summary.ipopt_solves == 1);
  const Refined from_line = refined_from_line(s);
  REQUIRE(from_line.evaluation.feasible);
  CHECK(p.evaluation.energy_J <= 1.001 * from_line.evaluation.energy_J);
}

TEST_CASE("bad input is refused with the field's name") {
  Scenario s = chain_flight(1e8, 0);
  s.buoys[0].data_bits = -1;
  CHECK_THROWS_WITH_AS(solve_transit(s), doctest::Contains("buoys.0.data_bits"),
                       std::invalid_argument);
  s = chain_flight(1e8, 0);
  s.params.a_max = 0;
  CHECK_THROWS_WITH_AS(solve_transit(s), doctest::Contains("a_max"), std::invalid_argument);
}

TEST_CASE("cancel from the progress callback stops the solve with a cancelled plan") {
  int calls = 0;
  const Plan p = solve_transit(chain_flight(1.4e9, 0), [&](const IterationSummary& progress) {
    ++calls;
    return progress.iteration < 3 || progress.phase == "benchmark";
  });
  CHECK(calls >= 3);
  CHECK(p.status == PlanStatus::kCancelled);
  CHECK(p.summary.termination == Termination::kCancelled);
}

TEST_CASE("two buoys beside the line share the slots, each getting its data") {
  Scenario s = chain_flight(0, 0);
  s.buoys = {{"north", Vec2(-200, 150), 2e8}, {"south", Vec2(250, -150), 3e8}};
  const Plan p = solve_transit(s);
  CHECK(p.status == PlanStatus::kOptimal);
  CHECK(p.evaluation.collected_bits[0] >= 2e8 * (1 - 1e-6));
  CHECK(p.evaluation.collected_bits[1] >= 3e8 * (1 - 1e-6));
  CHECK(p.evaluation.violations.tdma_s < 1e-6);
  CHECK(p.evaluation.energy_J < p.benchmark.energy_J);
}

TEST_CASE("with a fixed duration every slot's time goes to the buoys, none to one without data") {
  // Issue 21: TDMA times cost no energy, so where no data row binds Ipopt left them
  // undetermined inside (0, T), and on long flights MUMPS's factorisation of that nearly
  // singular system grew without end inside one iteration.
  Scenario s = chain_flight(6e8, 0);
  s.buoys.push_back({"idle", Vec2(300, 200), 0});
  std::get<TransitMission>(s.mission).duration_s = 200;
  const Plan p = solve_transit(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  CHECK(recheck(s, p).feasible);
  const double slot = p.trajectory.slot_s;
  for (int n = 0; n < p.trajectory.num_slots(); ++n) {
    CAPTURE(n);
    CHECK(p.schedule.tau(n, 0) == doctest::Approx(slot).epsilon(1e-9));
    CHECK(p.schedule.tau(n, 1) == 0.0);
  }
}

TEST_CASE("with a fixed duration two buoys with data to spare share every slot equally") {
  // Issue 21: between buoys whose data rows do not bind the split of a slot costs nothing,
  // so it was undetermined (here it drifted as far as 0.05 s : 0.45 s of a 0.5 s slot), and
  // on long flights MUMPS stalled on it inside one Ipopt iteration (two buoys of 2 Gbit in
  // 1500 s: time_limit). nlp's share term makes equal shares the one split.
  Scenario s = chain_flight(0, 0);
  s.buoys = {{"north", Vec2(-150, 80), 1e8}, {"south", Vec2(200, -60), 1e8}};
  std::get<TransitMission>(s.mission).duration_s = 200;
  const Plan p = solve_transit(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  const Evaluation e = recheck(s, p);
  CHECK(e.feasible);
  REQUIRE(e.collected_bits[0] > 2e8);  // data to spare: neither data row binds
  REQUIRE(e.collected_bits[1] > 2e8);
  const double slot = p.trajectory.slot_s;
  for (int n = 0; n < p.trajectory.num_slots(); ++n) {
    CAPTURE(n);
    CHECK(p.schedule.tau(n, 0) == doctest::Approx(slot / 2).epsilon(1e-3));
    CHECK(p.schedule.tau(n, 1) == doctest::Approx(slot / 2).epsilon(1e-3));
  }
}

TEST_CASE("a long fixed-duration transit ends optimal, passes the evaluator, listens all along") {
  // Issue 21's 2.4 Gbit in 800 s (N = 1600), which loiters and could collect 1.9 times its
  // data: it ended time_limit after 60 s, one Ipopt iteration taking 16 s and the next not
  // ending; it takes 29 iterations now.
  Scenario s = chain_flight(2.4e9, 0);
  std::get<TransitMission>(s.mission).duration_s = 800;
  const Plan p = solve_transit(s);
  CHECK(p.status == PlanStatus::kOptimal);
  const Evaluation e = recheck(s, p);
  CHECK(e.feasible);
  CHECK(e.energy_J == doctest::Approx(p.evaluation.energy_J));
  CHECK(e.duration_s == doctest::Approx(800));
  CHECK(e.collected_bits[0] >= 2.4e9 * (1 - 1e-6));
  int partial_slots = 0;
  for (int n = 0; n < p.trajectory.num_slots(); ++n)
    partial_slots += p.schedule.tau(n, 0) < p.trajectory.slot_s * (1 - 1e-9);
  CHECK(partial_slots == 0);
}
