#include <doctest/doctest.h>

#include <cmath>

#include "solver/evaluate.h"

using namespace buoyplan;

namespace {

// 1200 m due east at 30 m/s in calm air, 0.5 s slots: 80 slots, 81 points.
Trajectory straight_flight() {
  Trajectory t;
  t.slot_s = 0.5;
  for (int n = 0; n <= 80; ++n) {
    t.q.emplace_back(-600 + 15.0 * n, 0);
    t.v.emplace_back(30, 0);
  }
  t.a.assign(80, Vec2::Zero());
  return t;
}

Schedule full_slots(int slots, int buoys) {
  return Schedule{Eigen::MatrixXd::Constant(slots, buoys, 0.5 / buoys)};
}

}  // namespace

TEST_CASE("a straight constant-speed flight has the energy and bits computed by hand") {
  const Parameters p;
  const std::vector<Buoy> buoys = {{"b1", Vec2(0, 0), 1e8}};
  const Trajectory t = straight_flight();
  const Evaluation e = evaluate(buoys, Vec2::Zero(), p, {}, t, full_slots(80, 1));
  // P = A v^3 + C / v for 40 s: 9.26e-4 * 27000 + 2250 / 30 = 25.002 + 75 W.
  CHECK(e.energy_J == doctest::Approx(40 * (9.26e-4 * 27000 + 75)));
  double bits = 0;
  for (int n = 0; n < 80; ++n) {
    const double x = -600 + 15.0 * n;
    bits += 0.5 * 1e6 * std::log2(1 + 1e7 / (100 * 100 + x * x));
  }
  CHECK(e.collected_bits[0] == doctest::Approx(bits));
  CHECK(e.duration_s == doctest::Approx(40));
  CHECK(e.lower_bound_J == doctest::Approx(40 * min_level_flight_power(p, 3, 100)));
  CHECK(e.lower_bound_J <= e.energy_J);
  CHECK(e.feasible);
}

TEST_CASE("a crafted infeasible trajectory shows each violation") {
  const Parameters p;
  const Vec2 wind(2, 0);
  const std::vector<Buoy> buoys = {{"b1", Vec2(0, 0), 1e12}, {"b2", Vec2(50, 0), 0}};
  Trajectory t = straight_flight();
  for (Vec2& v : t.v) v = Vec2(28, 0);   // ground speed 30 with the 2 m/s wind
  t.q[10].y() += 0.7;                    // breaks two position-dynamics rows by 0.7 m
  t.v[20] = Vec2(1, 0);                  // below V* = 3: by 2 m/s (and breaks v-dynamics)
  t.v[30] = Vec2(104, 0);                // above v_max by 4 m/s
  t.a[40] = Vec2(0, 6);                  // above a_max by 1 m/s^2
  Schedule s = full_slots(80, 2);
  s.tau(50, 0) = 0.6;                    // TDMA sum 0.6 + 0.25 = 0.85 > 0.5 by 0.35 s
  s.tau(60, 1) = -0.1;
  Boundary b;
  b.start = Vec2(-600, 0);
  b.end = Vec2(600, 5);                  // misses the end by 5 m
  b.end_velocity = Vec2(28, 1);          // misses by 1 m/s
  const Evaluation e = evaluate(buoys, wind, p, b, t, s);
  const Violations& v = e.violations;
  CHECK(v.position_dynamics_m >= 0.7 - 1e-9);
  CHECK(v.velocity_dynamics_mps >= 76);  // 104 - 28 at slot 30 dominates
  CHECK(v.min_airspeed_mps == doctest::Approx(2));
  CHECK(v.max_airspeed_mps == doctest::Approx(4));
  CHECK(v.max_acceleration_mps2 == doctest::Approx(1));
  CHECK(v.tdma_s == doctest::Approx(0.35));
  CHECK(v.negative_tau_s == doctest::Approx(0.1));
  CHECK(v.throughput_bits == doctest::Approx(1e12 - e.collected_bits[0]));
  CHECK(v.throughput_relative == doctest::Approx(1 - e.collected_bits[0] / 1e12));
  CHECK(v.boundary_m == doctest::Approx(5));
  CHECK(v.boundary_mps == doctest::Approx(1));
  CHECK_FALSE(e.feasible);
}

TEST_CASE("a closed lap is checked for closure") {
  Trajectory t = straight_flight();
  Boundary closed;
  closed.closed = true;
  const Evaluation e = evaluate({{"b", Vec2(0, 0), 0}}, Vec2::Zero(), Parameters{}, closed, t, full_slots(80, 1));
  CHECK(e.violations.boundary_m == doctest::Approx(1200));
}

TEST_CASE("shapes that do not fit are refused, not read out of bounds") {
  Trajectory t = straight_flight();
  t.v.pop_back();
  CHECK_THROWS_AS(evaluate({}, Vec2::Zero(), Parameters{}, {}, t, full_slots(80, 0)), std::invalid_argument);
  CHECK(check_shapes(straight_flight(), full_slots(79, 1), 1).find("schedule") != std::string::npos);
}
