// Unit tests of service/http/problem: problem documents.
#include "tests/service/helpers.h"

TEST_CASE("problem documents come from one table of distinct codes") {
  std::set<std::string> slugs;
  for (const ProblemInfo& p : problem_table()) {
    CHECK(slugs.insert(p.slug).second);
    CHECK(p.status >= 400);
  }
  ProblemError e(ProblemCode::kValidationFailed, "2 problems",
                 {{"/buoys/0/position", "", "must be an array of 2 numbers"},
                  {"", "wait", "must be a number"}});
  const Json j = problem_json(e, "/v1/jobs", "r1");
  CHECK(j["type"] == "urn:buoyplan:problem:validation-failed");
  CHECK(j["status"] == 422);
  CHECK(j["errors"][0]["pointer"] == "/buoys/0/position");
  CHECK(j["errors"][1]["parameter"] == "wait");
  CHECK(!j["errors"][1].contains("pointer"));
}

TEST_CASE("a problem document reads back as its problem; an unknown code does not") {
  ProblemError e(ProblemCode::kValidationFailed, "2 problems",
                 {{"/plan/schedule", "", "needs one row per slot"}, {"", "wait", "a number"}});
  const std::optional<ProblemError> back = problem_from_json(problem_json(e, "/v1/evaluate", ""));
  REQUIRE(back);
  CHECK(back->code == ProblemCode::kValidationFailed);
  CHECK(back->detail == "2 problems");
  REQUIRE(back->errors.size() == 2);
  CHECK(back->errors[0].pointer == "/plan/schedule");
  CHECK(back->errors[1].parameter == "wait");
  CHECK(back->errors[1].message == "a number");
  CHECK(!problem_from_json(Json{{"code", "no-such-code"}}));
}
