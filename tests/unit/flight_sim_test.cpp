// The flown simulator (issue 24): in the planned wind it reproduces the one evaluator's
// figures for a plan's own track; in another wind it flies the same path differently.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solver/flight_sim.h"
#include "solver/solve.h"
#include "flight_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::cyclical;
using buoyplan::testing::flown;
using buoyplan::testing::solved;
using buoyplan::testing::tour;
using buoyplan::testing::transit;

namespace {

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

namespace {

double largest_acceleration(const FlightResult& f) {
  double largest = 0;
  for (const Vec2& a : f.trajectory.a) largest = std::max(largest, a.norm());
  return largest;
}

}  // namespace

// A waypoint mission's corner is a kink in the path: flown through, the step across it would
// turn the airspeed vector through 90 degrees at once. The autopilot turns on an arc tangent
// to both legs, the widest they leave room for (half of each, here): the acceleration stays
// within a_max, and the corner is cut. Two legs in line have no arc.
TEST_CASE("a square corner between two waypoint legs is flown as an arc within a_max") {
  const Parameters p;
  FlyablePath path;
  path.lap.segments = {PathSegment::straight(20, {}, 0.5), PathSegment::straight(20, {}, 0.5)};
  path.lap.points = {Vec2(0, 0), Vec2(500, 0), Vec2(1000, 0)};
  const FlightResult in_line = fly(path, {}, constant_wind(Vec2::Zero()), p);
  CHECK(in_line.breaches.empty());
  CHECK(in_line.duration_s == doctest::Approx(50));

  path.lap.points = {Vec2(0, 0), Vec2(500, 0), Vec2(500, 500)};
  const FlightResult f = fly(path, {}, constant_wind(Vec2::Zero()), p);
  CHECK(f.breaches.empty());
  const double radius = 250;  // a quarter circle from (250, 0) to (500, 250)
  CHECK(largest_acceleration(f) == doctest::Approx(20 * 20 / radius).epsilon(0.01));
  CHECK(f.duration_s == doctest::Approx((1000 - (2 - M_PI / 2) * radius) / 20).epsilon(1e-4));
  double closest_to_corner = 1e9;
  for (const Vec2& q : f.trajectory.q)
    closest_to_corner = std::min(closest_to_corner, (q - Vec2(500, 0)).norm());
  CHECK(closest_to_corner == doctest::Approx((std::sqrt(2.0) - 1) * radius).epsilon(0.01));
}

// Waypoints 10 m apart leave no room for the arc the speed needs: the turn is as tight as
// halfway along each leg allows, and the breach says where.
// A waypoint leg that runs into a curved piece of a plan's own track meets no corner of two
// straight runs: no arc is flown there, and the flight ends where the path does.
TEST_CASE("a straight waypoint leg joined to a curved track piece is flown as it is, no arc") {
  const Parameters p;
  FlyablePath path;
  PathSegment curve;
  curve.control = Vec2(500, 0);
  curve.air_start = curve.air_end = Vec2(20, 0);
  curve.step_s = 0.5;
  path.lap.segments = {PathSegment::straight(20, {}, 0.5), curve};
  path.lap.points = {Vec2(0, 0), Vec2(400, 0), Vec2(600, 0)};
  const FlightResult f = fly(path, {}, constant_wind(Vec2::Zero()), p);
  CHECK(f.completed);
  CHECK(f.breaches.empty());
  REQUIRE_FALSE(f.trajectory.q.empty());
  CHECK((f.trajectory.q.back() - Vec2(600, 0)).norm() < 1e-6);
  CHECK(f.duration_s == doctest::Approx(600 / 20.0).epsilon(1e-6));
  for (const Vec2& q : f.trajectory.q) CHECK(std::isfinite(q.x()));
}

TEST_CASE("a corner between waypoints too close for a turn at a_max breaches it there") {
  const Parameters p;
  FlyablePath path;
  path.lap.segments = {PathSegment::straight(20, {}, 0.5), PathSegment::straight(20, {}, 0.5)};
  path.lap.points = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10)};
  const FlightResult f = fly(path, {}, constant_wind(Vec2::Zero()), p);
  REQUIRE(f.breaches.size() == 1);
  CHECK(f.breaches[0].kind == BreachKind::kAboveMaxAcceleration);
  CHECK((f.breaches[0].position - Vec2(10, 0)).norm() <= 20 * 0.5 + 1e-9);  // a step from it
  CHECK(f.breaches[0].worst_excess > p.a_max);
}

