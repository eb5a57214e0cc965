// Plans that bound their risk (issue 24): margins chosen by sampling and discarding.
#include <doctest/doctest.h>

#include "solver/risk.h"
#include "solver/risk_bounded.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;

namespace {

DrawNeed need(std::vector<double> data, double airspeed = 0, double acceleration_scale = 1) {
  DrawNeed n;
  n.margins.data_factor = std::move(data);
  n.margins.airspeed_mps = airspeed;
  n.margins.acceleration_scale = acceleration_scale;
  return n;
}

DrawNeed unfixable(std::size_t num_buoys) {
  DrawNeed n = need(std::vector<double>(num_buoys, 1.0));
  n.fixable = false;
  return n;
}

Scenario two_buoys() {
  Scenario sc;
  sc.buoys = {{"a", Vec2(0, 0), 9e8}, {"b", Vec2(100, 0), 1e8}};
  sc.wind = Vec2(0, 10);
  sc.params.v_stall = 3;
  sc.params.a_max = 5;
  return sc;
}

}  // namespace

TEST_CASE("draws_to_discard: the scenario approach's (k + d) / (n + 1) within the safe share of epsilon") {
  // 0.8 x 0.01 x 1001 = 8.008: k + 3 <= 8.008.
  CHECK(draws_to_discard(1000, 3, 0.01) == 5);
  CHECK(draws_to_discard(1000, 8, 0.01) == 0);
  CHECK(draws_to_discard(1000, 9, 0.01) < 0);
  CHECK(draws_to_discard(10000, 3, 0.01) == 77);
}

TEST_CASE("in_sample_draws: enough that two may be discarded, never fewer than asked, at most 20 000") {
  CHECK(in_sample_draws(1000, 3, 0.01) == 1000);  // 625 would do
  CHECK(in_sample_draws(100, 3, 0.01) == 625);    // (2 + 3) / (0.8 x 0.01)
  CHECK(in_sample_draws(1000, 3, 1e-5) == 20000);
  const int n = in_sample_draws(10, 4, 0.05);
  CHECK(draws_to_discard(n, 4, 0.05) >= 2);
}

TEST_CASE("margins_meeting: every kept need is met, the largest ones discarded") {
  const std::vector<double> q{1e9};
  const std::vector<DrawNeed> needs{need({1.02}), need({1.30}), need({1.05}), need({1.10})};
  SUBCASE("none discarded: the largest need") {
    const auto m = margins_meeting(needs, q, 10, 0);
    REQUIRE(m);
    CHECK(m->data_factor[0] == doctest::Approx(1.30));
  }
  SUBCASE("one discarded: the outlier goes") {
    const auto m = margins_meeting(needs, q, 10, 1);
    REQUIRE(m);
    CHECK(m->data_factor[0] == doctest::Approx(1.10));
  }
  SUBCASE("two discarded") {
    const auto m = margins_meeting(needs, q, 10, 2);
    REQUIRE(m);
    CHECK(m->data_factor[0] == doctest::Approx(1.05));
  }
  SUBCASE("an unfixable need takes one of the discards") {
    std::vector<DrawNeed> with_flat_battery = needs;
    with_flat_battery.push_back(unfixable(1));
    const auto m = margins_meeting(with_flat_battery, q, 10, 1);
    REQUIRE(m);
    CHECK(m->data_factor[0] == doctest::Approx(1.30));
    with_flat_battery.push_back(unfixable(1));
    CHECK_FALSE(margins_meeting(with_flat_battery, q, 10, 1));
  }
  SUBCASE("no margin falls below none") {
    const auto m = margins_meeting({need({0.9}, -1, 1.2)}, q, 10, 0);
    REQUIRE(m);
    CHECK(m->data_factor[0] == 1.0);
    CHECK(m->airspeed_mps == 0.0);
    CHECK(m->acceleration_scale == 1.0);
  }
}

