// Unit tests of service/http/formats: content negotiation and the formats of a plan.
#include "tests/service/helpers.h"

TEST_CASE("Accept picks the best format offered, nothing acceptable is nullopt") {
  CHECK(negotiate("") == ResultFormat::kJson);
  CHECK(negotiate("*/*") == ResultFormat::kJson);
  CHECK(negotiate("text/csv") == ResultFormat::kCsv);
  CHECK(negotiate("application/json;q=0.5, image/svg+xml") == ResultFormat::kSvg);
  CHECK(negotiate("application/geo+json, */*;q=0.1") == ResultFormat::kGeoJson);
  CHECK(!negotiate("application/xml"));
  CHECK(!negotiate("text/csv;q=0"));
  CHECK(format_from_name("SVG") == ResultFormat::kSvg);
  CHECK(!format_from_name("pdf"));
}

// Issue 21: result.geojson of a plan with no trajectory was 200, a LineString of no positions.
TEST_CASE("every format but json of a plan with nothing to fly is 422 nothing-to-fly") {
  const std::string plan =
      R"({"status": "failed", "message": "failed (not proven infeasible): no lap",
          "energy_J": null, "trajectory": [], "schedule": [], "buoys": [],
          "origin": {"lat": 54.3, "lon": 10.1}})";
  for (const buoyplan::api::OutputFormat& f : buoyplan::api::output_formats()) {
    CAPTURE(std::string(f.name));
    const ResultFormat format(f);
    if (format.is_plan_document()) {
      CHECK(render_result(format, plan).body == plan);
      continue;
    }
    try {
      render_result(format, plan);
      FAIL("rendered");
    } catch (const ProblemError& e) {
      CHECK(e.code == ProblemCode::kNothingToFly);
      CHECK(problem_info(e.code).status == 422);
      REQUIRE(e.errors.size() == 1);
      CHECK(e.errors[0].pointer == "/trajectory");
      CHECK(e.detail.find("no lap") != std::string::npos);
    }
  }
}
