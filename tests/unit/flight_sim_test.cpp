// The flown simulator (issue 24): in the planned wind it reproduces the one evaluator's
// figures for a plan's own track; in another wind it flies the same path differently.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "solver/flight_sim.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::chain_flight;
using buoyplan::testing::kNoWallClockLimit_s;

namespace {

FlownPlan flown(const Plan& p) {
  FlownPlan f{p.trajectory, p.schedule, p.cyclical ? p.cyclical->laps : 1, std::nullopt, {}};
  if (p.cyclical && p.cyclical->entry)
    f.entry = p.cyclical->entry->trajectory, f.entry_schedule = p.cyclical->entry->schedule;
  return f;
}

// 300 Mbit over 1200 m into a 5 m/s headwind: the chain of test_scenarios.h.
const Scenario& transit() {
  static const Scenario s = chain_flight(3e8, -5);
  return s;
}

// Five laps of an 8-shape around one buoy in a 10 m/s wind from the south, entered from
// (-800, -300): an entry part, then a lap flown five times.
const Scenario& cyclical() {
  static const Scenario s = [] {
    Scenario c;
    c.mission = CyclicalMission{5, Pattern::kEight, std::nullopt, Vec2(-800, -300)};
    c.buoys = {{"b1", Vec2(0, 0), 1.5e9}};
    c.wind = Vec2(0, 10);
    c.solver.time_limit_s = kNoWallClockLimit_s;
    return c;
  }();
  return s;
}

// A loiter at a far buoy between two transits that collect from a near one: legs of
// different slots in one trajectory.
const Scenario& tour() {
  static const Scenario s = [] {
    Scenario t;
    t.mission = TourMission{Vec2(0, 0), Vec2(3000, 0)};
    t.buoys = {{"far", Vec2(2000, 1000), 1.5e9}, {"near", Vec2(800, 100), 1e8}};
    t.wind = Vec2(-5, 0);
    t.solver.time_limit_s = kNoWallClockLimit_s;
    return t;
  }();
  return s;
}

const Plan& solved(const Scenario& s) {
  static std::vector<std::pair<const Scenario*, Plan>> plans;
  for (const auto& [scenario, plan] : plans)
    if (scenario == &s) return plan;
  return plans.emplace_back(&s, solve(s)).second;
}

void check_reproduces_evaluation(const Scenario& s) {
  const Plan& p = solved(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  const FlownPlan plan = flown(p);
  const Evaluation planned = evaluate_mission(s, plan).total;
  const FlightResult flight =
      fly(track_path(plan, s.wind), s.buoys, constant_wind(s.wind), s.params);
  // The issue asks for 0.1 %; the track's curves and airspeeds are the plan's own, so it is
  // flown exactly (1e-12 measured) and a far smaller slip would show.
  const double close = 1e-6;
  CHECK(flight.completed);
  CHECK(flight.energy_J == doctest::Approx(planned.energy_J).epsilon(close));
  CHECK(flight.duration_s == doctest::Approx(planned.duration_s).epsilon(close));
  REQUIRE(flight.trajectory.num_slots() == static_cast<int>(flight.trajectory.t.size()) - 1);
  for (std::size_t k = 0; k < s.buoys.size(); ++k) {
    CAPTURE(s.buoys[k].id);
    CHECK(flight.collected_bits[k] == doctest::Approx(planned.collected_bits[k]).epsilon(close));
  }
  CHECK(flight.breaches.empty());
}

}  // namespace

TEST_CASE("flying a transit's own track in the planned wind reproduces its energy and bits") {
  check_reproduces_evaluation(transit());
}

TEST_CASE("flying a cyclical plan's entry and laps in the planned wind reproduces its figures") {
  check_reproduces_evaluation(cyclical());
}

TEST_CASE("flying a tour's legs, each on its own slots, reproduces its energy and bits") {
  check_reproduces_evaluation(tour());
}

TEST_CASE("a stronger headwind than planned slows the same path and costs more energy") {
  const Scenario& s = transit();
  const FlyablePath path = track_path(flown(solved(s)), s.wind);
  const FlightResult planned = fly(path, s.buoys, constant_wind(s.wind), s.params);
  const FlightResult stronger =
      fly(path, s.buoys, constant_wind(s.wind + Vec2(-3, 0)), s.params);
  REQUIRE(stronger.completed);
  // The same 1200 m at a lower ground speed take longer, at the same commanded airspeeds.
  CHECK(stronger.duration_s > planned.duration_s * 1.05);
  CHECK(stronger.energy_J > planned.energy_J * 1.05);
  // It ends where the path ends.
  CHECK((stronger.trajectory.q.back() - planned.trajectory.q.back()).norm() < 1e-6);
}

TEST_CASE("a crosswind beyond the commanded airspeed cannot hold the path, and says so") {
  const Scenario& s = transit();
  const FlyablePath path = track_path(flown(solved(s)), s.wind);
  const FlightResult flight = fly(path, s.buoys, constant_wind(Vec2(0, 60)), s.params);
  CHECK_FALSE(flight.completed);
  REQUIRE(flight.breaches.size() == 1);
  CHECK(flight.breaches[0].kind == BreachKind::kCannotHoldPath);
  CHECK(flight.breaches[0].worst_excess > 0);
}

// 1200 m due east at 30 m/s airspeed in a 5 m/s wind from the south: the aircraft crabs into
// it, flying east at sqrt(30^2 - 5^2) m/s over the ground, with one buoy served all the time.
TEST_CASE("a straight waypoint leg in a crosswind: ground speed, energy and bits by hand") {
  const Parameters p;
  const double airspeed = 30, crosswind = 5, step = 0.5;
  const std::vector<Buoy> buoys = {{"b1", Vec2(450, 40), 1e8}};
  FlyablePath path;
  path.lap.points = {Vec2(-600, 0), Vec2(600, 0)};
  path.lap.segments = {PathSegment::straight(airspeed, {1.0}, step)};
  const FlightResult f = fly(path, buoys, constant_wind(Vec2(0, crosswind)), p);

  const double ground = std::sqrt(airspeed * airspeed - crosswind * crosswind);
  const double duration = 1200 / ground;
  CHECK(f.completed);
  CHECK(f.duration_s == doctest::Approx(duration));
  CHECK(f.trajectory.v.front().x() == doctest::Approx(ground));
  CHECK(f.trajectory.v.front().y() == doctest::Approx(-crosswind));
  // No acceleration: P = A v^3 + C / v throughout.
  CHECK(f.energy_J == doctest::Approx(duration * (9.26e-4 * 27000 + 2250 / airspeed)));
  double bits = 0;
  for (double t = 0; t < duration; t += step) {
    const double dx = -600 + ground * t - 450;
    bits += std::min(step, duration - t) * 1e6 * std::log2(1 + 1e7 / (1e4 + dx * dx + 40 * 40));
  }
  CHECK(f.collected_bits[0] == doctest::Approx(bits));
  CHECK(f.breaches.empty());
}

// A waypoint mission's corner is a kink in the path: the step across it turns the airspeed
// vector through 90 degrees at once, far beyond a_max (step 3 of issue 24 flies corners as
// arcs). The same two legs in line do not.
TEST_CASE("a square corner between two waypoint legs breaches a_max at the corner") {
  const Parameters p;
  FlyablePath path;
  path.lap.segments = {PathSegment::straight(20, {}, 0.5), PathSegment::straight(20, {}, 0.5)};
  path.lap.points = {Vec2(0, 0), Vec2(500, 0), Vec2(1000, 0)};
  CHECK(fly(path, {}, constant_wind(Vec2::Zero()), p).breaches.empty());

  path.lap.points = {Vec2(0, 0), Vec2(500, 0), Vec2(500, 500)};
  const FlightResult f = fly(path, {}, constant_wind(Vec2::Zero()), p);
  REQUIRE(f.breaches.size() == 1);
  CHECK(f.breaches[0].kind == BreachKind::kAboveMaxAcceleration);
  CHECK(f.breaches[0].steps == 1);
  CHECK((f.breaches[0].position - Vec2(500, 0)).norm() < 20 * 0.5);
  CHECK(f.breaches[0].worst_excess > 20 * std::sqrt(2.0) / 0.5 - p.a_max - 1e-9);
}

TEST_CASE("a path with a point repeated flies through it; one with a clock of 0 s is refused") {
  const Parameters p;
  FlyablePath path;
  path.lap.points = {Vec2(0, 0), Vec2(300, 0), Vec2(300, 0), Vec2(600, 0)};
  path.lap.segments.assign(3, PathSegment::straight(20, {}, 0.5));
  const FlightResult f = fly(path, {}, constant_wind(Vec2::Zero()), p);
  CHECK(f.completed);
  CHECK(f.duration_s == doctest::Approx(30));
  CHECK(f.breaches.empty());

  path.lap.segments[1].step_s = 0;
  CHECK_THROWS_AS(fly(path, {}, constant_wind(Vec2::Zero()), p), std::invalid_argument);
  path.lap.segments.pop_back();
  CHECK_THROWS_AS(fly(path, {}, constant_wind(Vec2::Zero()), p), std::invalid_argument);
}