// A DO_CHANGE_SPEED from 20 to 25 m/s at a waypoint: the autopilot accelerates at its rate,
// 1 m/s^2, for 5 s, not in one step.
TEST_CASE("a new commanded airspeed is reached at the autopilot's rate, not in a step") {
  const Parameters p;
  FlyablePath path;
  path.lap.segments = {PathSegment::straight(20, {}, 0.5), PathSegment::straight(25, {}, 0.5)};
  path.lap.points = {Vec2(0, 0), Vec2(400, 0), Vec2(1000, 0)};
  const FlightResult f = fly(path, {}, constant_wind(Vec2::Zero()), p);
  CHECK(f.breaches.empty());
  CHECK(largest_acceleration(f) == doctest::Approx(1.0));
  // 20 s to the waypoint; 5 s of ramp over 112.5 m; the rest at 25 m/s.
  CHECK(f.duration_s == doctest::Approx(20 + 5 + (600 - 112.5) / 25).epsilon(1e-6));
  CHECK(f.trajectory.v.back().norm() == doctest::Approx(25));
}

// A 5 m/s tailwind gust arrives at t = 10 s on a straight leg at 20 m/s. The autopilot senses
// it through its lag (5 s, TECS_TIME_CONST's default): the airspeed drops by most of the gust
// at once and comes back as the aircraft speeds up over the ground, at about 5 / 5 m/s^2 at
// first. With no lag the ground speed would jump: 5 m/s in one 0.5 s step, 10 m/s^2.
TEST_CASE("a gust moves the airspeed at once and the aircraft only through the autopilot's lag") {
  const Parameters p;
  FlyablePath path;
  path.lap.segments = {PathSegment::straight(20, {}, 0.5)};
  path.lap.points = {Vec2(0, 0), Vec2(2000, 0)};
  const WindField gust = [](double t) { return t < 10 ? Vec2::Zero() : Vec2(5, 0); };
  const FlightResult lagged = fly(path, {}, gust, p);
  // The first step after the gust senses 1 - exp(-0.5 / tau) of it.
  const double sensed = 5 * -std::expm1(-0.5 / FlightOptions{}.gust_response_s);
  CHECK(largest_acceleration(lagged) == doctest::Approx(sensed / 0.5).epsilon(1e-9));
  double slowest = 1e9;
  for (const Vec2& v : lagged.trajectory.v) slowest = std::min(slowest, v.norm());
  CHECK(slowest == doctest::Approx(20 - 5 + sensed).epsilon(1e-9));
  CHECK(lagged.trajectory.v.back().norm() == doctest::Approx(20).epsilon(1e-3));
  REQUIRE(lagged.wind.size() == lagged.trajectory.q.size());
  CHECK(lagged.wind.back() == Vec2(5, 0));

  FlightOptions instant;
  instant.gust_response_s = 0;
  const FlightResult held = fly(path, {}, gust, p, {}, instant);
  CHECK(largest_acceleration(held) == doctest::Approx(10).epsilon(1e-9));
  for (const Vec2& v : held.trajectory.v) CHECK(v.norm() == doctest::Approx(20));
}

// A headwind a hair below the airspeed: the aircraft crawls over the ground, and the flight
// stops at the step cap instead of running for ever.
TEST_CASE("a ground speed crawling toward 0 ends the flight at the step cap, not held") {
  const Parameters p;
  FlyablePath path;
  path.lap.segments = {PathSegment::straight(20, {}, 0.5)};
  path.lap.points = {Vec2(0, 0), Vec2(1000, 0)};
  FlightOptions options;
  options.max_steps = 1000;
  const FlightResult f = fly(path, {}, constant_wind(Vec2(-20 + 1e-6, 0)), p, {}, options);
  CHECK_FALSE(f.completed);
  REQUIRE(f.breaches.size() == 1);
  CHECK(f.breaches[0].kind == BreachKind::kCannotHoldPath);
  CHECK(f.trajectory.t.size() == 1001);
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
