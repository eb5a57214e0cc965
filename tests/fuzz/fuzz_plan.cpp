// libFuzzer target: a plan document read back (api::parse_plan, parse_trajectory,
// parse_schedule), and every plan they accept judged by the evaluator (fixed buoys, wind and
// parameters; the plan's own ends as boundary): numbers no scenario validation has filtered.
// Bad input must end in InvalidInput, never in a crash, a sanitizer report or another
// exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/scenario_json.h"
#include "solver/evaluate.h"

namespace {

using namespace buoyplan;
using api::Json;

// One buoy per schedule column, placed along the x axis: the evaluator needs as many buoys
// as the plan's rows have entries.
std::vector<Buoy> buoys_for(std::size_t count) {
  std::vector<Buoy> buoys(count);
  for (std::size_t k = 0; k < count; ++k) {
    buoys[k].id = "b" + std::to_string(k);
    buoys[k].position = Vec2(100.0 * static_cast<double>(k), 0.0);
    buoys[k].data_bits = 1e8;
  }
  return buoys;
}

std::size_t columns_of(const Json& plan) {
  if (!plan.is_object() || !plan.contains("schedule")) return 1;
  const Json& rows = plan["schedule"];
  return rows.is_array() && !rows.empty() && rows[0].is_array() ? rows[0].size() : 1;
}

void judge(const Json& plan) {
  const std::size_t columns = columns_of(plan);
  if (columns > 64) return;  // admission caps buoys far lower; not the evaluator's business
  const FlownPlan p = api::parse_plan(plan, columns);
  Boundary boundary;
  boundary.start = p.trajectory.q.front();
  boundary.end = p.trajectory.q.back();
  boundary.closed = p.laps > 1;
  evaluate(buoys_for(columns), Vec2(3.0, -1.0), Parameters{}, boundary, p.trajectory, p.schedule);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Json plan;
  try {
    plan = api::parse_json_text(text);
  } catch (const api::InvalidInput&) {
    return 0;
  }
  try {
    api::parse_trajectory(plan);
  } catch (const api::InvalidInput&) {
  }
  try {
    api::parse_schedule(plan);
  } catch (const api::InvalidInput&) {
  }
  try {
    judge(plan);
  } catch (const api::InvalidInput&) {
  }
  return 0;
}
