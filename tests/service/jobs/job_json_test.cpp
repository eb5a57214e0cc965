// The job document's progress, as clients (the dashboard's bar, a fleet's children count)
// read it: every number JSON can hold, a number the worker lost written as what it means.
#include <cmath>
#include <limits>

#include "service/jobs/job_json.h"
#include "tests/service/helpers.h"

TEST_CASE("progress: phase, iteration, children; an unknown energy is null, an unknown clock 0") {
  JobProgress p;
  p.phase = "fleet";
  p.iteration = 7;
  p.elapsed_s = 12.5;
  p.best_energy_J = 117153.68;
  p.children = ChildCount{3, 12};
  Json j = progress_to_json(p);
  CHECK(j["phase"] == "fleet");
  CHECK(j["iteration"] == 7);
  CHECK(j["elapsed_s"] == 12.5);
  CHECK(j["best_energy_J"] == 117153.68);
  CHECK(j["children"] == Json{{"done", 3}, {"total", 12}});

  p.best_energy_J = std::numeric_limits<double>::quiet_NaN();
  p.elapsed_s = std::numeric_limits<double>::infinity();
  p.children.reset();
  j = progress_to_json(p);
  CHECK(j["best_energy_J"].is_null());
  CHECK(j["elapsed_s"] == 0.0);  // no time known yet: the job has just started
  CHECK_FALSE(j.contains("children"));
}
