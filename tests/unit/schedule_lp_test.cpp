#include <doctest/doctest.h>

#include "solver/evaluate.h"
#include "solver/paths.h"
#include "solver/patterns.h"
#include "solver/schedule_lp.h"

using namespace buoyplan;

namespace {
std::vector<Vec2> line_points(int count) {
  std::vector<Vec2> points;
  for (int n = 0; n < count; ++n) points.emplace_back(-600 + 15.0 * n, 0);
  return points;
}
}  // namespace

TEST_CASE("one buoy: the LP gives it every slot, and its ratio is capacity over demand") {
  const Parameters p;
  const auto points = line_points(80);
  double capacity = 0;
  for (const Vec2& q : points) capacity += 0.5 * rate(p, q, Vec2(0, 0));
  const ScheduleResult r = schedule_lp({{"b1", Vec2(0, 0), capacity / 2}}, p, points, 0.5);
  CHECK(r.feasible);
  CHECK(r.min_ratio == doctest::Approx(2).epsilon(1e-6));
  CHECK(r.schedule.tau.minCoeff() == doctest::Approx(0.5).epsilon(1e-6));

  const ScheduleResult short_of =
      schedule_lp({{"b1", Vec2(0, 0), capacity * 1.25}}, p, points, 0.5);
  CHECK_FALSE(short_of.feasible);
  CHECK(short_of.min_ratio == doctest::Approx(0.8).epsilon(1e-6));
}

TEST_CASE("two buoys share the slots so that the worse-off one gets as much as possible") {
  const Parameters p;
  const auto points = line_points(80);
  const std::vector<Buoy> buoys = {{"west", Vec2(-300, 0), 1e8}, {"east", Vec2(300, 0), 2e8}};
  const ScheduleResult r = schedule_lp(buoys, p, points, 0.5);
  REQUIRE(r.feasible);
  double bits[2] = {0, 0};
  for (int n = 0; n < 80; ++n) {
    CHECK(r.schedule.tau.row(n).sum() <= 0.5 + 1e-12);
    CHECK(r.schedule.tau.row(n).minCoeff() >= 0);
    for (int k = 0; k < 2; ++k)
      bits[k] += r.schedule.tau(n, k) * rate(p, points[n], buoys[k].position);
  }
  // At the max-min optimum both ratios are equal (otherwise time could move to the worse).
  CHECK(bits[0] / 1e8 == doctest::Approx(r.min_ratio).epsilon(1e-5));
  CHECK(bits[1] / 2e8 == doctest::Approx(r.min_ratio).epsilon(1e-5));
  // Each buoy is served mostly on its own side of the line.
  CHECK(r.schedule.tau(5, 0) > r.schedule.tau(5, 1));
  CHECK(r.schedule.tau(75, 1) > r.schedule.tau(75, 0));
}

// The two data buoys (at one place) need 90 % of what the slots can carry: they must get
// nearly all of every slot, so an idle buoy counted in the minimum (ratio 0 for it, whatever
// it is given) would pin the LP's ratio at 0 and leave the schedule anywhere. Two buoys with
// data, since one alone is scheduled in closed form, without the LP.
TEST_CASE("a buoy with no data gets no minimum and does not block feasibility") {
  const Parameters p;
  const auto points = line_points(10);
  double capacity = 0;
  for (const Vec2& q : points) capacity += 0.5 * rate(p, q, Vec2(0, 0));
  const std::vector<Buoy> buoys = {{"idle", Vec2(0, 0), 0},
                                   {"b", Vec2(0, 0), 0.45 * capacity},
                                   {"c", Vec2(0, 0), 0.45 * capacity}};
  const ScheduleResult r = schedule_lp(buoys, p, points, 0.5);
  CHECK(r.feasible);
  CHECK(r.min_ratio == doctest::Approx(1 / 0.9).epsilon(1e-6));
  CHECK(r.schedule.tau.col(0).sum() < 1e-6);  // every second goes to the buoy with data
}

// The trajectory form schedules the slots q[0..N] start: not q[N+1], where this line ends
// on top of the east buoy (the points form is tested above). The max-min ratio it reports
// is the one the evaluator finds in the bits its schedule collects.
TEST_CASE("over a trajectory, the LP's ratio is the evaluator's, the last point starting no slot") {
  const Parameters p;
  const Trajectory line = straight_line(Vec2(-600, 0), Vec2(300, 0), Vec2::Zero(), 30, 0.5);
  REQUIRE(line.num_slots() == 60);
  const std::vector<Buoy> buoys = {{"west", Vec2(-600, 40), 1e8}, {"east", Vec2(300, 40), 1e8}};
  const ScheduleResult r = schedule_lp(buoys, p, line);
  REQUIRE(r.schedule.tau.rows() == line.num_slots());
  Boundary ends;
  ends.start = line.q.front(), ends.end = line.q.back();
  const Evaluation e = evaluate(buoys, Vec2::Zero(), p, ends, line, r.schedule);
  const double least = std::min(e.collected_bits[0] / 1e8, e.collected_bits[1] / 1e8);
  CHECK(r.min_ratio == doctest::Approx(least).epsilon(1e-6));
}

// The rating of a lap by the LP's dual (two or three buoys) must be the LP's optimum: a lap
// rated too high gets too short a period, and the pattern search then picks it wrongly.
// Buoys set about an 8-shape, inside and outside its loops, with unequal data.
TEST_CASE("max_min_ratio is the LP's optimum for two and three buoys, and the LP's beyond") {
  const Parameters p;
  LapShape eight;
  eight.pattern = Pattern::kEight;
  eight.radius_m = 400;
  eight.orientation_deg = 30;
  const Trajectory lap = pattern_lap(eight, 2 * lap_length(eight) / 30, Vec2(-4, 3), 1.0);
  const std::vector<Buoy> all = {{"a", Vec2(350, 200), 3e8},   {"b", Vec2(-500, -100), 1e8},
                                 {"c", Vec2(0, 0), 2e8},       {"idle", Vec2(90, 90), 0},
                                 {"d", Vec2(-100, 600), 1.5e8}};
  for (std::size_t count : {2u, 3u, 4u, 5u}) {
    const std::vector<Buoy> buoys(all.begin(), all.begin() + count);
    CAPTURE(count);
    const double lp = schedule_lp(buoys, p, lap).min_ratio;
    CHECK(max_min_ratio(buoys, p, lap) == doctest::Approx(lp).epsilon(1e-7));
  }
}