TEST_CASE("margins_meeting discards the draw whose margin costs most, buoys weighted by their data") {
  // Buoy a holds 90 % of the data: its 8 % excess costs 0.9 x 0.08 = 0.072, buoy b's 48 %
  // costs 0.1 x 0.48 = 0.048. One discard removes the draw that needs a's margin.
  const std::vector<double> q{9e8, 1e8};
  const std::vector<DrawNeed> needs{need({1.10, 1.02}), need({1.02, 1.50}), need({1.02, 1.02})};
  const auto m = margins_meeting(needs, q, 10, 1);
  REQUIRE(m);
  CHECK(m->data_factor[0] == doctest::Approx(1.02));
  CHECK(m->data_factor[1] == doctest::Approx(1.50));
  // The airspeed margin, as a share of V* = 10 m/s, against the acceleration scale.
  const std::vector<DrawNeed> envelope{need({1, 1}, 2.0, 1.0), need({1, 1}, 0.0, 0.7)};
  const auto e = margins_meeting(envelope, q, 10, 1);
  REQUIRE(e);
  CHECK(e->acceleration_scale == doctest::Approx(1.0));  // 0.3 costs more than 2 / 10
  CHECK(e->airspeed_mps == doctest::Approx(2.0));
}

TEST_CASE("with_margins: each buoy's data by its factor, the least airspeed raised, a_max lowered") {
  const Scenario sc = two_buoys();
  Margins m = Margins::none(2);
  const Scenario same = with_margins(sc, m);
  CHECK(same.buoys[0].data_bits == sc.buoys[0].data_bits);
  CHECK(same.params.v_stall == sc.params.v_stall);
  CHECK(same.params.a_max == sc.params.a_max);
  m.data_factor = {1.5, 1.1};
  m.airspeed_mps = 2;
  m.acceleration_scale = 0.8;
  const Scenario s = with_margins(sc, m);
  CHECK(s.buoys[0].data_bits == doctest::Approx(1.35e9));
  CHECK(s.buoys[1].data_bits == doctest::Approx(1.1e8));
  CHECK(s.params.v_stall == doctest::Approx(12));  // V* = |wind| = 10, plus 2
  CHECK(s.params.a_max == doctest::Approx(4));
}

TEST_CASE("need_of: what one flight asks of the next margins") {
  const Scenario sc = two_buoys();
  Margins m = Margins::none(2);
  m.data_factor = {1.1, 1.0};
  m.acceleration_scale = 0.9;
  FlightResult f;
  f.collected_bits = {0.9e9 * 1.05, 0.5e8};  // a: 5 % over; b: half short
  f.energy_J = 1000;
  // Two points: air velocity 12 m/s east in the 10 m/s northerly wind; |a| = 6 m/s^2.
  f.trajectory.q = {Vec2(0, 0), Vec2(1, 0)};
  f.trajectory.v = {Vec2(12, 0), Vec2(12, 0)};
  f.trajectory.t = {0, 1};
  f.trajectory.a = {Vec2(6, 0)};
  const WindField wind = [&](double) { return sc.wind; };
  const DrawNeed n = need_of(f, wind, sc, m);
  CHECK(n.fixable);
  // In proportion, and 0.2 % spare (the plan does not scale exactly with its data).
  CHECK(n.margins.data_factor[0] == doctest::Approx(1.1 / 1.05 * 1.002));  // less than planned
  CHECK(n.margins.data_factor[1] == doctest::Approx(2.0 * 1.002));
  CHECK(n.margins.acceleration_scale == doctest::Approx(0.9 * 5 / 6));
  // Ground velocity (12, 10): the crosswind across it is 120 / |(12, 10)| = 7.68 m/s, so
  // the 12 m/s airspeed had 4.3 m/s of room and needs no margin.
  CHECK(n.margins.airspeed_mps == 0.0);

  SUBCASE("a flat battery no margin can fix") {
    Scenario small = sc;
    small.params.battery_J = 999;
    CHECK_FALSE(need_of(f, wind, small, m).fixable);
  }
  SUBCASE("the wind outran the airspeed: that much more airspeed, and a step") {
    FlightResult stopped = f;
    stopped.completed = false;
    stopped.breaches.push_back({BreachKind::kCannotHoldPath, 1, 1.5, 0, Vec2::Zero()});
    const DrawNeed s = need_of(stopped, wind, sc, m);
    CHECK(s.fixable);
    CHECK(s.margins.airspeed_mps == doctest::Approx(2.0));
    CHECK(s.margins.data_factor == m.data_factor);  // nothing after the stop says more
  }
  SUBCASE("airspeed below stall asks for what was missing") {
    FlightResult slow = f;
    slow.trajectory.v = {Vec2(2, 0), Vec2(2, 0)};
    CHECK(need_of(slow, [](double) { return Vec2::Zero(); }, sc, m).margins.airspeed_mps ==
          doctest::Approx(1.0));
  }
}

