// The phases before the optimiser (the benchmark line, the loiter start, their LPs) honour
// the solve's deadline and its grid limit (issue 21: with a 10 s limit they ran past 600 s
// on 20 buoys, and a_max 1e-6 had the loiter build a grid of 9 GB). Deadlines already past,
// never a measured time: what is checked is what the phase does, not how fast.
#include <doctest/doctest.h>

#include <chrono>
#include <optional>
#include <string>

#include "solver/benchmark.h"
#include "solver/loiter.h"
#include "solver/paths.h"
#include "solver/schedule_lp.h"
#include "solver/transit.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::chain_flight;

namespace {

Deadline already_past() { return std::chrono::steady_clock::now() - std::chrono::seconds(1); }

// Two buoys with data: one alone is scheduled in closed form, with no Ipopt run to stop.
Scenario two_buoy_flight() {
  Scenario s = chain_flight(3e8, 0);
  s.buoys.push_back({"b2", Vec2(300, 50), 3e8});
  return s;
}

LoiterRequest loiter_request(const Scenario& s) {
  const TransitMission& m = std::get<TransitMission>(s.mission);
  return {m.start, m.end, s.buoys, s.wind, s.params, boundary_of(m), std::nullopt};
}

}  // namespace

TEST_CASE("the schedule LP stops at its deadline, with the schedule it has") {
  const Scenario s = two_buoy_flight();
  const Trajectory line = straight_line(Vec2(-600, 0), Vec2(600, 0), s.wind, 20, 0.5);
  const ScheduleResult unhurried = schedule_lp(s.buoys, s.params, line);
  const ScheduleResult late = schedule_lp(s.buoys, s.params, line, already_past());
  CHECK(unhurried.raw_status == "Solve_Succeeded");
  CHECK(late.raw_status == "User_Requested_Stop");
  CHECK(late.schedule.tau.rows() == unhurried.schedule.tau.rows());
}

TEST_CASE("benchmark: at its deadline the speed search stops and says so") {
  const Scenario s = two_buoy_flight();
  BenchmarkLine unhurried_line, late_line;
  const BenchmarkResult unhurried = benchmark(s, &unhurried_line);
  const BenchmarkResult late = benchmark(s, &late_line, already_past());
  CHECK(unhurried.message.find("time limit") == std::string::npos);
  CHECK(unhurried_line.schedule.raw_status == "Solve_Succeeded");
  CHECK(late.message.rfind("stopped at the time limit", 0) == 0);
  CHECK(late_line.schedule.raw_status == "User_Requested_Stop");  // its LPs stopped too
}

TEST_CASE("a loiter start is not built past the deadline, nor on more slots than allowed") {
  const Scenario s = chain_flight(6e9, 0);
  LoiterRequest r = loiter_request(s);
  const std::optional<Trajectory> loiter = loiter_path(r);
  REQUIRE(loiter);
  CHECK(loiter->a.size() <= static_cast<std::size_t>(r.max_slots));
  r.max_slots = static_cast<int>(loiter->a.size()) - 1;  // one slot short of the best loiter
  const std::optional<Trajectory> shorter = loiter_path(r);
  CHECK((!shorter || shorter->a.size() <= static_cast<std::size_t>(r.max_slots)));
  r.max_slots = 100;  // 50 s: no circle collects 6 Gbit
  CHECK_FALSE(loiter_path(r));
  r = loiter_request(s);
  r.deadline = already_past();
  CHECK_FALSE(loiter_path(r));
}
