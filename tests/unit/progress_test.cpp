// A job's progress (issue 21): best_energy_J is the evaluated energy of a whole plan that
// passed the evaluator, never an optimiser's objective; it never rises and ends at the
// plan's; iteration and elapsed_s count over the whole job and never go back; a tour's
// legs are named in the phase, and a tour (whose legs are not plans) has no best before
// its end.
#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "solver/benchmark.h"
#include "solver/cyclical.h"
#include "solver/evaluate.h"
#include "solver/internal/ipopt_run.h"
#include "solver/internal/nlp_problem.h"
#include "solver/paths.h"
#include "solver/progress.h"
#include "solver/schedule_lp.h"
#include "solver/solve.h"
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

// The job's reports of a solve, as the service hears them.
std::vector<IterationSummary> reports_of(const Scenario& sc, Plan* plan) {
  std::vector<IterationSummary> reports;
  *plan = solve(sc, [&](const IterationSummary& it) {
    reports.push_back(it);
    return true;
  });
  return reports;
}

// Neither iteration nor elapsed_s goes back from one report to the next, nor does
// best_energy_J rise (or get lost once known).
void check_monotone(const std::vector<IterationSummary>& reports) {
  for (std::size_t i = 1; i < reports.size(); ++i) {
    CAPTURE(i);
    CAPTURE(reports[i].phase);
    CHECK(reports[i].iteration >= reports[i - 1].iteration);
    CHECK(reports[i].elapsed_s >= reports[i - 1].elapsed_s);
    if (!std::isnan(reports[i - 1].best_energy_J))
      CHECK(reports[i].best_energy_J <= reports[i - 1].best_energy_J);
  }
}

// The last report is the plan's: phase "done", its energy.
void check_ends_at_plan(const std::vector<IterationSummary>& reports, const Plan& plan) {
  REQUIRE(!reports.empty());
  CHECK(reports.back().phase == "done");
  CHECK(reports.back().best_energy_J == plan.energy_J);
}

