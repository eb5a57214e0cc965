// Unit tests of service/exec/child_protocol: what the parent and its children tell each other.
#include "tests/service/helpers.h"
#include "solver/options.h"

TEST_CASE("progress lines are read back, anything else is not progress") {
  const auto p =
      parse_progress_line(R"({"best_energy_J":null,"elapsed_s":0.5,"iteration":3,"phase":"nlp"})");
  REQUIRE(p);
  CHECK(p->phase == "nlp");
  CHECK(p->iteration == 3);
  CHECK(!p->best_energy_J);
  CHECK(!parse_progress_line("error: internal: boom"));
  CHECK(!parse_progress_line("{\"iteration\": 1}"));
}

// The child writes what the parent reads: one function each, both in child_protocol.
TEST_CASE("a progress line the child writes is read back whole by the parent") {
  const auto read = parse_progress_line(
      progress_line(buoyplan::IterationSummary::of_phase("leg 2/3 nlp", 17, 1234.5, 0.25)));
  REQUIRE(read);
  CHECK(read->phase == "leg 2/3 nlp");
  CHECK(read->iteration == 17);
  CHECK(read->best_energy_J == 1234.5);
  CHECK(read->elapsed_s == 0.25);
  // No best yet (NaN): the line says null, and the parent keeps none.
  const auto early = parse_progress_line(progress_line(buoyplan::IterationSummary::of_phase(
      "benchmark", 0, buoyplan::IterationSummary::kUnknown, 0)));
  REQUIRE(early);
  CHECK(!early->best_energy_J);
}

// Without max_json_values in its argument the child applied the default count (16 per
// buoy), and accepted a scenario the server's --max-json-values refuses for POST /v1/jobs.
TEST_CASE("the evaluate child refuses a scenario over the server's --max-json-values") {
  AdmissionLimits limits;
  limits.max_json_values = 40;
  const std::string scenario = R"({"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 1e6},
      {"id": "b2", "position": [100, 0], "data_bits": 1e6},
      {"id": "b3", "position": [200, 0], "data_bits": 1e6}],
      "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}})";
  REQUIRE(code_of([&] { parse_scenario_body(scenario, limits); }) ==
          ProblemCode::kValidationFailed);
  std::istringstream in(R"({"scenario": )" + scenario + R"(, "plan": {}})");
  std::ostringstream out;
  const std::vector<std::string> argv = evaluate_child_argv(limits);  // as the server runs it
  CHECK(evaluate_request_command({argv.begin() + 2, argv.end()}, in, out) == 0);
  const Json problem = Json::parse(out.str())["problem"];
  CHECK(problem["code"] == "validation-failed");
  bool named = false;
  for (const Json& error : problem["errors"])
    named = named ||
            (error["pointer"].get<std::string>().rfind("/scenario", 0) == 0 &&
             error["message"].get<std::string>().find("--max-json-values") != std::string::npos);
  CHECK_MESSAGE(named, problem.dump());
}
