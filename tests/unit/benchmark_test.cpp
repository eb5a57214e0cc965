// The paper's baseline (straight line, best constant airspeed) reproduces its Section V-A.
#include <doctest/doctest.h>

#include <cmath>

#include "solver/benchmark.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::chain_flight;

TEST_CASE("benchmark: at Q <= 200 Mbit the tailwind uses the least energy") {
  for (double q : {1e8, 2e8}) {
    const double calm = benchmark(chain_flight(q, 0)).energy_J;
    const double tail = benchmark(chain_flight(q, 5)).energy_J;
    const double head = benchmark(chain_flight(q, -5)).energy_J;
    CHECK(tail < calm);
    CHECK(tail < head);
  }
}

TEST_CASE("benchmark: at Q >= 400 Mbit the headwind uses the least and the tailwind the most") {
  for (double q : {4e8, 6e8, 8e8}) {
    const BenchmarkResult calm = benchmark(chain_flight(q, 0));
    const BenchmarkResult tail = benchmark(chain_flight(q, 5));
    const BenchmarkResult head = benchmark(chain_flight(q, -5));
    REQUIRE(calm.feasible);
    REQUIRE(tail.feasible);
    REQUIRE(head.feasible);
    CHECK(head.energy_J < calm.energy_J);
    CHECK(calm.energy_J < tail.energy_J);
  }
}

TEST_CASE("benchmark: the tailwind line cannot collect 1.2 Gbit; calm air and headwind can") {
  const BenchmarkResult tail = benchmark(chain_flight(1.2e9, 5));
  CHECK_FALSE(tail.feasible);
  CHECK(tail.capacity_bits < 1.2e9);
  CHECK(tail.capacity_bits > 5e8);  // it still collects a good part of it
  CHECK(benchmark(chain_flight(1.2e9, 0)).feasible);
  CHECK(benchmark(chain_flight(1.2e9, -5)).feasible);
}

TEST_CASE("benchmark: with little data the best airspeed is the range speed (C/A)^(1/4)") {
  const BenchmarkResult b = benchmark(chain_flight(1e7, 0));
  CHECK(b.feasible);
  CHECK(b.airspeed_mps == doctest::Approx(39.5).epsilon(0.01));
  CHECK(b.energy_J ==
        doctest::Approx(1200 * (9.26e-4 * 39.5 * 39.5 + 2250 / (39.5 * 39.5))).epsilon(0.01));
}

TEST_CASE("benchmark: a fixed duration fixes the speed, and may make the line infeasible") {
  Scenario s = chain_flight(6e8, 0);
  std::get<TransitMission>(s.mission).duration_s = 40;
  const BenchmarkResult b = benchmark(s);
  CHECK(b.ground_speed_mps == doctest::Approx(30));
  CHECK(b.duration_s == doctest::Approx(40));
  CHECK_FALSE(b.feasible);
  std::get<TransitMission>(s.mission).duration_s = 5;  // 240 m/s: beyond v_max
  const BenchmarkResult fast = benchmark(s);
  CHECK_FALSE(fast.feasible);
  CHECK(fast.message.find("airspeed") != std::string::npos);
}

namespace {

// The chain flight's line energy at airspeed u with the wind w along the line: the ground
// speed is u + w, so 1200 m take 1200 / (u + w) s at A u^3 + C / u.
double line_energy_at_airspeed(double u, double w) {
  return 1200 / (u + w) * (9.26e-4 * u * u * u + 2250 / u);
}

// An independent 1-D minimisation: a scan of the airspeeds [V*, v_max] = [5, 100] in
// 1 mm/s steps (the energy is smooth and unimodal there).
double best_airspeed(double w) {
  double best = 5;
  for (double u = 5; u <= 100; u += 1e-3)
    if (line_energy_at_airspeed(u, w) < line_energy_at_airspeed(best, w)) best = u;
  return best;
}

}  // namespace

// In calm air ground speed and airspeed are equal, so only wind tells them apart: the power
// is paid at the airspeed, the time at the ground speed.
TEST_CASE("benchmark: in head- and tailwind the airspeed and energy are the 1-D optimum's") {
  for (double w : {5.0, -5.0}) {
    CAPTURE(w);
    const BenchmarkResult b = benchmark(chain_flight(1e7, w));
    const double u = best_airspeed(w);
    REQUIRE(b.feasible);
    CHECK(b.airspeed_mps == doctest::Approx(u).epsilon(1e-4));
    CHECK(b.ground_speed_mps == doctest::Approx(u + w).epsilon(1e-4));
    CHECK(b.energy_J == doctest::Approx(line_energy_at_airspeed(u, w)).epsilon(1e-7));
  }
}