// The chain flight's buoy with data_bits, collected by 10 laps of a circle.
Scenario ten_circles(double data_bits) {
  Scenario sc = chain_flight(data_bits, 0);
  sc.mission = CyclicalMission{};
  std::get<CyclicalMission>(sc.mission).laps = 10;
  std::get<CyclicalMission>(sc.mission).pattern = Pattern::kCircle;
  return sc;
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

TEST_CASE("the relay counts each run's iterations on from the last, on the job's clock") {
  std::vector<IterationSummary> heard;
  const IterationCallback to = [&](const IterationSummary& it) {
    heard.push_back(it);
    return true;
  };
  ProgressRelay relay(to);
  const IterationCallback job = relay.callback();
  auto report = [&](const char* phase, int iteration, double best_J) {
    IterationSummary it = IterationSummary::of_phase(phase, iteration, best_J, 1e6);
    job(it);
  };
  report("nlp", 0, NAN);
  report("nlp", 7, 900);  // an Ipopt solve ends at iteration 7
  report("nlp", 0, NAN);  // the next starts again at 0: the job is at 7
  report("nlp", 5, 950);  // the job's 12th; a worse run's best is not the job's
  report("sca", 5, NAN);  // an SCA step at its subproblem's last iteration
  Plan plan;
  plan.evaluation.feasible = true;
  plan.energy_J = 880;
  relay.finish(plan);
  REQUIRE(heard.size() == 6);
  const int iterations[] = {0, 7, 7, 12, 12, 12};
  const double best[] = {NAN, 900, 900, 900, 900, 880};
  for (std::size_t i = 0; i < heard.size(); ++i) {
    CAPTURE(i);
    CHECK(heard[i].iteration == iterations[i]);
    CHECK(heard[i].elapsed_s < 1e6);  // the relay's clock, not the run's
    if (std::isnan(best[i]))
      CHECK(std::isnan(heard[i].best_energy_J));
    else
      CHECK(heard[i].best_energy_J == best[i]);
  }
  check_monotone(heard);
  CHECK(heard.back().phase == "done");
}

TEST_CASE("a transit's best energy is a probed plan's before its end, never rising, and ends "
          "at the plan's") {
  const Scenario sc = chain_flight(1.4e9, 0);
  Plan plan;
  const std::vector<IterationSummary> reports = reports_of(sc, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  check_monotone(reports);
  std::size_t first = 0;
  while (first < reports.size() && std::isnan(reports[first].best_energy_J)) ++first;
  REQUIRE(first + 1 < reports.size());  // known before the last report
  for (std::size_t i = first; i + 1 < reports.size(); ++i) {
    CAPTURE(i);
    // The energy of a probed iterate, not Ipopt's objective (which adds the data penalty).
    bool probed = false;
    for (std::size_t j = 0; j <= i; ++j) probed |= reports[j].energy_J == reports[i].best_energy_J;
    CHECK(probed);
  }
  check_ends_at_plan(reports, plan);
  const Evaluation recheck =
      evaluate(sc.buoys, sc.wind, sc.params, boundary_of(std::get<TransitMission>(sc.mission)),
               plan.trajectory, plan.schedule);
  CHECK(recheck.feasible);
  CHECK(recheck.energy_J == doctest::Approx(plan.energy_J).epsilon(1e-12));
}

TEST_CASE("an sca transit counts the Ipopt iterations of all its subproblems, never going back") {
  Plan plan;
  const std::vector<IterationSummary> reports =
      reports_of(chain_flight(2e8, 0, Method::kSca), &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  check_monotone(reports);
  check_ends_at_plan(reports, plan);
  // Every Ipopt solve reports its iterations 0..n: n + 1 callbacks for n iterations.
  CHECK(reports.back().iteration <= plan.summary.inner_iterations);
  CHECK(reports.back().iteration >= plan.summary.inner_iterations - plan.summary.ipopt_solves);
}

TEST_CASE("a cyclical solve's best energy is a mission's, falls while its lap is refined, and "
          "ends at the plan's") {
  const Scenario sc = ten_circles(6e9);
  Plan plan;
  const std::vector<IterationSummary> reports = reports_of(sc, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  check_monotone(reports);
  std::size_t first_lap = 0;  // the first report of the lap's refinement
  while (first_lap < reports.size() && reports[first_lap].phase != "nlp") ++first_lap;
  REQUIRE(first_lap < reports.size());
  for (std::size_t i = first_lap; i < reports.size(); ++i) {
    CAPTURE(i);
    REQUIRE(std::isfinite(reports[i].best_energy_J));  // the pattern lap's, at least
    CHECK(reports[i].best_energy_J > 0.5 * plan.energy_J);  // one of 10 laps is a tenth
  }
  // The refinement's probed laps, ten times over, lower it before the end.
  REQUIRE(reports.size() >= 2);
  CHECK(reports[reports.size() - 2].best_energy_J < reports[first_lap].best_energy_J);
  check_ends_at_plan(reports, plan);
}

TEST_CASE("a cyclical search over M reports no lap of its coarse ranking grid: its best ends "
          "at the plan's") {
  // The search refines its candidates on a coarse grid, whose laps are about 0.1 % below the
  // nominal grid's (measured: 21.90 kJ there, the plan 21.94 kJ): another grid's energies.
  Scenario sc = chain_flight(1.5e9, 0);
  sc.mission = CyclicalMission{};
  std::get<CyclicalMission>(sc.mission).pattern = Pattern::kCircle;
  Plan plan;
  const std::vector<IterationSummary> reports = reports_of(sc, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  REQUIRE(plan.cyclical);
  REQUIRE(plan.cyclical->sweep.size() > 1);  // a search over M
  check_monotone(reports);
  check_ends_at_plan(reports, plan);
}

TEST_CASE("a tour names each leg in the phase, counts over all of them, and has no best energy "
          "before its end") {
  Scenario sc = chain_flight(0, 0);  // a loiter between two transit legs, one collecting
  sc.buoys = {{"far", Vec2(1500, 700), 1.2e9}, {"near", Vec2(600, 50), 5e7}};
  sc.mission = TourMission{};
  std::get<TourMission>(sc.mission).end = Vec2(2500, 0);
  Plan plan;
  const std::vector<IterationSummary> reports = reports_of(sc, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  REQUIRE(plan.legs.size() == 3);
  check_monotone(reports);
  std::set<std::string> legs;
  for (std::size_t i = 0; i + 1 < reports.size(); ++i) {
    const std::string& phase = reports[i].phase;
    CAPTURE(phase);
    CHECK(std::isnan(reports[i].best_energy_J));  // its legs and the legs so far are not plans
    if (phase == "tour") continue;                // between legs
    REQUIRE(phase.rfind("leg ", 0) == 0);
    legs.insert(phase.substr(0, phase.find(' ', 4)));
  }
  CHECK(legs == std::set<std::string>{"leg 1/3", "leg 2/3", "leg 3/3"});
  check_ends_at_plan(reports, plan);
}

TEST_CASE("a cyclical mission with a start names its entry leg, and has no best energy before "
          "its end") {
  // Laps without their entry are not a whole plan: their total would end below the plan's.
  Scenario sc = ten_circles(3e9);
  std::get<CyclicalMission>(sc.mission).start = Vec2(-900, 400);
  Plan plan;
  const std::vector<IterationSummary> reports = reports_of(sc, &plan);
  REQUIRE(plan.status == PlanStatus::kOptimal);
  REQUIRE(plan.cyclical);
  REQUIRE(plan.cyclical->entry);
  check_monotone(reports);
  bool entry_named = false;
  for (std::size_t i = 0; i + 1 < reports.size(); ++i) {
    CAPTURE(reports[i].phase);
    CHECK(std::isnan(reports[i].best_energy_J));
    entry_named = entry_named || reports[i].phase.rfind("entry ", 0) == 0;
  }
  CHECK(entry_named);
  check_ends_at_plan(reports, plan);
  CHECK(plan.energy_J > plan.cyclical->laps * plan.evaluation.energy_J);  // the entry's too
}
