// The online replan (issue 25): the rest of a cyclical mission from the aircraft's state and
// the measured wind, the plan's lap re-timed, every figure by the one evaluator.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "flight_scenarios.h"
#include "solver/replan.h"
#include "solver/validation.h"

using namespace buoyplan;
using buoyplan::testing::cyclical;
using buoyplan::testing::flown;
using buoyplan::testing::solved;

namespace {

Deadline far_deadline() { return std::chrono::steady_clock::now() + std::chrono::seconds(30); }

// The bits the lap's slots 0..n-1 collect, per buoy.
std::vector<double> bits_before(const Scenario& sc, const Plan& p, int n) {
  std::vector<double> bits(sc.buoys.size(), 0.0);
  for (int m = 0; m < n; ++m)
    for (std::size_t k = 0; k < sc.buoys.size(); ++k)
      bits[k] += p.schedule.tau(m, k) * rate(sc.params, p.trajectory.q[m], sc.buoys[k].position);
  return bits;
}

// The aircraft exactly on the plan: at the lap's point n in lap `lap`, having collected what
// the plan collects by then.
ReplanRequest on_plan(const Scenario& sc, const Plan& p, int lap, int n) {
  ReplanRequest r;
  r.state.position = p.trajectory.q[n];
  r.state.velocity = p.trajectory.v[n] + sc.wind;
  r.state.lap = lap;
  const Evaluation& entry = p.cyclical->entry->evaluation;
  const Evaluation& one_lap = p.evaluation;
  r.state.time_s = entry.duration_s + (lap - 1) * one_lap.duration_s + n * p.trajectory.slot_s;
  const std::vector<double> partial = bits_before(sc, p, n);
  for (std::size_t k = 0; k < sc.buoys.size(); ++k)
    r.state.collected_bits.push_back(entry.collected_bits[k] +
                                     (lap - 1) * one_lap.collected_bits[k] + partial[k]);
  r.wind = sc.wind;
  return r;
}

// The energy the plan still spends from its lap's point n in lap `lap` to its end.
double planned_rest_J(const Scenario& sc, const Plan& p, int lap, int n) {
  double rest = (p.cyclical->laps - lap) * p.evaluation.energy_J;
  for (int m = n; m < p.trajectory.num_slots(); ++m)
    rest += power(sc.params, p.trajectory.v[m], p.trajectory.a[m], p.trajectory.slot_s) *
            p.trajectory.slot_s;
  return rest;
}

void check_collects_what_is_owed(const Replan& r, const ReplanRequest& req, const Scenario& sc) {
  const Evaluation& total = r.plan.cyclical ? r.plan.cyclical->mission : r.plan.evaluation;
  for (std::size_t k = 0; k < sc.buoys.size(); ++k)
    CHECK(req.state.collected_bits[k] + total.collected_bits[k] >=
          sc.buoys[k].data_bits * (1 - 1e-4));
}

}  // namespace

TEST_CASE("replan: on the plan in the planned wind, the rest costs no more than the plan's rest") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  REQUIRE(p.cyclical);
  REQUIRE(p.cyclical->entry);
  const int n = p.trajectory.num_slots() / 3;
  const ReplanRequest req = on_plan(sc, p, 2, n);
  const Replan r = replan(sc, flown(p), req, far_deadline());
  CHECK(r.plan.status == PlanStatus::kFeasible);
  CHECK(r.plan.cyclical->mission.feasible);
  CHECK(r.plan.energy_J <= planned_rest_J(sc, p, 2, n) * (1 + 1e-9));
  CHECK(r.plan.energy_J >= 0.5 * planned_rest_J(sc, p, 2, n));
  check_collects_what_is_owed(r, req, sc);
  // The rest begins at the aircraft, with its ground velocity.
  const Trajectory& entry = r.plan.cyclical->entry->trajectory;
  CHECK((entry.q.front() - req.state.position).norm() < 1e-9);
  CHECK((entry.v.front() + req.wind - req.state.velocity).norm() < 1e-9);
}

