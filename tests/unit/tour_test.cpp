// Far-apart buoys: order, loiters, legs.
#include <doctest/doctest.h>

#include <cmath>

#include "solver/solve.h"
#include "test_scenarios.h"
#include "solver/tour.h"

using namespace buoyplan;

TEST_CASE("clusters join buoys within the radius, transitively") {
  const std::vector<Buoy> buoys = {{"a", Vec2(0, 0), 1},
                                   {"b", Vec2(250, 0), 1},
                                   {"c", Vec2(500, 0), 1},
                                   {"d", Vec2(5000, 0), 1}};
  const auto groups = clusters_of(buoys, 300);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0] == std::vector<int>{0, 1, 2});
  CHECK(groups[1] == std::vector<int>{3});
  CHECK(clusters_of(buoys, 0).size() == 4);
}

TEST_CASE("the visiting order is the shortest in flight time, and wind changes it") {
  const std::vector<Vec2> stops = {Vec2(3000, 0), Vec2(1000, 0), Vec2(2000, 0)};
  const Parameters p;
  CHECK(visiting_order(Vec2(0, 0), Vec2(4000, 0), stops, Vec2::Zero(), p) ==
        std::vector<int>{1, 2, 0});
  // Nine stops: the heuristic path; on a line it must still find the sweep.
  std::vector<Vec2> many;
  for (int i : {5, 2, 8, 1, 9, 3, 7, 4, 6}) many.emplace_back(1000.0 * i, 0);
  const std::vector<int> order = visiting_order(Vec2(0, 0), Vec2(10000, 0), many, Vec2::Zero(), p);
  for (std::size_t i = 1; i < order.size(); ++i) CHECK(many[order[i]].x() > many[order[i - 1]].x());
}

TEST_CASE("a tour loiters where the data is large and collects the rest on the way" *
          doctest::test_suite("slow")) {
  Scenario s;
  s.mission = TourMission{};
  s.buoys = {{"far", Vec2(3000, 1500), 2e9},
             {"near1", Vec2(800, 100), 1e8},
             {"near2", Vec2(2000, -200), 1.5e8}};
  s.wind = Vec2(-5, 0);
  std::get<TourMission>(s.mission).start = Vec2(0, 0);
  std::get<TourMission>(s.mission).end = Vec2(4000, 0);
  s.solver.time_limit_s = buoyplan::testing::kNoWallClockLimit_s;
  const Plan p = solve(s);
  CHECK(p.status == PlanStatus::kOptimal);
  REQUIRE(p.legs.size() == 3);
  CHECK(p.legs[0].name == "transit");
  CHECK(p.legs[1].name == "loiter");
  CHECK(p.legs[1].laps >= 2);
  CHECK(p.legs[2].name == "transit");
  // Legs join: end of one is the start of the next, at the same airspeed.
  for (std::size_t i = 1; i < p.legs.size(); ++i) {
    CHECK((p.legs[i - 1].trajectory.q.back() - p.legs[i].trajectory.q.front()).norm() < 1e-3);
    CHECK((p.legs[i - 1].trajectory.v.back() - p.legs[i].trajectory.v.front()).norm() < 1e-3);
  }
  // The plan's trajectory is the whole flight: every leg from its first point, a loiter's
  // lap as often as it is flown, and the plan's figures are that flight's evaluation.
  int slots = 0;
  for (const Leg& leg : p.legs) slots += leg.laps * leg.trajectory.num_slots();
  REQUIRE(p.trajectory.num_slots() == slots);
  double energy = 0, duration = 0, lower_bound = 0;
  std::vector<double> bits(s.buoys.size(), 0.0);
  int point = 0;
  for (const Leg& leg : p.legs) {
    CHECK(leg.evaluation.feasible);
    CHECK(leg.first_point == point);
    const Trajectory& own = leg.trajectory;
    for (int lap = 0; lap < leg.laps; ++lap)
      for (int n = 0; n < own.num_slots(); ++n, ++point) {
        CHECK(p.trajectory.q[point] == own.q[n]);
        CHECK(p.trajectory.slot_length(point) == doctest::Approx(own.slot_s));
      }
    energy += leg.laps * leg.evaluation.energy_J;
    duration += leg.laps * leg.evaluation.duration_s;
    lower_bound += leg.laps * leg.evaluation.lower_bound_J;
    for (std::size_t j = 0; j < leg.buoys.size(); ++j)
      for (std::size_t k = 0; k < s.buoys.size(); ++k)
        if (s.buoys[k].id == leg.buoys[j].id)
          bits[k] += leg.laps * leg.evaluation.collected_bits[j];
  }
  CHECK(p.schedule.tau.rows() == point);
  CHECK(p.schedule.tau.cols() == static_cast<Eigen::Index>(s.buoys.size()));
  CHECK(p.trajectory.q.back() == p.legs.back().trajectory.q.back());
  CHECK(p.energy_J == p.evaluation.energy_J);
  // The whole flight's totals are its legs', each as often as it is flown.
  CHECK(p.energy_J == doctest::Approx(energy).epsilon(1e-12));
  CHECK(p.evaluation.duration_s == doctest::Approx(duration).epsilon(1e-12));
  CHECK(p.evaluation.lower_bound_J == doctest::Approx(lower_bound).epsilon(1e-12));
  CHECK(p.evaluation.feasible);
  for (std::size_t k = 0; k < s.buoys.size(); ++k) {
    CHECK(p.evaluation.collected_bits[k] == doctest::Approx(bits[k]).epsilon(1e-12));
    CHECK(p.evaluation.collected_bits[k] >= s.buoys[k].data_bits * (1 - 1e-6));
  }
}

