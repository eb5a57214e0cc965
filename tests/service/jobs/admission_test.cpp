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

// The richest valid scenario of n buoys: every field given, every position as {lat, lon},
// the wind's uncertainty an ensemble of the most members.
Json richest_scenario(int n) {
  Json params = Json::object();
  for (const buoyplan::ParameterField& f : buoyplan::parameter_fields())
    params[f.name] = buoyplan::Parameters{}.*f.member;
  params["battery_J"] = 5e5;
  const buoyplan::SolverOptions solver;
  const Json ensemble(buoyplan::kMaxEnsembleMembers, Json::array({1.5, -0.5}));
  Json s = {{"origin", {{"lat", 54.0}, {"lon", 10.0}}},
            {"start_time", "2026-12-21T12:00:00Z"},
            {"wind",
             {{"velocity", {1, 0}},
              {"uncertainty", {{"samples", ensemble}, {"gust_std_mps", 1}, {"gust_time_s", 5}}}}},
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
              {"max_slots", 5000},
              {"risk", {{"samples", 1000}, {"seed", 7}, {"max_probability", 0.01}}}}}};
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
  // A wind ensemble has room for its most members whatever --max-buoys, and no more.
  const auto with_ensemble = [](std::size_t members) {
    const Json samples(members, Json::array({1, 0}));
    return R"({"buoys": [], "wind": {"uncertainty": {"samples": )" + samples.dump() + "}}}";
  };
  CHECK_NOTHROW(parse_scenario_body(with_ensemble(buoyplan::kMaxEnsembleMembers), limits));
  const auto long_ensemble = refusal(with_ensemble(buoyplan::kMaxEnsembleMembers + 1));
  REQUIRE(long_ensemble);
  CHECK(long_ensemble->errors[0].pointer == "/wind/uncertainty/samples");
  CHECK(long_ensemble->errors[0].message == buoyplan::ensemble_size_rule());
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
  CHECK(json_values_limit(limits) == 16 + 256 + 3 * buoyplan::kMaxEnsembleMembers);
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

TEST_CASE(
    "admission refuses more risk draws than --max-risk-samples, and defaults to it when lower") {
  Json s = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 1e6}],
      "wind": {"velocity": [3, 0], "uncertainty": {"std_mps": 2}},
      "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]},
      "solver": {"risk": {"samples": 5000}}})");
  AdmissionLimits limits;
  limits.max_risk_samples = 5000;
  CHECK(admit_scenario(s, limits).scenario->solver.risk.samples == 5000);
  s["solver"]["risk"]["samples"] = 5001;
  s["params"]["battery_J"] = -1;  // named in the same answer
  try {
    admit_scenario(s, limits);
    FAIL("5001 draws admitted");
  } catch (const ProblemError& e) {
    CHECK(e.code == ProblemCode::kValidationFailed);
    REQUIRE(e.errors.size() == 2);
    CHECK(e.errors[0].pointer == "/params/battery_J");
    CHECK(e.errors[1].pointer == "/solver/risk/samples");
    CHECK(e.errors[1].message == "must be <= 5000 (this server's --max-risk-samples)");
  }
  // Below the solver's default of 1000, the server's most is the default, made explicit for
  // the worker: a scenario that states no draws is not refused for the default's.
  limits.max_risk_samples = 300;
  s["solver"].erase("risk");
  s["params"].erase("battery_J");
  const AdmittedScenario admitted = admit_scenario(s, limits);
  CHECK(admitted.scenario->solver.risk.samples == 300);
  CHECK(Json::parse(admitted.canonical)["solver"]["risk"]["samples"] == 300);
}

// The result cache and Idempotency-Keys are keyed by the canonical scenario: two scenarios
// that differ only in how the wind is known, the battery or the risk's draws must not share
// a plan (each plan's risk is measured for its own).
TEST_CASE("the canonical scenario holds issue 24's fields: no two differing in them share a key") {
  const Json base = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 1e6}],
      "wind": {"velocity": [3, 0], "uncertainty": {"std_mps": 2}},
      "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}})");
  const std::vector<std::function<void(Json&)>> changes = {
      [](Json& s) { s["wind"]["uncertainty"]["std_mps"] = 2.5; },
      [](Json& s) {
        s["wind"]["uncertainty"]["std_mps"] = {2, 1};
      },
      [](Json& s) { s["wind"]["uncertainty"]["gust_std_mps"] = 1; },
      [](Json& s) { s["wind"]["uncertainty"]["gust_time_s"] = 8; },
      [](Json& s) {
        s["wind"]["uncertainty"] = {{"samples", {{3, 0}, {4, 1}}}};
      },
      [](Json& s) {
        s["wind"]["uncertainty"] = {{"samples", {{4, 1}, {3, 0}}}};
      },
      [](Json& s) { s["wind"].erase("uncertainty"); },
      [](Json& s) { s["params"]["battery_J"] = 2e5; },
      [](Json& s) { s["solver"]["risk"]["samples"] = 500; },
      [](Json& s) { s["solver"]["risk"]["seed"] = 2; },
      [](Json& s) { s["solver"]["risk"]["max_probability"] = 0.01; },
  };
  std::set<std::string> canonical{admit_scenario(base, {}).canonical};
  std::set<std::uint64_t> hashes{admit_scenario(base, {}).hash};
  for (std::size_t i = 0; i < changes.size(); ++i) {
    CAPTURE(i);
    Json changed = base;
    changes[i](changed);
    const AdmittedScenario admitted = admit_scenario(changed, {});
    CHECK(canonical.insert(admitted.canonical).second);
    CHECK(hashes.insert(admitted.hash).second);
  }
}
