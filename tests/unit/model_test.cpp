#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "solver/internal/jet.h"
#include "solver/model.h"

using namespace buoyplan;

TEST_CASE("minimum-power airspeed is 30 m/s at 100 W (docs/model.md, reference figures)") {
  const Parameters p;
  CHECK(std::pow(p.C / (3 * p.A), 0.25) == doctest::Approx(30.0).epsilon(0.01));
  CHECK(min_level_flight_power(p, 3, 100) == doctest::Approx(100.0).epsilon(0.01));
  // Clamped to the allowed range when the optimum lies outside it.
  CHECK(min_level_flight_power(p, 40, 100) == doctest::Approx(level_flight_power(p, 40)));
}

TEST_CASE("energy per metre of straight flight is least near 39.5 m/s") {
  const Parameters p;
  auto per_metre = [&](double v) { return level_flight_power(p, v) / v; };
  const double best = std::pow(p.C / p.A, 0.25);
  CHECK(best == doctest::Approx(39.5).epsilon(0.01));
  CHECK(per_metre(best) < per_metre(best - 1));
  CHECK(per_metre(best) < per_metre(best + 1));
}

TEST_CASE("rate right above a buoy is B log2(1 + gamma0 / H^2), about 9.97 Mbit/s") {
  const Parameters p;
  CHECK(rate(p, Vec2(0, 0), Vec2(0, 0)) == doctest::Approx(1e6 * std::log2(1 + 1e7 / 1e4)));
  CHECK(rate(p, Vec2(0, 0), Vec2(0, 0)) == doctest::Approx(9.97e6).epsilon(0.001));
  CHECK(rate(p, Vec2(300, 400), Vec2(0, 0)) ==
        doctest::Approx(1e6 * std::log2(1 + 1e7 / (1e4 + 2.5e5))));
}

TEST_CASE("a south wind (from 180 deg) blows toward the north") {
  const Vec2 w = wind_from_direction(10, 180);
  CHECK(w.x() == doctest::Approx(0).epsilon(1e-12));
  CHECK(w.y() == doctest::Approx(10));
  const Vec2 west = wind_from_direction(5, 270);  // from the west: toward the east
  CHECK(west.x() == doctest::Approx(5));
  CHECK(min_airspeed(Parameters{}, w) == doctest::Approx(10));
  CHECK(min_airspeed(Parameters{}, Vec2(1, 0)) == doctest::Approx(3));
}

TEST_CASE("Parameters::IsValid names the bad field") {
  Parameters p;
  std::string error;
  CHECK(p.IsValid(&error));
  p.mass_kg = -1;
  CHECK_FALSE(p.IsValid(&error));
  CHECK(error.rfind("mass_kg", 0) == 0);
  p = Parameters{};
  p.v_stall = 200;
  CHECK_FALSE(p.IsValid(&error));
  CHECK(error.rfind("v_stall", 0) == 0);
  p.v_stall = p.v_max;  // no airspeed left between them
  CHECK_FALSE(p.IsValid(&error));
  CHECK(error.rfind("v_stall", 0) == 0);
  p = Parameters{};
  p.slot_s = std::nan("");
  CHECK_FALSE(p.IsValid(&error));
  CHECK(error.rfind("slot_s", 0) == 0);
}

// v = (30, 0), a = (-5, 0), T_t = 0.5 s: A v^3 = 25.002 W, C / v = 75 W (a is along v, so
// the load factor is 1), m a.v_mid = 10 * (-5) * 28.75 = -1437.5 W: -1337.498 W in all.
TEST_CASE("hard braking signs the power negative; power() is its absolute value") {
  const Parameters p;
  CHECK(signed_power(p, 30.0, 0.0, -5.0, 0.0, 0.5) == doctest::Approx(-1337.498));
  CHECK(power(p, Vec2(30, 0), Vec2(-5, 0), 0.5) == doctest::Approx(1337.498));
  CHECK(power(p, Vec2(30, 0), Vec2(5, 0), 0.5) == doctest::Approx(1662.502));
}

TEST_CASE("the kinetic terms telescope exactly to the kinetic-energy change") {
  const Parameters p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> accel(-5, 5);
  const double T = 0.5;
  Parameters massless = p;
  massless.mass_kg = 0;
  Vec2 v(25, 3);
  const Vec2 v0 = v;
  double sum = 0;
  for (int n = 0; n < 200; ++n) {
    const Vec2 a(accel(rng), accel(rng));
    const double with = signed_power(p, v.x(), v.y(), a.x(), a.y(), T);
    const double without = signed_power(massless, v.x(), v.y(), a.x(), a.y(), T);
    sum += (with - without) * T;
    v += a * T;
  }
  CHECK(sum ==
        doctest::Approx(0.5 * p.mass_kg * (v.squaredNorm() - v0.squaredNorm())).epsilon(1e-9));
}

TEST_CASE("Jet2 gives the same derivatives as central differences") {
  using J = internal::Jet2<5>;
  const Parameters p;
  const double x0[5] = {21, -7, 1.5, -2.5, 0.5};
  auto f = [&](const double* x) { return signed_power(p, x[0], x[1], x[2], x[3], x[4]); };
  const J jet = signed_power(p, J::variable(x0[0], 0), J::variable(x0[1], 1), J::variable(x0[2], 2),
                             J::variable(x0[3], 3), J::variable(x0[4], 4));
  CHECK(jet.v == doctest::Approx(f(x0)));
  const double h = 1e-4;
  for (int i = 0; i < 5; ++i) {
    double xp[5], xm[5];
    std::copy(x0, x0 + 5, xp), std::copy(x0, x0 + 5, xm);
    xp[i] += h, xm[i] -= h;
    CHECK(jet.g[i] == doctest::Approx((f(xp) - f(xm)) / (2 * h)).epsilon(1e-6));
    for (int j = 0; j < 5; ++j) {
      double xpp[5], xpm[5], xmp[5], xmm[5];
      std::copy(x0, x0 + 5, xpp), std::copy(x0, x0 + 5, xpm), std::copy(x0, x0 + 5, xmp),
          std::copy(x0, x0 + 5, xmm);
      xpp[i] += h, xpp[j] += h, xpm[i] += h, xpm[j] -= h, xmp[i] -= h, xmp[j] += h, xmm[i] -= h,
          xmm[j] -= h;
      const double fd = (f(xpp) - f(xpm) - f(xmp) + f(xmm)) / (4 * h * h);
      CHECK(jet.h(i, j) == doctest::Approx(fd).epsilon(1e-4).scale(1.0));
    }
  }
}
