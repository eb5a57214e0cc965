// Fleets (issue 26): who collects which buoy, within each battery, priced by exact tours.
#include <doctest/doctest.h>

#include <set>

#include "solver/fleet.h"
#include "solver/risk.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;

namespace {

FleetAircraft aircraft(std::string id, Vec2 start, Vec2 end, double battery_J) {
  FleetAircraft uav;
  uav.id = std::move(id);
  uav.start = start;
  uav.end = end;
  uav.params.battery_J = battery_J;
  return uav;
}

// Two aircraft flying east along two lines 4 km apart, three buoys near the lines: each
// tour is a transit or two, about a second each. An idle aircraft does not fly, so one
// aircraft would collect everything if the detour were cheaper than the other's flight:
// the data is too large to collect from 4 km off.
Scenario corridor(double battery_J = 30000) {
  Scenario s;
  FleetMission& m = s.mission.emplace<FleetMission>();
  m.uavs = {aircraft("alpha", Vec2(0, 0), Vec2(3000, 0), battery_J),
            aircraft("bravo", Vec2(0, 4000), Vec2(3000, 4000), battery_J)};
  s.buoys = {{"a1", Vec2(1000, 200), 2e8}, {"b1", Vec2(1500, 3800), 2e8}, {"a2", Vec2(2000, -100), 1.5e8}};
  s.solver.time_limit_s = buoyplan::testing::kNoWallClockLimit_s;
  return s;
}

const FleetPart& part_of_uav(const Plan& p, const std::string& id) {
  for (const FleetPart& part : p.fleet->aircraft)
    if (part.uav == id) return part;
  FAIL("no part for " << id);
  throw std::logic_error("unreachable");
}

std::set<std::string> ids(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

}  // namespace

TEST_CASE("a fleet's bad fields are named, each aircraft's by its index") {
  Scenario s = corridor();
  FleetMission& m = std::get<FleetMission>(s.mission);
  m.uavs[1].id = "alpha";
  m.uavs[0].params.battery_J.reset();
  m.uavs[1].params.v_max = -1;
  m.uavs[1].start = Vec2(1e12, 0);
  std::set<std::string> named;
  for (const BadField& e : validate_fleet(s)) {
    std::string path;
    for (const std::string& part : e.field) path += "/" + part;
    named.insert(path);
  }
  CHECK(named.count("/mission/uavs/1/id"));
  CHECK(named.count("/mission/uavs/0/battery_J"));
  CHECK(named.count("/mission/uavs/1/params/v_max"));
  CHECK(named.count("/mission/uavs/1/start"));
  m.uavs.clear();
  CHECK_FALSE(validate_fleet(s).empty());
  CHECK_THROWS_AS(solve(s), InvalidScenario);
}

TEST_CASE("each buoy is collected by exactly one aircraft, every figure the one evaluator's") {
  const Scenario s = corridor();
  const Plan p = solve(s);
  REQUIRE(p.fleet);
  CHECK(p.status == PlanStatus::kOptimal);
  CHECK(p.evaluation.feasible);
  CHECK(ids(part_of_uav(p, "alpha").buoys) == std::set<std::string>{"a1", "a2"});
  CHECK(part_of_uav(p, "bravo").buoys == std::vector<std::string>{"b1"});
  double energy = 0, makespan = 0;
  std::vector<double> bits(s.buoys.size(), 0.0);
  for (const FleetPart& part : p.fleet->aircraft) {
    REQUIRE(part.plan);
    // The part's figures are its own tour plan's, as the evaluator judges it afresh.
    const Evaluation again = evaluate_mission(part.tour, flown_plan(*part.plan)).total;
    CHECK(part.plan->energy_J == doctest::Approx(again.energy_J).epsilon(1e-12));
    CHECK(part.plan->energy_J <= part.battery_J);
    energy += part.plan->energy_J;
    makespan = std::max(makespan, part.plan->evaluation.duration_s);
    for (std::size_t j = 0; j < part.tour.buoys.size(); ++j)
      for (std::size_t k = 0; k < s.buoys.size(); ++k)
        if (s.buoys[k].id == part.tour.buoys[j].id) bits[k] += again.collected_bits[j];
  }
  CHECK(p.energy_J == doctest::Approx(energy).epsilon(1e-12));
  CHECK(p.fleet->makespan_s == doctest::Approx(makespan).epsilon(1e-12));
  for (std::size_t k = 0; k < s.buoys.size(); ++k) {
    CHECK(p.evaluation.collected_bits[k] == doctest::Approx(bits[k]).epsilon(1e-12));
    CHECK(bits[k] >= s.buoys[k].data_bits * (1 - 1e-6));
  }
  CHECK(p.energy_J <= p.fleet->baseline_energy_J * (1 + 1e-12));
}

// The tour solves are the fleet's cost: each round's come at once (the service runs them in
// parallel), and no tour of the same aircraft and buoys is asked for twice.
TEST_CASE("the search asks for each round's tours at once and never for a tour twice") {
  const Scenario s = corridor();
  std::vector<std::pair<Vec2, std::set<std::string>>> asked;
  int calls = 0;
  const TourSolver solver = sequential_tours({});
  const TourSolver counting = [&](const std::vector<Scenario>& tours) {
    ++calls;
    for (const Scenario& t : tours) {
      std::set<std::string> b;
      for (const Buoy& x : t.buoys) b.insert(x.id);
      asked.push_back({std::get<TourMission>(t.mission).start, b});
      CHECK(std::holds_alternative<TourMission>(t.mission));
    }
    return solver(tours);
  };
  const Plan p = solve_fleet(s, counting);
  CHECK(p.status == PlanStatus::kOptimal);
  for (std::size_t i = 0; i < asked.size(); ++i)
    for (std::size_t j = i + 1; j < asked.size(); ++j)
      CHECK_FALSE((asked[i].first == asked[j].first && asked[i].second == asked[j].second));
  CHECK(calls < static_cast<int>(asked.size()));  // some call asked for several tours
  CHECK(p.fleet->tours_solved == static_cast<int>(asked.size()));
}

TEST_CASE("an aircraft with nothing to do stays home, and says so") {
  Scenario s = corridor();
  s.buoys = {{"a1", Vec2(1000, 200), 2e8}};
  const Plan p = solve(s);
  CHECK(p.status == PlanStatus::kOptimal);
  CHECK(part_of_uav(p, "alpha").buoys == std::vector<std::string>{"a1"});
  const FleetPart& idle = part_of_uav(p, "bravo");
  CHECK(idle.buoys.empty());
  CHECK_FALSE(idle.plan);
  CHECK(idle.within_battery());
}

TEST_CASE("a buoy out of every aircraft's reach is infeasible, with the energy that proves it") {
  Scenario s = corridor(20000);
  s.buoys.push_back({"far", Vec2(60000, 0), 1e6});
  int tours_asked = 0;
  const Plan p = solve_fleet(s, [&](const std::vector<Scenario>& tours) {
    tours_asked += static_cast<int>(tours.size());
    return sequential_tours({})(tours);
  });
  CHECK(p.status == PlanStatus::kInfeasible);
  REQUIRE(p.infeasibility);
  CHECK(p.infeasibility->bound == "battery_reach");
  CHECK(p.infeasibility->needed > p.infeasibility->limit);
  CHECK(p.message.find("far") != std::string::npos);
  CHECK(tours_asked == 0);  // proven before any tour is solved
}

TEST_CASE("data beyond what the batteries can buy at the best bits per joule is infeasible") {
  Scenario s = corridor(2000);
  for (Buoy& b : s.buoys) b.data_bits = 5e9;
  const Plan p = solve(s);
  CHECK(p.status == PlanStatus::kInfeasible);
  REQUIRE(p.infeasibility);
  CHECK(p.infeasibility->bound == "battery_data");
  CHECK(p.infeasibility->needed == doctest::Approx(3 * 5e9));
  CHECK(p.infeasibility->needed > p.infeasibility->limit);
}

// Batteries below what any tour here needs, yet above what the bounds can prove: no plan,
// and the best partial assignment, which says which aircraft is short and by how much.
TEST_CASE("batteries too small for any assignment found: failed, with the best partial one") {
  const Scenario s = corridor(3000);
  const Plan p = solve(s);
  CHECK(p.status == PlanStatus::kFailed);
  CHECK_FALSE(p.infeasibility);
  CHECK_FALSE(p.evaluation.feasible);
  REQUIRE(p.fleet);
  CHECK(p.message.find("needs") != std::string::npos);
  std::set<std::string> served;
  for (const FleetPart& part : p.fleet->aircraft) served.insert(part.buoys.begin(), part.buoys.end());
  CHECK(served == std::set<std::string>{"a1", "a2", "b1"});
}

TEST_CASE("a fleet asked to stop ends cancelled after the round it is in") {
  const Scenario s = corridor();
  int reports = 0;
  const Plan p = solve(s, [&](const IterationSummary& it) {
    if (it.phase == "fleet") ++reports;
    return reports < 2;
  });
  CHECK(p.status == PlanStatus::kCancelled);
}

// Two aircraft at one base, a buoy 2 km either side: one aircraft visiting both flies about
// as far as two flying one each, but lands twice as late. Least makespan sends both.
TEST_CASE("the makespan objective shares the buoys out where the energy objective need not" *
          doctest::test_suite("slow")) {
  Scenario s;
  FleetMission& m = s.mission.emplace<FleetMission>();
  m.uavs = {aircraft("alpha", Vec2(0, 0), Vec2(0, 0), 60000),
            aircraft("bravo", Vec2(0, 0), Vec2(0, 0), 60000)};
  m.objective = FleetObjective::kMakespan;
  s.buoys = {{"east", Vec2(2000, 0), 5e7}, {"west", Vec2(-2000, 0), 5e7}};
  s.solver.time_limit_s = buoyplan::testing::kNoWallClockLimit_s;
  const Plan p = solve(s);
  CHECK(p.status == PlanStatus::kOptimal);
  CHECK(part_of_uav(p, "alpha").buoys.size() == 1);
  CHECK(part_of_uav(p, "bravo").buoys.size() == 1);
  double longest = 0;
  for (const FleetPart& part : p.fleet->aircraft)
    longest = std::max(longest, part.plan->evaluation.duration_s);
  CHECK(p.fleet->makespan_s == doctest::Approx(longest).epsilon(1e-12));
  CHECK(p.fleet->makespan_s <= p.fleet->baseline_makespan_s * (1 + 1e-12));

  m.objective = FleetObjective::kEnergy;
  const Plan least_energy = solve(s);
  CHECK(least_energy.status == PlanStatus::kOptimal);
  CHECK(least_energy.energy_J < p.energy_J);
  CHECK(least_energy.fleet->makespan_s > p.fleet->makespan_s);
}