TEST_CASE("out_of_sample_seed is never the planning seed") {
  for (std::uint64_t s : {0ULL, 1ULL, 42ULL, ~0ULL}) CHECK(out_of_sample_seed(s) != s);
}

namespace {

// 300 Mbit over 1200 m into a 5 m/s headwind, its forecast off by 1 m/s (1 sigma per axis).
Scenario uncertain_transit(double epsilon) {
  Scenario sc = buoyplan::testing::chain_flight(3e8, -5);
  WindUncertainty u;
  u.std_mps = Vec2(1, 1);
  sc.wind_uncertainty = u;
  sc.solver.risk.samples = 400;
  sc.solver.risk.max_probability = epsilon;
  return sc;
}

}  // namespace

TEST_CASE("solve: a risk-bounded transit meets epsilon on fresh draws, judged against the user's scenario") {
  const Scenario sc = uncertain_transit(0.05);
  Scenario nominal_sc = sc;
  nominal_sc.solver.risk.max_probability.reset();
  const Plan nominal = solve(nominal_sc);
  REQUIRE(nominal.risk);
  REQUIRE(nominal.risk->any.value > 0.3);  // on its limits: short about half the time

  const Plan bounded = solve(sc);
  REQUIRE(bounded.risk);
  CHECK(bounded.status == PlanStatus::kFeasible);
  CHECK(bounded.risk->out_of_sample);
  CHECK(bounded.risk->seed == out_of_sample_seed(sc.solver.risk.seed));
  CHECK(bounded.risk->samples == sc.solver.risk.samples);
  CHECK(bounded.risk->any.value <= 0.05);
  CHECK(bounded.risk->energy_J.mean > nominal.risk->energy_J.mean);
  // Its numbers are the one evaluator's on the user's scenario: the same as a check's.
  const MissionEvaluation check = evaluate_mission(sc, flown_plan(bounded));
  CHECK(bounded.energy_J == doctest::Approx(check.total.energy_J).epsilon(1e-12));
  CHECK(bounded.evaluation.collected_bits[0] == doctest::Approx(check.total.collected_bits[0]));
  CHECK(bounded.evaluation.feasible);
  CHECK(bounded.params.v_stall == sc.params.v_stall);
  CHECK(bounded.params.a_max == sc.params.a_max);
  CHECK(bounded.message.find("margins") != std::string::npos);
  // Fresh draws of the same plan with the planning seed would be in sample: not reported.
  const std::optional<Risk> again = risk_as_flown(sc, flown_plan(bounded), {});
  REQUIRE(again);
  CHECK(again->seed != bounded.risk->seed);
}

TEST_CASE("solve: no plan meets epsilon when a battery too small fails every flight; it says so") {
  Scenario sc = uncertain_transit(0.05);
  sc.params.battery_J = 100;  // far below any flight's energy
  const Plan plan = solve(sc);
  CHECK(plan.status == PlanStatus::kFailed);
  REQUIRE(plan.risk);
  CHECK(plan.risk->battery);
  CHECK(plan.risk->any.value == 1.0);
  CHECK(plan.message.find("solver.risk.max_probability") != std::string::npos);
  CHECK(plan.message.find("fresh draws") != std::string::npos);
}

TEST_CASE("solve: a cancel while the risk-bounded solve flies its draws returns a cancelled plan") {
  const Scenario sc = uncertain_transit(0.05);
  for (const char* phase : {"risk", "margins 1"}) {
    CAPTURE(phase);
    const std::string stop_at = phase;
    const Plan plan = solve(sc, [&](const IterationSummary& it) {
      return it.phase.rfind(stop_at, 0) != 0;
    });
    CHECK(plan.status == PlanStatus::kCancelled);
    CHECK_FALSE(plan.risk);
  }
}
