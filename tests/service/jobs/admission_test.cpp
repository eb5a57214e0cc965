// Unit tests of service/jobs/admission: admission: the server's limits, the streaming pass,
// estimates, strings.
#include "tests/service/helpers.h"

TEST_CASE("admission names the server's limits at their pointers, with other errors") {
  Json s = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 1e11}],
                           "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}})");
  AdmissionLimits limits;
  limits.max_slots = 1000;
  try {
    admit_scenario(s, limits);
    FAIL("too many slots admitted");
  } catch (const ProblemError& e) {
    CHECK(e.code == ProblemCode::kValidationFailed);
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "/buoys");
  }
  s["buoys"][0]["data_bits"] = 2e8;
  s["solver"]["time_limit_s"] = 1000;
  s["buoys"][0]["position"] = "here";
  try {
    admit_scenario(s, limits, "/scenario");
    FAIL("bad scenario admitted");
  } catch (const ProblemError& e) {
    std::set<std::string> pointers;
    for (const FieldError& x : e.errors) pointers.insert(x.pointer);
    CHECK(pointers.count("/scenario/solver/time_limit_s"));
    CHECK(pointers.count("/scenario/buoys/0/position"));
  }
  s["solver"].erase("time_limit_s");
  s["buoys"][0]["position"] = {0, 0};
  limits.job_time_limit_s = 30;  // below the solver's default of 60 s: made explicit
  const AdmittedScenario ok = admit_scenario(s, limits);
  CHECK(Json::parse(ok.canonical)["solver"]["time_limit_s"] == 30.0);
  CHECK(ok.hash == fingerprint(ok.canonical));
}

// The richest valid scenario of n buoys: every field given, every position as {lat, lon}.
Json richest_scenario(int n) {
  Json params = Json::object();
  for (const buoyplan::ParameterField& f : buoyplan::parameter_fields())
    params[f.name] = buoyplan::Parameters{}.*f.member;
  const buoyplan::SolverOptions solver;
  Json s = {{"origin", {{"lat", 54.0}, {"lon", 10.0}}},
            {"start_time", "2026-12-21T12:00:00Z"},
            {"wind", {{"velocity", {1, 0}}}},
            {"mission",
             {{"type", "transit"},
              {"start", {{"lat", 54.0}, {"lon", 9.99}}},
              {"end", {{"lat", 54.0}, {"lon", 10.01}}},
              {"duration_s", 200},
              {"start_velocity", {20, 0}},
              {"end_velocity", {20, 0}}}},
            {"params", params},
            {"solver",
             {{"method", "nlp"},
              {"max_iterations", solver.max_iterations},
              {"time_limit_s", 30},
              {"sca_tolerance", solver.sca_tolerance},
              {"max_slots", 5000}}}};
  for (int i = 0; i < n; ++i)
    s["buoys"].push_back({{"id", "buoy-" + std::to_string(i)},
                          {"position", {{"lat", 54.0}, {"lon", 10.0 + 1e-5 * i}}},
                          {"data_bits", 1e3}});
  return s;
}

TEST_CASE("the streaming pass passes every valid scenario, the richest of max_buoys too") {
  AdmissionLimits limits;
  limits.max_slots = 5000;
  const Json rich = richest_scenario(limits.max_buoys);
  REQUIRE(buoyplan::api::read_scenario(rich).errors.empty());
  CHECK(parse_scenario_body(rich.dump(), limits) == rich);
  int examples = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(BUOYPLAN_SOURCE_DIR) + "/examples")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream file(entry.path());
    const std::string text((std::istreambuf_iterator<char>(file)),
                           std::istreambuf_iterator<char>());
    CAPTURE(entry.path());
    CHECK(parse_scenario_body(text, limits) == parse_body(text));
    ++examples;
  }
  CHECK(examples >= 20);
}

