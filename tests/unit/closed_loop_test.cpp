// The closed loop (issue 25): episodes of drawn winds, flown open loop or re-planned online.
#include <doctest/doctest.h>

#include <stdexcept>

#include "flight_scenarios.h"
#include "solver/closed_loop.h"

using namespace buoyplan;
using buoyplan::testing::cyclical;
using buoyplan::testing::flown;
using buoyplan::testing::solved;

namespace {

// The test 8-shape in a wind known to 2 m/s, with 1 m/s gusts.
Scenario uncertain(double std_mps = 2) {
  Scenario sc = cyclical();
  WindUncertainty u;
  u.std_mps = Vec2::Constant(std_mps);
  u.gust_std_mps = 1;
  sc.wind_uncertainty = u;
  return sc;
}

ClosedLoopOptions options(Policy policy, int episodes) {
  ClosedLoopOptions o;
  o.policy = policy;
  o.episodes = episodes;
  o.seed = 11;
  return o;
}

int data_in(const std::vector<Episode>& episodes) {
  int n = 0;
  for (const Episode& e : episodes) n += e.outcome.data_shortfall ? 0 : 1;
  return n;
}

}  // namespace

TEST_CASE("closed loop: the open policy's episodes are the risk's draws") {
  const Scenario sc = uncertain();
  const FlownPlan plan = flown(solved(cyclical()));
  const std::vector<Episode> episodes = fly_episodes(sc, plan, options(Policy::kOpen, 40));
  RiskOptions r;
  r.samples = 40;
  r.seed = 11;
  const Risk risk = *measure_risk(sc, plan, r);
  const Risk summary = summarise_episodes(sc, episodes, 11);
  CHECK(summary.any.value == risk.any.value);
  CHECK(summary.data_shortfall.value == risk.data_shortfall.value);
  CHECK(summary.energy_J.mean == doctest::Approx(risk.energy_J.mean).epsilon(1e-12));
  CHECK(summary.energy_J.max == doctest::Approx(risk.energy_J.max).epsilon(1e-12));
}

TEST_CASE("closed loop: online, every episode meets its open twin's wind and brings the data in") {
  // 10 % more data than the plan collects in the forecast: open loop, most flights fall short.
  Scenario sc = uncertain();
  const Plan& p = solved(cyclical());
  sc.buoys[0].data_bits = 1.1 * p.cyclical->mission.collected_bits[0];
  const FlownPlan plan = flown(p);
  const std::vector<Episode> open = fly_episodes(sc, plan, options(Policy::kOpen, 12));
  const std::vector<Episode> online = fly_episodes(sc, plan, options(Policy::kOnline, 12));
  REQUIRE(online.size() == open.size());
  for (std::size_t i = 0; i < open.size(); ++i) {
    CHECK(online[i].mean_wind == open[i].mean_wind);
    CHECK(online[i].replans >= 1);
  }
  CHECK(data_in(open) < 6);
  CHECK(data_in(online) == 12);
}

TEST_CASE("closed loop: online in the forecast itself flies about the plan") {
  const Scenario& sc = cyclical();  // no uncertainty: the forecast, no gusts
  const Plan& p = solved(sc);
  const std::vector<Episode> online = fly_episodes(sc, flown(p), options(Policy::kOnline, 1));
  const Episode& e = online.front();
  CHECK(!e.outcome.data_shortfall);
  CHECK(!e.outcome.envelope);
  CHECK(e.outcome.energy_J == doctest::Approx(p.energy_J).epsilon(0.03));
  // Once per lap at least, after the entry leg.
  CHECK(e.replans >= p.cyclical->laps);
}

TEST_CASE("closed loop: the online policy needs a cyclical plan") {
  Scenario transit = uncertain();
  transit.mission = TransitMission{};
  CHECK_THROWS_AS(fly_episodes(transit, flown(solved(cyclical())), options(Policy::kOnline, 1)),
                  std::invalid_argument);
}
