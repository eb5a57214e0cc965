// The time of a plan's risk (issue 24's budget: 1 000 draws of the 6 Gbit 8-shape plan in at
// most 1 s on one core). Solves examples/cyclical_6G_wind10_M15_eight.json, gives it the
// issue's uncertainty (std_mps 2, gusts 1 m/s over 5 s), and times measure_risk on this one
// thread. Prints one JSON line; no threshold: `make bench` records the figure.
// Usage: risk_bench [DRAWS [GUST_STD_MPS]] (defaults 1000 and 1).
#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "solver/risk.h"
#include "solver/solve.h"

using namespace buoyplan;

int main(int argc, char** argv) {
  const std::string path = BUOYPLAN_SOURCE_DIR "/examples/cyclical_6G_wind10_M15_eight_risk.json";
  const int samples = argc > 1 ? std::stoi(argv[1]) : 1000;
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  const Scenario sc = api::parse_scenario(api::parse_json_text(text.str()));
  const Plan plan = solve(sc);
  RiskOptions opt = sc.solver.risk;
  opt.samples = samples;
  const std::clock_t cpu_start = std::clock();
  const auto start = std::chrono::steady_clock::now();
  const std::optional<Risk> risk = measure_risk(sc, flown_plan(plan), opt);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // On a shared machine the wall time counts the other processes' turns too.
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  std::cout << nlohmann::json{{"scenario", path},
                              {"plan_status", to_string(plan.status)},
                              {"draws", samples},
                              {"seconds", seconds},
                              {"cpu_seconds", cpu_seconds},
                              {"ms_per_draw", 1e3 * seconds / samples},
                              {"risk", api::risk_to_json(*risk)}}
                   .dump()
            << "\n";
}
