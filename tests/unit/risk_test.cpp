// The risk of a plan as flown (issue 24): seeded draws of the wind, each flown, summed up
// with Wilson intervals and nearest-rank quantiles.
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "solver/risk.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::chain_flight;

namespace {

// 300 Mbit over 1200 m into a 5 m/s headwind: the chain of test_scenarios.h, solved once.
const Scenario& transit() {
  static const Scenario s = chain_flight(3e8, -5);
  return s;
}

const Plan& transit_plan() {
  static const Plan p = solve(transit());
  return p;
}

FlightOutcome outcome(double energy_J, double worst_fraction = 1) {
  FlightOutcome o;
  o.energy_J = energy_J;
  o.duration_s = 2 * energy_J;
  o.worst_fraction = worst_fraction;
  return o;
}

FlightResult flight_with_bits(std::vector<double> bits, double energy_J = 100) {
  FlightResult f;
  f.collected_bits = std::move(bits);
  f.energy_J = energy_J;
  return f;
}

// Gusts alone, in calm air: what draw_wind adds to the mean.
WindUncertainty gusts(double sigma, double tau_s) {
  WindUncertainty u;
  u.gust_std_mps = sigma;
  u.gust_time_s = tau_s;
  return u;
}

struct Moments {
  double mean_x = 0, var_x = 0, var_y = 0, cov_xy = 0;
};

// Moments over draws of the wind's east and north parts at one time of each draw.
Moments moments(const std::vector<Vec2>& w) {
  Moments m;
  Vec2 mean = Vec2::Zero();
  for (const Vec2& x : w) mean += x;
  mean /= static_cast<double>(w.size());
  for (const Vec2& x : w) {
    m.var_x += (x.x() - mean.x()) * (x.x() - mean.x());
    m.var_y += (x.y() - mean.y()) * (x.y() - mean.y());
    m.cov_xy += (x.x() - mean.x()) * (x.y() - mean.y());
  }
  const double n = static_cast<double>(w.size());
  m.mean_x = mean.x();
  m.var_x /= n, m.var_y /= n, m.cov_xy /= n;
  return m;
}

double correlation_east(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i].x(), mb += b[i].x();
  ma /= static_cast<double>(a.size()), mb /= static_cast<double>(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i].x() - ma) * (b[i].x() - mb);
    saa += (a[i].x() - ma) * (a[i].x() - ma);
    sbb += (b[i].x() - mb) * (b[i].x() - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace

TEST_CASE("wilson: the 95 % score interval, exact at 0 and n") {
  const Probability none = wilson(0, 10);
  CHECK(none.value == 0);
  CHECK(none.ci95_low == 0);
  // z^2 / (n + z^2), z = 1.95996
  CHECK(none.ci95_high == doctest::Approx(0.2775328).epsilon(1e-6));
  const Probability all = wilson(10, 10);
  CHECK(all.value == 1);
  CHECK(all.ci95_low == doctest::Approx(0.7224672).epsilon(1e-6));
  CHECK(all.ci95_high == 1);
  const Probability three = wilson(3, 20);  // asymmetric about 0.15
  CHECK(three.value == doctest::Approx(0.15));
  CHECK(three.ci95_low == doctest::Approx(0.0523687).epsilon(1e-6));
  CHECK(three.ci95_high == doctest::Approx(0.3604189).epsilon(1e-6));
  const Probability rare = wilson(1, 1000);
  CHECK(rare.ci95_low == doctest::Approx(0.000176546).epsilon(1e-5));
  CHECK(rare.ci95_high == doctest::Approx(0.005642559).epsilon(1e-6));
  CHECK_THROWS_AS(wilson(0, 0), std::invalid_argument);
  CHECK_THROWS_AS(wilson(3, 2), std::invalid_argument);
}

TEST_CASE(
    "summarise_risk: nearest-rank quantiles, the union of failures, battery only when known") {
  std::vector<FlightOutcome> outcomes;
  // Energies 20, 19, ..., 1 J (out of order on purpose); worst fractions 1.019 ... 1.000.
  for (int i = 20; i >= 1; --i) outcomes.push_back(outcome(i, 0.999 + i * 0.001));
  outcomes[0].data_shortfall = true;                         // energy 20
  outcomes[1].envelope = true;                               // 19
  outcomes[2].data_shortfall = outcomes[2].envelope = true;  // 18: one failure, not two
  outcomes[3].battery = true;                                // 17
  const Risk r = summarise_risk(outcomes, 42, true, true);
  CHECK(r.samples == 20);
  CHECK(r.seed == 42);
  CHECK(r.out_of_sample);
  CHECK(r.any.value == doctest::Approx(4.0 / 20));
  CHECK(r.data_shortfall.value == doctest::Approx(2.0 / 20));
  CHECK(r.envelope.value == doctest::Approx(2.0 / 20));
  REQUIRE(r.battery);
  CHECK(r.battery->value == doctest::Approx(1.0 / 20));
  CHECK(r.any.ci95_high == doctest::Approx(wilson(4, 20).ci95_high));
  CHECK(r.energy_J.mean == doctest::Approx(10.5));
  CHECK(r.energy_J.p50 == 10);  // the 10th smallest of 20
  CHECK(r.energy_J.p95 == 19);  // the ceil(19)th
  CHECK(r.energy_J.max == 20);
  CHECK(r.duration_s.p95 == 38);
  CHECK(r.worst_fraction_p5 == doctest::Approx(1.000));  // the 1st of 20
  CHECK(r.worst_fraction_min == doctest::Approx(1.000));
  CHECK_FALSE(summarise_risk(outcomes, 42, false, false).battery);
}

TEST_CASE(
    "judge_flight: short beyond 1e-4 of a buoy's data, the worst buoy uncapped, the battery") {
  const std::vector<Buoy> buoys = {{"a", Vec2(0, 0), 1e6}, {"b", Vec2(1, 0), 2e6}};
  Parameters params;
  // b short by 0.5e-4 of its data: within the tolerance of a plan on its limit.
  FlightOutcome o = judge_flight(flight_with_bits({1.5e6, 2e6 * (1 - 0.5e-4)}), buoys, params);
  CHECK_FALSE(o.data_shortfall);
  CHECK(o.worst_fraction == doctest::Approx(1 - 0.5e-4));
  o = judge_flight(flight_with_bits({1.5e6, 2e6 * (1 - 2e-4)}), buoys, params);
  CHECK(o.data_shortfall);
  CHECK(o.any());
  // Spare data on both: the least spare, above 1.
  o = judge_flight(flight_with_bits({1.5e6, 2.2e6}), buoys, params);
  CHECK(o.worst_fraction == doctest::Approx(1.1));
  CHECK_FALSE(o.battery);  // no battery_J: never flat
  params.battery_J = 99;
  CHECK(judge_flight(flight_with_bits({1.5e6, 2.2e6}, 100), buoys, params).battery);
  CHECK_FALSE(judge_flight(flight_with_bits({1.5e6, 2.2e6}, 98), buoys, params).battery);
  FlightResult breached = flight_with_bits({1.5e6, 2.2e6});
  breached.breaches.push_back({BreachKind::kBelowStall, 1, 0.5});
  CHECK(judge_flight(breached, buoys, Parameters{}).envelope);
  FlightResult cut_short = flight_with_bits({1.5e6, 2.2e6});
  cut_short.completed = false;
  CHECK(judge_flight(cut_short, buoys, Parameters{}).envelope);
}

TEST_CASE(
    "the mean wind's error: N(0, std_mps) per axis about the forecast, or an ensemble member") {
  WindUncertainty u;
  u.std_mps = Vec2(2.0, 0.5);
  std::vector<Vec2> drawn;
  for (int d = 0; d < 4000; ++d) drawn.push_back(draw_mean_wind(Vec2(3, -1), u, 7, d));
  const Moments m = moments(drawn);
  CHECK(m.mean_x == doctest::Approx(3).epsilon(0.05));
  CHECK(m.var_x == doctest::Approx(4.0).epsilon(0.08));
  CHECK(m.var_y == doctest::Approx(0.25).epsilon(0.08));
  // The field of a draw without gusts is its mean.
  CHECK(draw_wind(Vec2(3, -1), u, 7, 11)(123.4) == draw_mean_wind(Vec2(3, -1), u, 7, 11));

  WindUncertainty ensemble;
  ensemble.samples = {Vec2(1, 0), Vec2(0, 2), Vec2(-3, 0)};
  std::vector<int> picked(3, 0);
  for (int d = 0; d < 3000; ++d) {
    const Vec2 w = draw_mean_wind(Vec2(50, 50), ensemble, 7, d);  // the forecast is replaced
    for (std::size_t i = 0; i < 3; ++i) picked[i] += w == ensemble.samples[i];
  }
  CHECK(picked[0] + picked[1] + picked[2] == 3000);
  for (int count : picked) CHECK(count == doctest::Approx(1000).epsilon(0.08));
}

TEST_CASE("gusts: stationary variance sigma^2 per axis, correlation exp(-lag / tau), axes apart") {
  const double sigma = 1.5, tau = 5;
  const WindUncertainty u = gusts(sigma, tau);
  std::vector<Vec2> at0, at3, at100, at100_5;
  for (int d = 0; d < 4000; ++d) {
    const WindField w = draw_wind(Vec2(2, 0), u, 99, d);
    at0.push_back(w(0));
    at3.push_back(w(3));
    at100.push_back(w(100));
    at100_5.push_back(w(100.5));
  }
  for (const auto* sample : {&at0, &at100}) {
    const Moments m = moments(*sample);
    CHECK(m.mean_x == doctest::Approx(2).epsilon(0.05));
    CHECK(m.var_x == doctest::Approx(sigma * sigma).epsilon(0.08));
    CHECK(m.var_y == doctest::Approx(sigma * sigma).epsilon(0.08));
    CHECK(std::abs(m.cov_xy) < 0.05 * sigma * sigma);
  }
  CHECK(correlation_east(at0, at3) == doctest::Approx(std::exp(-3 / tau)).epsilon(0.08));
  CHECK(correlation_east(at100, at100_5) == doctest::Approx(std::exp(-0.5 / tau)).epsilon(0.03));
}

TEST_CASE("a draw's wind is the same however its field is read, and another draw's differs") {
  WindUncertainty u = gusts(1, 5);
  u.std_mps = Vec2(2, 2);
  const WindField forward = draw_wind(Vec2(0, 0), u, 5, 3);
  const WindField backward = draw_wind(Vec2(0, 0), u, 5, 3);
  const Vec2 late = backward(250.05);
  const Vec2 early = backward(12.3);
  CHECK(forward(12.3) == early);
  CHECK(forward(250.05) == late);
  CHECK(draw_wind(Vec2(0, 0), u, 5, 4)(12.3) != early);
  CHECK(draw_wind(Vec2(0, 0), u, 6, 3)(12.3) != early);
  CHECK(draw_seed(5, 3) != draw_seed(3, 5));
}

TEST_CASE("without uncertainty every draw is the nominal flight: probabilities 0 or 1") {
  const Scenario& s = transit();
  const Plan& p = transit_plan();
  REQUIRE(p.status == PlanStatus::kOptimal);
  const FlownPlan plan = flown_plan(p);
  const FlightOutcome nominal = judge_flight(
      fly(track_path(plan, s.wind), s.buoys, constant_wind(s.wind), s.params), s.buoys, s.params);
  Scenario certain = s;
  certain.wind_uncertainty = WindUncertainty{};
  RiskOptions opt;
  opt.samples = 20;
  std::optional<Risk> r = measure_risk(certain, plan, opt);
  REQUIRE(r);
  CHECK_FALSE(nominal.any());
  CHECK(r->any.value == 0);
  CHECK(r->any.ci95_high == doctest::Approx(wilson(0, 20).ci95_high));
  CHECK(r->energy_J.mean == doctest::Approx(nominal.energy_J));
  CHECK(r->energy_J.max == r->energy_J.p50);
  CHECK(r->energy_J.p50 == doctest::Approx(p.energy_J).epsilon(1e-6));  // the plan's own figure
  CHECK(r->worst_fraction_min == doctest::Approx(nominal.worst_fraction));
  CHECK_FALSE(r->battery);
  // A battery just short of the plan's energy: every flight runs it flat.
  certain.params.battery_J = p.energy_J * 0.999;
  r = measure_risk(certain, plan, opt);
  REQUIRE(r);
  REQUIRE(r->battery);
  CHECK(r->battery->value == 1);
  CHECK(r->any.value == 1);
  CHECK(r->data_shortfall.value == 0);
}

TEST_CASE("a forecast error of 2 m/s along the chain leaves data short in a share of flights") {
  Scenario s = transit();
  WindUncertainty u;
  u.std_mps = Vec2(2, 2);
  u.gust_std_mps = 1;
  u.gust_time_s = 5;
  s.wind_uncertainty = u;
  RiskOptions opt;
  opt.samples = 200;
  const std::optional<Risk> r = measure_risk(s, flown_plan(transit_plan()), opt);
  REQUIRE(r);
  // A tailwind error flies the path faster, with less time over the buoy: about half.
  CHECK(r->data_shortfall.value > 0.2);
  CHECK(r->data_shortfall.value < 0.8);
  CHECK(r->worst_fraction_min < 1 - 1e-3);
  CHECK(r->energy_J.p95 > r->energy_J.p50);
  CHECK(r->energy_J.max >= r->energy_J.p95);
  // The same seed, the same risk, bit for bit; another seed, other draws.
  const std::optional<Risk> again = measure_risk(s, flown_plan(transit_plan()), opt);
  CHECK(again->energy_J.mean == r->energy_J.mean);
  CHECK(again->worst_fraction_p5 == r->worst_fraction_p5);
  CHECK(again->any.value == r->any.value);
  opt.seed = 2;
  CHECK(measure_risk(s, flown_plan(transit_plan()), opt)->energy_J.mean != r->energy_J.mean);
}

TEST_CASE("measure_risk asks before each draw and stops when told, with nothing") {
  Scenario s = transit();
  s.wind_uncertainty = gusts(1, 5);
  RiskOptions opt;
  opt.samples = 5;
  std::vector<int> asked;
  const auto stop_at_3 = [&asked](int done) {
    asked.push_back(done);
    return done < 3;
  };
  CHECK_FALSE(measure_risk(s, flown_plan(transit_plan()), opt, false, stop_at_3));
  CHECK(asked == std::vector<int>{0, 1, 2, 3});
  CHECK_THROWS_AS(measure_risk(s, FlownPlan{}, opt), std::invalid_argument);
}

TEST_CASE(
    "solve: a plan of a scenario with wind uncertainty carries its risk, reported as a phase") {
  Scenario s = transit();
  WindUncertainty u;
  u.std_mps = Vec2(1, 1);
  s.wind_uncertainty = u;
  s.solver.risk.samples = 250;
  std::set<std::string> phases;
  std::vector<int> risk_reports;
  const Plan p = solve(s, [&](const IterationSummary& it) {
    phases.insert(it.phase);
    if (it.phase == "risk") risk_reports.push_back(it.iteration);
    return true;
  });
  REQUIRE(p.risk);
  CHECK(p.risk->samples == 250);
  CHECK(p.risk->seed == s.solver.risk.seed);
  CHECK_FALSE(p.risk->out_of_sample);
  // The one path: the same draws of the plan it returns.
  const std::optional<Risk> measured = measure_risk(s, flown_plan(p), s.solver.risk);
  CHECK(p.risk->energy_J.mean == measured->energy_J.mean);
  CHECK(p.risk->any.value == measured->any.value);
  CHECK(phases.count("risk") == 1);
  CHECK(risk_reports.size() == 3);  // draws 0, 100, 200
  CHECK_FALSE(solve(transit()).risk);
}

TEST_CASE(
    "solve: a cancel heard while the risk is measured returns the plan cancelled, without risk") {
  Scenario s = transit();
  s.wind_uncertainty = gusts(1, 5);
  s.solver.risk.samples = 300;
  const Plan p = solve(s, [](const IterationSummary& it) { return it.phase != "risk"; });
  CHECK(p.status == PlanStatus::kCancelled);
  CHECK_FALSE(p.risk);
  CHECK(p.message.find("risk") != std::string::npos);
}

TEST_CASE(
    "flown_plan: a cyclical plan's entry, then its lap flown laps times, as the evaluator counts") {
  Scenario s;
  s.mission = CyclicalMission{3, Pattern::kCircle, std::nullopt, Vec2(-600, -200)};
  s.buoys = {{"b1", Vec2(0, 0), 6e8}};
  s.wind = Vec2(0, 5);
  s.solver.time_limit_s = buoyplan::testing::kNoWallClockLimit_s;
  const Plan p = solve(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  REQUIRE(p.cyclical);
  REQUIRE(p.cyclical->entry);
  const FlownPlan f = flown_plan(p);
  CHECK(f.laps == 3);
  REQUIRE(f.entry);
  CHECK(f.entry->q.size() == p.cyclical->entry->trajectory.q.size());
  s.wind_uncertainty = WindUncertainty{};
  RiskOptions opt;
  opt.samples = 2;
  const std::optional<Risk> r = measure_risk(s, f, opt);
  REQUIRE(r);
  // The whole mission, entry and every lap: the plan's own energy and time.
  CHECK(r->energy_J.mean == doctest::Approx(p.energy_J).epsilon(1e-6));
  CHECK(r->duration_s.mean == doctest::Approx(p.cyclical->mission.duration_s).epsilon(1e-6));
  CHECK(r->any.value == 0);
}
