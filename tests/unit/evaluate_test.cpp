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

// The buoy sits off the middle of the line on purpose: over a line symmetric about the buoy,
// rates taken at q[n + 1] instead of q[n] sum to the same total.
TEST_CASE("a straight constant-speed flight has the energy and bits computed by hand") {
  const Parameters p;
  const std::vector<Buoy> buoys = {{"b1", Vec2(450, 40), 1e8}};
  const Trajectory t = straight_flight();
  const Evaluation e = evaluate(buoys, Vec2::Zero(), p, {}, t, full_slots(80, 1));
  // P = A v^3 + C / v for 40 s: 9.26e-4 * 27000 + 2250 / 30 = 25.002 + 75 W.
  CHECK(e.energy_J == doctest::Approx(40 * (9.26e-4 * 27000 + 75)));
  double bits = 0;
  for (int n = 0; n < 80; ++n) {
    const double dx = -600 + 15.0 * n - 450;
    bits += 0.5 * 1e6 * std::log2(1 + 1e7 / (100 * 100 + dx * dx + 40 * 40));
  }
  CHECK(e.collected_bits[0] == doctest::Approx(bits));
  CHECK(e.duration_s == doctest::Approx(40));
  CHECK(e.lower_bound_J == doctest::Approx(40 * min_level_flight_power(p, 3, 100)));
  CHECK(e.lower_bound_J <= e.energy_J);
  CHECK(e.feasible);
}

// From 20 to 30 m/s in 20 s at a = 0.5 m/s^2 along x, calm air: the speed, the power, the
// place and so the rate differ from every slot to the next, so a term taken at point n + 1
// instead of n changes the total. P = A s^3 + C / s + m (a s + T a^2 / 2), since a is along v.
TEST_CASE("an accelerating flight past an off-line buoy: energy, bits and bound by hand") {
  const Parameters p;
  const double T = 0.5, accel = 0.5;
  const int slots = 40;
  Trajectory t;
  t.slot_s = T;
  for (int n = 0; n <= slots; ++n) {
    const double time = n * T;
    t.q.emplace_back(-300 + 20 * time + 0.5 * accel * time * time, 0);
    t.v.emplace_back(20 + accel * time, 0);
  }
  t.a.assign(slots, Vec2(accel, 0));
  const std::vector<Buoy> buoys = {{"b1", Vec2(200, 30), 1e8}};
  const Evaluation e = evaluate(buoys, Vec2::Zero(), p, {}, t, full_slots(slots, 1));

  double energy = 0, bits = 0;
  for (int n = 0; n < slots; ++n) {
    const double s = 20 + accel * n * T, x = t.q[n].x();
    energy += T * (9.26e-4 * s * s * s + 2250 / s + 10 * (accel * s + 0.5 * T * accel * accel));
    bits += T * 1e6 * std::log2(1 + 1e7 / (100 * 100 + (x - 200) * (x - 200) + 30 * 30));
  }
  CHECK(e.energy_J == doctest::Approx(energy));
  CHECK(e.collected_bits[0] == doctest::Approx(bits));
  CHECK(e.violations.position_dynamics_m == doctest::Approx(0).scale(1));
  CHECK(e.violations.velocity_dynamics_mps == doctest::Approx(0).scale(1));

  // lower_bound_J = P_min * duration + m (v_end^2 - v_start^2) / 2, P_min at (C / 3A)^(1/4).
  const double v_best = std::pow(2250 / (3 * 9.26e-4), 0.25);
  const double p_min = 9.26e-4 * v_best * v_best * v_best + 2250 / v_best;
  CHECK(e.lower_bound_J == doctest::Approx(p_min * 20 + 0.5 * 10 * (30 * 30 - 20 * 20)));
  CHECK(e.lower_bound_J <= e.energy_J);
}

// Hard braking: the kinetic term outweighs the rest, and the signed power is negative.
// Slot 0: v = (30, 0), a = (-5, 0): 25.002 + 75 + 10 (-150 + 6.25) = -1337.498 W.
TEST_CASE("a braking slot's power is reported as |P| and counted in the energy") {
  const Parameters p;
  Trajectory t;
  t.slot_s = 0.5;
  t.q = {Vec2(0, 0), Vec2(14.375, 0), Vec2(28.125, 0)};
  t.v = {Vec2(30, 0), Vec2(27.5, 0), Vec2(27.5, 0)};
  t.a = {Vec2(-5, 0), Vec2(0, 0)};
  const Evaluation e = evaluate({}, Vec2::Zero(), p, {}, t, full_slots(2, 0));
  const double cruise = 9.26e-4 * 27.5 * 27.5 * 27.5 + 2250 / 27.5;
  REQUIRE(e.power_W.size() == 2);
  CHECK(e.power_W[0] == doctest::Approx(1337.498));
  CHECK(e.power_W[1] == doctest::Approx(cruise));
  CHECK(e.energy_J == doctest::Approx(0.5 * (1337.498 + cruise)));
  CHECK(e.violations.position_dynamics_m == doctest::Approx(0).scale(1));
}

