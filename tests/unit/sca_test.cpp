// The SCA loop (the paper's method): its upper bound never rises, and with the flight time
// inside each subproblem it lands near the exact NLP's energy.
#include <doctest/doctest.h>

#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;
using buoyplan::testing::chain_flight;

namespace {

// Within each run (a new grid starts a new one) the bound falls, and it bounds the energy.
void check_bound_falls(const Plan& sca) {
  const std::vector<IterationSummary>& steps = sca.summary.records;
  REQUIRE(steps.size() >= 2);
  for (std::size_t i = 1; i < steps.size(); ++i) {
    if (steps[i].iteration <= steps[i - 1].iteration) continue;  // a new grid: a new run
    INFO("SCA step " << steps[i].iteration);
    CHECK(steps[i].objective <= steps[i - 1].objective);
    CHECK(steps[i].objective >= steps[i].energy_J * (1 - 1e-9));  // an upper bound
  }
}

}  // namespace

TEST_CASE("sca's bound never rises, and its free flight time lands near nlp's energy") {
  const Plan sca = solve(chain_flight(2e8, 0, Method::kSca));
  const Plan nlp = solve(chain_flight(2e8, 0, Method::kNlp));
  REQUIRE(sca.evaluation.feasible);
  REQUIRE(nlp.evaluation.feasible);
  check_bound_falls(sca);
  CHECK(sca.energy_J <= nlp.energy_J * 1.02);
  CHECK(sca.energy_J >= nlp.energy_J * 0.98);
}

// From the bent line alone sca stalled at 1 Gbit in a path that weaves over the buoy
// (15.20 kJ, 3.9 % above nlp); from the loiter start it circles as nlp does.
TEST_CASE("sca at 1 Gbit ends within 1 % of nlp, its bound falling") {
  const Plan sca = solve(chain_flight(1e9, 0, Method::kSca));
  const Plan nlp = solve(chain_flight(1e9, 0, Method::kNlp));
  REQUIRE(sca.evaluation.feasible);
  REQUIRE(nlp.evaluation.feasible);
  CHECK(sca.energy_J <= nlp.energy_J * 1.01);
  check_bound_falls(sca);
}
