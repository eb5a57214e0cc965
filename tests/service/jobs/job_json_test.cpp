// Unit tests of service/jobs/job_json: the progress line a child writes, read back.
#include "tests/service/helpers.h"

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