// The loop over slots stops one point short; the airspeed check must not.
TEST_CASE("the airspeed limits are checked at the last point too") {
  Trajectory fast = straight_flight();
  fast.v.back() = Vec2(104, 0);
  CHECK(evaluate({}, Vec2::Zero(), Parameters{}, {}, fast, full_slots(80, 0))
            .violations.max_airspeed_mps == doctest::Approx(4));
  Trajectory slow = straight_flight();
  slow.v.back() = Vec2(0, 1);
  CHECK(evaluate({}, Vec2::Zero(), Parameters{}, {}, slow, full_slots(80, 0))
            .violations.min_airspeed_mps == doctest::Approx(2));
}

TEST_CASE("a crafted infeasible trajectory shows each violation") {
  const Parameters p;
  const Vec2 wind(2, 0);
  const std::vector<Buoy> buoys = {{"b1", Vec2(0, 0), 1e12}, {"b2", Vec2(50, 0), 0}};
  Trajectory t = straight_flight();
  for (Vec2& v : t.v) v = Vec2(28, 0);  // ground speed 30 with the 2 m/s wind
  t.q[10].y() += 0.7;                   // breaks two position-dynamics rows by 0.7 m
  t.v[20] = Vec2(1, 0);                 // below V* = 3: by 2 m/s (and breaks v-dynamics)
  t.v[30] = Vec2(104, 0);               // above v_max by 4 m/s
  t.a[40] = Vec2(0, 6);                 // above a_max by 1 m/s^2
  Schedule s = full_slots(80, 2);
  s.tau(50, 0) = 0.6;  // TDMA sum 0.6 + 0.25 = 0.85 > 0.5 by 0.35 s
  s.tau(60, 1) = -0.1;
  Boundary b;
  b.start = Vec2(-600, 0);
  b.end = Vec2(600, 5);          // misses the end by 5 m
  b.end_velocity = Vec2(28, 1);  // misses by 1 m/s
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

TEST_CASE("each boundary condition is checked at its own end") {
  Trajectory t = straight_flight();
  t.q.back() = Vec2(600, 2);
  t.v.back() = Vec2(31, 0);
  Boundary b;
  b.start = Vec2(-600, 0);
  b.end = Vec2(600, 2);
  b.start_velocity = Vec2(30, 0);
  b.end_velocity = Vec2(31, 0);
  const Evaluation met = evaluate({}, Vec2::Zero(), Parameters{}, b, t, full_slots(80, 0));
  CHECK(met.violations.boundary_m == doctest::Approx(0).scale(1));
  CHECK(met.violations.boundary_mps == doctest::Approx(0).scale(1));
  b.start = Vec2(-600, 3);
  b.end_velocity = Vec2(30, 0);  // the start's velocity: met at the start, not at the end
  const Evaluation missed = evaluate({}, Vec2::Zero(), Parameters{}, b, t, full_slots(80, 0));
  CHECK(missed.violations.boundary_m == doctest::Approx(3));
  CHECK(missed.violations.boundary_mps == doctest::Approx(1));
}

// One slot accelerating along x at a = a_max + excess, its dynamics exact: only the
// acceleration limit is broken, by `excess`; the tolerance is 1e-3 m/s^2.
TEST_CASE("a plan is feasible within its tolerances and not beyond") {
  auto one_slot = [](double excess) {
    const double a = 5 + excess, T = 0.5;
    Trajectory t;
    t.slot_s = T;
    t.q = {Vec2(0, 0), Vec2(30 * T + 0.5 * a * T * T, 0)};
    t.v = {Vec2(30, 0), Vec2(30 + a * T, 0)};
    t.a = {Vec2(a, 0)};
    return evaluate({}, Vec2::Zero(), Parameters{}, {}, t, full_slots(1, 0));
  };
  const Evaluation within = one_slot(0.5e-3), beyond = one_slot(2e-3);
  CHECK(within.violations.max_acceleration_mps2 == doctest::Approx(0.5e-3));
  CHECK(within.feasible);
  CHECK(beyond.violations.max_acceleration_mps2 == doctest::Approx(2e-3));
  CHECK_FALSE(beyond.feasible);
  CHECK(worst_scaled_violation(beyond.violations, Tolerances{}) == doctest::Approx(2));
}

TEST_CASE("a closed lap is checked for closure") {
  Trajectory t = straight_flight();
  Boundary closed;
  closed.closed = true;
  const Evaluation e =
      evaluate({{"b", Vec2(0, 0), 0}}, Vec2::Zero(), Parameters{}, closed, t, full_slots(80, 1));
  CHECK(e.violations.boundary_m == doctest::Approx(1200));
}

TEST_CASE("shapes that do not fit are refused, not read out of bounds") {
  Trajectory t = straight_flight();
  t.v.pop_back();
  CHECK_THROWS_AS(evaluate({}, Vec2::Zero(), Parameters{}, {}, t, full_slots(80, 0)),
                  std::invalid_argument);
  CHECK(check_shapes(straight_flight(), full_slots(79, 1), 1).find("schedule") !=
        std::string::npos);
}

// Three slots of 1, 2 and 0.5 s (legs of a tour have slots of their own), along x in calm
// air from 20 m/s: a = 1, 1, -2 m/s^2 gives v = 20, 21, 23, 22 and q = 0, 20.5, 64.5, 75.75
// exactly, each slot's dynamics with its own length. The last slot brakes: P < 0 there.
TEST_CASE("slots of different lengths: each slot's energy, bits, TDMA and dynamics use its own") {
  const Parameters p;
  Trajectory t;
  t.t = {0, 1, 3, 3.5};
  for (double x : {0.0, 20.5, 64.5, 75.75}) t.q.emplace_back(x, 0);
  for (double v : {20.0, 21.0, 23.0, 22.0}) t.v.emplace_back(v, 0);
  for (double a : {1.0, 1.0, -2.0}) t.a.emplace_back(a, 0);
  const std::vector<Buoy> buoys = {{"b1", Vec2(40, 30), 1e6}};
  const Evaluation e =
      evaluate(buoys, Vec2::Zero(), p, {}, t, Schedule{Eigen::MatrixXd::Ones(3, 1)});

  // |P| T per slot, P = A s^3 + C / s + m (a s + T a^2 / 2) with a along v.
  const double energy = 1.0 * (9.26e-4 * 8000 + 2250 / 20.0 + 10 * (20 + 0.5)) +
                        2.0 * (9.26e-4 * 9261 + 2250 / 21.0 + 10 * (21 + 1)) +
                        0.5 * -(9.26e-4 * 12167 + 2250 / 23.0 + 10 * (-46 + 1));
  CHECK(e.energy_J == doctest::Approx(energy));
  CHECK(e.power_W[2] == doctest::Approx(-(9.26e-4 * 12167 + 2250 / 23.0 - 450)));
  // Every slot gives the buoy 1 s: all of slot 0, half of slot 1, 0.5 s more than slot 2.
  double bits = 0;
  for (double x : {0.0, 20.5, 64.5})
    bits += 1e6 * std::log2(1 + 1e7 / (1e4 + (x - 40) * (x - 40) + 900));
  CHECK(e.collected_bits[0] == doctest::Approx(bits));
  CHECK(e.violations.tdma_s == doctest::Approx(0.5));
  CHECK(e.violations.position_dynamics_m == doctest::Approx(0).scale(1));
  CHECK(e.violations.velocity_dynamics_mps == doctest::Approx(0).scale(1));
  CHECK(e.duration_s == 3.5);
  const double v_best = std::pow(2250 / (3 * 9.26e-4), 0.25);
  CHECK(e.lower_bound_J ==
        doctest::Approx(3.5 * (9.26e-4 * std::pow(v_best, 3) + 2250 / v_best) + 5 * (484 - 400)));
}

TEST_CASE("a uniform trajectory given as times n * slot_s evaluates to the same numbers") {
  const Trajectory uniform = straight_flight();
  Trajectory timed = uniform;
  for (std::size_t n = 0; n < uniform.q.size(); ++n) timed.t.push_back(0.5 * n);
  timed.slot_s = 0;  // not used once the times are given
  const std::vector<Buoy> buoys = {{"b1", Vec2(450, 40), 1e8}};
  const Evaluation a = evaluate(buoys, Vec2::Zero(), Parameters{}, {}, uniform, full_slots(80, 1));
  const Evaluation b = evaluate(buoys, Vec2::Zero(), Parameters{}, {}, timed, full_slots(80, 1));
  CHECK(a.energy_J == b.energy_J);
  CHECK(a.collected_bits == b.collected_bits);
  CHECK(a.lower_bound_J == b.lower_bound_J);
  CHECK(a.duration_s == b.duration_s);
}

TEST_CASE("point times must be one per point, finite and increasing") {
  Trajectory t = straight_flight();
  for (std::size_t n = 0; n < t.q.size(); ++n) t.t.push_back(0.5 * n);
  CHECK(check_shapes(t, full_slots(80, 1), 1).empty());
  Trajectory repeated = t;
  repeated.t[5] = repeated.t[4];
  CHECK(check_shapes(repeated, full_slots(80, 1), 1).find("increase") != std::string::npos);
  Trajectory infinite = t;
  infinite.t.back() = INFINITY;
  CHECK_FALSE(check_shapes(infinite, full_slots(80, 1), 1).empty());
  Trajectory short_of_one = t;
  short_of_one.t.pop_back();
  CHECK(check_shapes(short_of_one, full_slots(80, 1), 1).find("one time per point") !=
        std::string::npos);
}