TEST_CASE("the streaming pass refuses long arrays and too many values at their pointers") {
  AdmissionLimits limits;
  limits.max_buoys = 3;
  const auto refusal = [&](const std::string& text) -> std::optional<ProblemError> {
    try {
      parse_scenario_body(text, limits);
    } catch (const ProblemError& e) {
      return e;
    }
    return std::nullopt;
  };
  const std::string buoy = R"({"position": [0, 0], "data_bits": 1})";
  const auto four_buoys = refusal(R"({"buoys": [)" + buoy + "," + buoy + "," + buoy + "," + buoy +
                                  R"(], "mission": {"type": "cyclical"}})");
  REQUIRE(four_buoys);
  CHECK(four_buoys->code == ProblemCode::kValidationFailed);
  REQUIRE(four_buoys->errors.size() == 1);
  CHECK(four_buoys->errors[0].pointer == "/buoys");
  CHECK(four_buoys->errors[0].message ==
        "holds 4 buoys; this server accepts at most 3 (--max-buoys)");
  const auto long_position = refusal(R"({"buoys": [{"position": [0, 0, 0, 0]}]})");
  REQUIRE(long_position);
  CHECK(long_position->errors[0].pointer == "/buoys/0/position");
  // A position of 2 numbers passes with max_buoys 1: arrays of 2 are always allowed.
  limits.max_buoys = 1;
  CHECK_NOTHROW(parse_scenario_body(R"({"buoys": [{"position": [0, 0]}]})", limits));
  limits.max_json_values = 20;
  CHECK(json_values_limit(limits) == 20);
  const auto many = refusal(R"({"buoys": [], "notes": {"a": {"k1": 1, "k2": 2, "k3": 3,
                             "k4": 4, "k5": 5, "k6": 6, "k7": 7, "k8": 8, "k9": 9}}})");
  REQUIRE(many);
  CHECK(many->errors[0].pointer == "/notes/a");
  const std::string unclosed = R"({"notes": [[], [], [], [], [], [], [], [], [], [], [], [])";
  const auto malformed = refusal(unclosed);
  REQUIRE(malformed);
  CHECK(malformed->code == ProblemCode::kMalformedJson);
  try {
    parse_body(unclosed);
    FAIL("malformed JSON parsed");
  } catch (const ProblemError& e) {  // the same answer as without the streaming pass
    CHECK(e.detail == malformed->detail);
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].message == malformed->errors[0].message);
  }
  limits.max_json_values = 0;
  CHECK(json_values_limit(limits) == 16 + 256);
}

TEST_CASE("admission estimates on the parsed scenario: far-apart buoys and GPS positions") {
  AdmissionLimits limits;
  const Json far = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 1e9},
                                             {"position": [1e6, 0], "data_bits": 1e9}],
                                   "mission": {"type": "cyclical"}})");
  try {
    admit_scenario(far, limits);
    FAIL("a lap of 3142 km admitted");
  } catch (const ProblemError& e) {
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "/buoys");
  }
  // About 2.2 km apart, given as lat/lon: 0.5 s slots at v_max need some 45 of them.
  const Json gps = Json::parse(R"({"origin": {"lat": 54.0, "lon": 10.0},
      "buoys": [{"position": [0, 0], "data_bits": 1e6}],
      "mission": {"type": "transit", "start": {"lat": 53.99, "lon": 10.0},
                  "end": {"lat": 54.01, "lon": 10.0}}})");
  limits.max_slots = 40;
  CHECK_THROWS_AS(admit_scenario(gps, limits), ProblemError);
  limits.max_slots = 60;
  CHECK(admit_scenario(gps, limits).scenario);
}

TEST_CASE("strings of a scenario are capped, and named at their pointers") {
  Json s = Json::parse(R"({"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 1e6}],
                           "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}})");
  AdmissionLimits limits;
  CHECK(admit_scenario(s, limits).scenario);
  s["buoys"][0]["id"] = std::string(65, 'x');
  s[std::string(100000, 'k')] = 1;
  try {
    admit_scenario(s, limits);
    FAIL("a 65-character id admitted");
  } catch (const ProblemError& e) {
    CHECK(e.code == ProblemCode::kValidationFailed);
    REQUIRE(e.errors.size() == 2);
    std::set<std::string> pointers;
    std::size_t longest = 0;
    for (const FieldError& x : e.errors) {
      pointers.insert(x.pointer);
      longest = std::max(longest, x.pointer.size() + x.message.size());
    }
    CHECK(pointers.count("/buoys/0/id"));
    CHECK(pointers.count(""));
    CHECK(longest < 200);  // no error repeats the 100 000-character key
  }
}
