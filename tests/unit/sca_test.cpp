// The SCA loop (the paper's method): its upper bound never rises, and with the flight time
// inside each subproblem it lands near the exact NLP's energy.
#include <doctest/doctest.h>

#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::chain_flight;

TEST_CASE("sca's bound never rises, and its free flight time lands near nlp's energy") {
  const Plan sca = solve(chain_flight(2e8, 0, Method::kSca));
  const Plan nlp = solve(chain_flight(2e8, 0, Method::kNlp));
  REQUIRE(sca.evaluation.feasible);
  REQUIRE(nlp.evaluation.feasible);
  const std::vector<IterationSummary>& steps = sca.summary.records;
  REQUIRE(steps.size() >= 2);
  for (std::size_t i = 1; i < steps.size(); ++i) {
    if (steps[i].iteration <= steps[i - 1].iteration) continue;  // a new grid: a new run
    INFO("SCA step " << steps[i].iteration);
    CHECK(steps[i].objective <= steps[i - 1].objective);
    CHECK(steps[i].objective >= steps[i].energy_J * (1 - 1e-9));  // an upper bound
  }
  CHECK(sca.energy_J <= nlp.energy_J * 1.02);
  CHECK(sca.energy_J >= nlp.energy_J * 0.98);
}