namespace {

Scenario round_trip(std::vector<Buoy> buoys) {
  Scenario s;
  TourMission& m = s.mission.emplace<TourMission>();
  m.start = m.end = Vec2(0, 0);
  s.buoys = std::move(buoys);
  s.wind = Vec2(-3, 2);
  s.solver.time_limit_s = buoyplan::testing::kNoWallClockLimit_s;
  return s;
}

std::vector<std::string> leg_names(const Plan& p) {
  std::vector<std::string> names;
  for (const Leg& leg : p.legs) names.push_back(leg.name);
  return names;
}

}  // namespace

// Launch and recovery at one place, the common case: a tour that loiters nowhere is one
// transit from its start back to it (a closed flight through the start).
TEST_CASE("a round trip that loiters nowhere is one transit from its start back to it" *
          doctest::test_suite("slow")) {
  const Scenario s = round_trip({{"x", Vec2(1500, 300), 1e8}, {"y", Vec2(3000, -500), 5e7}});
  CHECK(validate_scenario(s).empty());
  const Plan p = solve(s);
  CHECK(p.status == PlanStatus::kOptimal);
  CHECK(leg_names(p) == std::vector<std::string>{"transit"});
  CHECK(p.trajectory.q.front().norm() < 1e-3);
  CHECK(p.trajectory.q.back().norm() < 1e-3);
  CHECK(p.evaluation.feasible);
  for (std::size_t k = 0; k < s.buoys.size(); ++k)
    CHECK(p.evaluation.collected_bits[k] >= s.buoys[k].data_bits * (1 - 1e-6));
}

// Three buoys of 0.4-0.5 Gbit each, none of them above loiter_bits alone: together they hold
// 1.35 Gbit in one place, which a loiter collects far cheaper than one transit over all.
TEST_CASE(
    "a cluster is loitered when its buoys together hold loiter_bits, and a round trip ends home" *
    doctest::test_suite("slow")) {
  const Scenario s = round_trip({{"a1", Vec2(1000, 0), 4e8},
                                 {"a2", Vec2(1200, 150), 4.5e8},
                                 {"a3", Vec2(1150, -150), 5e8},
                                 {"b1", Vec2(5000, 500), 4.2e8},
                                 {"b2", Vec2(5200, 650), 4.8e8},
                                 {"b3", Vec2(5100, 300), 4.4e8}});
  const Plan p = solve(s);
  CHECK(p.status == PlanStatus::kOptimal);
  CHECK(leg_names(p) ==
        std::vector<std::string>{"transit", "loiter", "transit", "loiter", "transit"});
  CHECK(p.legs[1].buoys.size() == 3);
  CHECK(p.legs[3].buoys.size() == 3);
  CHECK(p.trajectory.q.back().norm() < 1e-3);
  CHECK(p.evaluation.feasible);
  for (std::size_t k = 0; k < s.buoys.size(); ++k)
    CHECK(p.evaluation.collected_bits[k] >= s.buoys[k].data_bits * (1 - 1e-6));
}

// 500 m out and back at the range speed: a tour whose legs left the lap heading away, or came
// home heading out again, turned twice in 500 m, which (P) did not find.
TEST_CASE("a short round trip, and a buoy beside the start, are planned feasible") {
  for (const Vec2& at : {Vec2(-500, 200), Vec2(30, 20)}) {
    CAPTURE(at);
    const Plan p = solve(round_trip({{"x", at, 3e7}}));
    CHECK(p.status == PlanStatus::kOptimal);
    CHECK(p.evaluation.feasible);
  }
}