TEST_CASE("replan: a stronger measured wind re-times the lap, exactly by (P)'s dynamics") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  ReplanRequest req = on_plan(sc, p, 2, p.trajectory.num_slots() / 2);
  req.wind = sc.wind + Vec2(1.5, 1.5);
  const Replan r = replan(sc, flown(p), req, far_deadline());
  REQUIRE(r.plan.status == PlanStatus::kFeasible);
  CHECK(r.time_scale != doctest::Approx(1.0).epsilon(1e-3));
  CHECK((r.rest.wind - req.wind).norm() == 0);
  const Violations& v = r.plan.cyclical->mission.violations;
  CHECK(v.position_dynamics_m < 1e-6);
  CHECK(v.velocity_dynamics_mps < 1e-6);
  CHECK(v.max_acceleration_mps2 == 0);
  CHECK(v.min_airspeed_mps == 0);
  check_collects_what_is_owed(r, req, sc);
  // The rest owes what the buoys have not sent.
  for (std::size_t k = 0; k < sc.buoys.size(); ++k)
    CHECK(r.rest.buoys[k].data_bits ==
          doctest::Approx(sc.buoys[k].data_bits - req.state.collected_bits[k]));
}

TEST_CASE("replan: more data owed than planned makes the rest longer and dearer; less, cheaper") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  const ReplanRequest req = on_plan(sc, p, 2, 5);
  ReplanRequest shorter = req, ahead = req;
  shorter.state.collected_bits[0] -= 1.5 * p.evaluation.collected_bits[0];
  ahead.state.collected_bits[0] += 1.5 * p.evaluation.collected_bits[0];
  const Replan as_planned = replan(sc, flown(p), req, far_deadline());
  const Replan more = replan(sc, flown(p), shorter, far_deadline());
  const Replan fewer = replan(sc, flown(p), ahead, far_deadline());
  const double planned_s = as_planned.plan.cyclical->mission.duration_s;
  CHECK(more.plan.cyclical->mission.duration_s > planned_s + 0.5 * p.evaluation.duration_s);
  CHECK(fewer.laps_left < as_planned.laps_left);
  CHECK(more.plan.energy_J > as_planned.plan.energy_J);
  CHECK(fewer.plan.energy_J < as_planned.plan.energy_J);
  check_collects_what_is_owed(more, shorter, sc);
  check_collects_what_is_owed(fewer, ahead, sc);
}

TEST_CASE("replan: with every buoy's data in, the mission ends") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  ReplanRequest req = on_plan(sc, p, 3, 4);
  for (std::size_t k = 0; k < sc.buoys.size(); ++k) req.state.collected_bits[k] = sc.buoys[k].data_bits;
  const Replan r = replan(sc, flown(p), req, far_deadline());
  CHECK(r.plan.status == PlanStatus::kOptimal);
  CHECK(r.plan.trajectory.q.empty());
  CHECK(r.plan.energy_J == 0);
  CHECK(r.laps_left == 0);
}

TEST_CASE("replan: the last part of the last lap is one flight, judged as a transit") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  // Half of what the rest of this lap collects is still owed.
  const int n = p.trajectory.num_slots() / 2;
  ReplanRequest req = on_plan(sc, p, p.cyclical->laps, n);
  const double to_come = p.evaluation.collected_bits[0] - bits_before(sc, p, n)[0];
  req.state.collected_bits[0] = sc.buoys[0].data_bits - 0.5 * to_come;
  const Replan r = replan(sc, flown(p), req, far_deadline());
  CHECK(r.laps_left == 0);
  CHECK(std::holds_alternative<TransitMission>(r.rest.mission));
  CHECK(!r.plan.cyclical);
  CHECK(r.plan.evaluation.feasible);
  CHECK(r.plan.energy_J <= planned_rest_J(sc, p, p.cyclical->laps, n) * (1 + 1e-9));
}

TEST_CASE("replan: an aircraft far from the lap gets a failed plan that says how far") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  ReplanRequest req = on_plan(sc, p, 2, 5);
  req.state.position += Vec2(0, 1000);
  const Replan r = replan(sc, flown(p), req, far_deadline());
  CHECK(r.plan.status == PlanStatus::kFailed);
  CHECK(r.plan.message.find(" m from the plan's lap") != std::string::npos);
}

