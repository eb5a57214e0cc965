// best_energy_J in progress reports: the evaluated energy of a feasible plan, never an
// optimiser's objective; it never rises, and a tour (whose legs are not plans) has none.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "solver/benchmark.h"
#include "solver/cyclical.h"
#include "solver/evaluate.h"
#include "solver/internal/ipopt_run.h"
#include "solver/internal/nlp_problem.h"
#include "solver/paths.h"
#include "solver/schedule_lp.h"
#include "solver/tour.h"
#include "solver/transit.h"
#include "test_scenarios.h"

using namespace buoyplan;
using namespace buoyplan::internal;
using buoyplan::testing::chain_flight;

namespace {

// Problem (P) of a chain flight, from the bent benchmark line as solve_transit starts it.
FlightSetup chain_setup(const Scenario& sc) {
  BenchmarkLine line;
  benchmark(sc, &line);
  FlightSetup s;
  s.buoys = sc.buoys;
  s.wind = sc.wind;
  s.params = sc.params;
  s.boundary = boundary_of(std::get<TransitMission>(sc.mission));
  s.initial = bent(line.trajectory);
  s.schedule = schedule_lp(s.buoys, s.params, s.initial).schedule;
  s.slot_lo = s.slot_hi = s.initial.slot_s;
  s.penalty_J = 1e4 * s.initial.duration_s();
  return s;
}

struct Probe {
  std::vector<double> x;
  Evaluation evaluation;
};

std::vector<IterationSummary> reports_of(const Scenario& sc,
                                         Plan (*solve)(const Scenario&, const IterationCallback&),
                                         Plan* plan) {
  std::vector<IterationSummary> reports;
  *plan = solve(sc, [&](const IterationSummary& it) {
    reports.push_back(it);
    return true;
  });
  return reports;
}

}  // namespace

TEST_CASE("Ipopt's reports carry the least evaluated energy of a feasible probed iterate") {
  const Scenario sc = chain_flight(1.4e9, 0);
  const FlightSetup setup = chain_setup(sc);
  const NlpProblem problem(setup);
  std::vector<Probe> probes;
  std::vector<IterationSummary> reports;
  IpoptSettings settings;
  settings.probe_interval_s = 0;  // every nearly feasible iterate
  settings.probe_plan = [&](const std::vector<double>& x) {
    const Evaluation e = evaluate(setup.buoys, setup.wind, setup.params, setup.boundary,
                                  problem.trajectory_of(x), problem.schedule_of(x));
    probes.push_back({x, e});
    return ProbedPlan{e.energy_J, e.feasible};
  };
  settings.on_iteration = [&](const IterationSummary& it) {
    reports.push_back(it);
    return true;
  };
  const IpoptOutcome out = run_ipopt(problem, settings);
  REQUIRE(out.termination == Termination::kConverged);
  REQUIRE(!probes.empty());
  double least_feasible = NAN;
  std::size_t probe = 0;
  for (const IterationSummary& it : reports) {
    CAPTURE(it.iteration);
    if (!std::isnan(it.energy_J)) {  // this iterate was probed: the probe saw it, not another
      REQUIRE(probe < probes.size());
      CHECK(it.infeasibility <= 1e-5);
      CHECK(problem.objective(probes[probe].x.data()) == doctest::Approx(it.objective));
      CHECK(it.energy_J == probes[probe].evaluation.energy_J);
      if (probes[probe].evaluation.feasible)
        least_feasible = std::fmin(least_feasible, probes[probe].evaluation.energy_J);
      ++probe;
    }
    CHECK(std::isnan(it.best_energy_J) == std::isnan(least_feasible));
    if (!std::isnan(least_feasible)) CHECK(it.best_energy_J == least_feasible);
  }
  CHECK(probe == probes.size());
  CHECK(!std::isnan(least_feasible));
}

TEST_CASE("a long transit solve reports a feasible plan's energy before its end, never rising") {
  Plan plan;
  const std::vector<IterationSummary> reports =
      reports_of(chain_flight(1.4e9, 0), solve_transit, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  std::size_t first = 0;
  while (first < reports.size() && std::isnan(reports[first].best_energy_J)) ++first;
  REQUIRE(first + 1 < reports.size());  // known before the last report
  for (std::size_t i = first; i < reports.size(); ++i) {
    CAPTURE(i);
    REQUIRE(std::isfinite(reports[i].best_energy_J));
    if (i > first) CHECK(reports[i].best_energy_J <= reports[i - 1].best_energy_J);
    // The energy of a probed iterate, not Ipopt's objective (which adds the data penalty).
    bool probed = false;
    for (std::size_t j = 0; j <= i; ++j) probed |= reports[j].energy_J == reports[i].best_energy_J;
    CHECK(probed);
  }
  // An upper bound of the optimum found only roughly (other iterates are not the optimum).
  CHECK(reports.back().best_energy_J >= plan.energy_J * (1 - 1e-3));
}

TEST_CASE("a cyclical solve's best energy is a mission's, never one lap's") {
  Scenario sc = chain_flight(6e9, 0);
  sc.mission = CyclicalMission{};
  std::get<CyclicalMission>(sc.mission).laps = 10;
  std::get<CyclicalMission>(sc.mission).pattern = Pattern::kCircle;
  Plan plan;
  const std::vector<IterationSummary> reports = reports_of(sc, solve_cyclical, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  int known = 0;
  for (const IterationSummary& it : reports) {
    if (std::isnan(it.best_energy_J)) continue;
    ++known;
    CHECK(it.best_energy_J > 0.5 * plan.energy_J);  // one of 10 laps is a tenth
  }
  CHECK(known > 0);
}

TEST_CASE("a tour reports no best energy: its legs and the legs so far are not plans") {
  Scenario sc = chain_flight(0, -5);  // tour_test's: a loiter between two transit legs
  sc.buoys = {{"far", Vec2(3000, 1500), 2e9},
              {"near1", Vec2(800, 100), 1e8},
              {"near2", Vec2(2000, -200), 1.5e8}};
  sc.mission = TourMission{};
  std::get<TourMission>(sc.mission).end = Vec2(4000, 0);
  Plan plan;
  const std::vector<IterationSummary> reports = reports_of(sc, solve_tour, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  REQUIRE(!reports.empty());
  for (const IterationSummary& it : reports) CHECK(std::isnan(it.best_energy_J));
}
