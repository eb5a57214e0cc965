// Unit tests of service/exec/evaluate_request: the evaluate child's answer.
#include "tests/service/helpers.h"

TEST_CASE("evaluate-request (the server's child) answers as the handler, limits included") {
  AdmissionLimits limits;
  limits.max_buoys = 7;
  limits.max_slots = 1234;
  limits.job_time_limit_s = 0.1 + 0.2;  // not a short decimal: must come back exactly
  limits.max_memory_bytes = 3.5e9;
  limits.max_string_chars = 20;
  limits.max_risk_samples = 321;
  const AdmissionLimits back = limits_from_json(Json::parse(limits_json(limits).dump()));
  CHECK(back.max_buoys == 7);
  CHECK(back.max_slots == 1234);
  CHECK(back.max_laps == limits.max_laps);
  CHECK(back.job_time_limit_s == limits.job_time_limit_s);
  CHECK(back.max_memory_bytes == limits.max_memory_bytes);
  CHECK(back.max_string_chars == 20);
  CHECK(back.max_risk_samples == 321);

  const std::string body = R"({"scenario": {"buoys": [{"id": "b1", "position": [0, 0],
      "data_bits": 1e6}], "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}},
      "plan": {"slot_s": 0.5, "schedule": [[0.5], [0.5]], "trajectory": [
        {"t": 0, "x": -600, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
        {"t": 0.5, "x": -585, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
        {"t": 1.0, "x": -570, "y": 0, "vx": 30, "vy": 0}]}})";
  const auto answer = [&](const std::string& text) {
    std::istringstream in(text);
    std::ostringstream out;
    CHECK(evaluate_request_command({limits_json(limits).dump()}, in, out) == 0);
    return Json::parse(out.str());
  };
  CHECK(answer(body)["evaluation"] == evaluate_request(parse_body(body), limits));
  const Json bad = answer(R"({"scenario": {"buoys": []}})");
  CHECK(bad["problem"]["code"] == "validation-failed");
  CHECK(problem_from_json(bad["problem"])->errors.size() >= 2);  // /scenario/buoys, /plan
  CHECK(answer("{")["problem"]["code"] == "malformed-json");
}