TEST_CASE("replan: bad requests name their field") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  ReplanRequest req = on_plan(sc, p, 2, 5);
  auto fields_of = [&](const ReplanRequest& r) {
    std::string all;
    for (const BadField& b : replan_problems(sc, r)) all += describe({b}) + "\n";
    return all;
  };
  CHECK(fields_of(req).empty());
  ReplanRequest bad = req;
  bad.state.collected_bits.push_back(1);
  CHECK(fields_of(bad).find("state.collected_bits") != std::string::npos);
  bad = req;
  bad.state.collected_bits[0] = -1;
  CHECK(fields_of(bad).find("state.collected_bits.0") != std::string::npos);
  bad = req;
  bad.wind = Vec2(sc.params.v_max, 0);
  CHECK(fields_of(bad).find("wind") != std::string::npos);
  bad = req;
  bad.state.time_s = std::nan("");
  CHECK(fields_of(bad).find("state.time_s") != std::string::npos);
  Scenario transit = sc;
  transit.mission = TransitMission{};
  CHECK_THROWS_AS(replan(transit, flown(p), req, far_deadline()), InvalidScenario);
}

TEST_CASE("replan: at an 8-shape's crossing, the aircraft's heading says which pass it is on") {
  const Scenario& sc = cyclical();
  const Plan& p = solved(sc);
  const Trajectory& lap = p.trajectory;
  // Two points of the lap less than a slot's flight apart, a quarter lap or more apart in time.
  const int N = lap.num_slots();
  int first = -1, second = -1;
  for (int a = 0; a < N && first < 0; ++a)
    for (int b = a + N / 4; b < N - N / 4 + a && b < N; ++b)
      if ((lap.q[a] - lap.q[b]).norm() < 0.5 * (lap.v[a] + sc.wind).norm() * lap.slot_s)
        first = a, second = b;
  REQUIRE(first >= 0);
  for (int n : {first, second}) {
    // Midway between the two passes: only the heading tells them apart.
    ReplanRequest req = on_plan(sc, p, 2, n);
    req.state.position = (lap.q[first] + lap.q[second]) / 2;
    const Replan r = replan(sc, flown(p), req, far_deadline());
    REQUIRE(r.plan.cyclical);
    // The rest of this lap lasts what the plan has left of it from n, re-timed.
    CHECK(r.plan.cyclical->entry->trajectory.duration_s() ==
          doctest::Approx((N - n) * lap.slot_s * r.time_scale).epsilon(0.03));
  }
}

TEST_CASE("replan: the rest's risk takes the draws its deadline leaves time for") {
  Scenario sc = cyclical();
  const Plan& p = solved(cyclical());
  WindUncertainty u;
  u.std_mps = Vec2(1, 1);
  sc.wind_uncertainty = u;
  const ReplanRequest req = on_plan(sc, p, 2, 5);
  const Replan unhurried = replan(sc, flown(p), req, far_deadline());
  REQUIRE(unhurried.plan.risk);
  CHECK(unhurried.plan.risk->samples == 200);
  CHECK(unhurried.plan.risk->out_of_sample);
  CHECK(!unhurried.deadline_reached);
  const Replan late = replan(sc, flown(p), req, std::chrono::steady_clock::now());
  CHECK(!late.plan.risk);
  CHECK(late.deadline_reached);
  CHECK(late.plan.energy_J == unhurried.plan.energy_J);  // the plan itself never waits
}

TEST_CASE("replan: an uncertain wind is kept in reserve, slowing the lap so its turns have room") {
  Scenario sc = cyclical();
  const Plan& p = solved(cyclical());
  ReplanRequest req = on_plan(sc, p, 2, 5);
  req.most_risk_samples = 0;
  const Replan exact = replan(sc, flown(p), req, far_deadline());
  WindUncertainty u;
  u.gust_std_mps = 0.4;
  req.wind_uncertainty = u;
  const Replan reserved = replan(sc, flown(p), req, far_deadline());
  CHECK(exact.wind_reserve_mps == 0);
  CHECK(reserved.wind_reserve_mps == doctest::Approx(2.5 * 0.4));
  CHECK(reserved.plan.status == PlanStatus::kFeasible);
  // The plan sits on a_max in its turns: room for a gust there means a slower lap.
  CHECK(reserved.time_scale > exact.time_scale);
  double largest = 0;
  for (const Vec2& a : reserved.plan.trajectory.a) largest = std::max(largest, a.norm());
  CHECK(largest < sc.params.a_max * 0.95);
}
