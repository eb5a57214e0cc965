#include "api/plan_json.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "api/airframe.h"
#include "api/mission_json.h"
#include "api/scenario_json.h"
#include "solver/evaluate.h"

namespace buoyplan::api {

Json vec2_json(const Vec2& v) {
  return Json::array({number_or_null(v.x()), number_or_null(v.y())});
}

Json numbers_json(const std::vector<double>& xs) {
  Json out = Json::array();
  for (double x : xs) out.push_back(number_or_null(x));
  return out;
}

namespace {

Json violations_json(const Violations& v, bool feasible) {
  return {
      {"position_dynamics_m", number_or_null(v.position_dynamics_m)},
      {"velocity_dynamics_mps", number_or_null(v.velocity_dynamics_mps)},
      {"min_airspeed_mps", number_or_null(v.min_airspeed_mps)},
      {"max_airspeed_mps", number_or_null(v.max_airspeed_mps)},
      {"max_acceleration_mps2", number_or_null(v.max_acceleration_mps2)},
      {"tdma_s", number_or_null(v.tdma_s)},
      {"negative_tau_s", number_or_null(v.negative_tau_s)},
      {"throughput_bits", number_or_null(v.throughput_bits)},
      {"throughput_relative", number_or_null(v.throughput_relative)},
      {"boundary_m", number_or_null(v.boundary_m)},
      {"boundary_mps", number_or_null(v.boundary_mps)},
      {"worst_scaled", number_or_null(worst_scaled_violation(v, Tolerances{}))},
      {"feasible", feasible},
  };
}

Json benchmark_json(const BenchmarkResult& b) {
  return {{"feasible", b.feasible},
          {"energy_J", number_or_null(b.energy_J)},
          {"airspeed", number_or_null(b.airspeed_mps)},
          {"ground_speed", number_or_null(b.ground_speed_mps)},
          {"duration_s", number_or_null(b.duration_s)},
          {"capacity_bits", number_or_null(b.capacity_bits)},
          {"message", b.message}};
}

// The bound that proves an infeasible plan so (plan.h): which, and by how much.
Json infeasibility_json(const InfeasibilityBound& b) {
  return {{"bound", b.bound},
          {"unit", b.unit},
          {"needed", number_or_null(b.needed)},
          {"limit", number_or_null(b.limit)}};
}

Json record_json(const IterationSummary& r) {
  return {{"iteration", r.iteration},
          {"objective", number_or_null(r.objective)},
          {"infeasibility", number_or_null(r.infeasibility)},
          {"energy_J", number_or_null(r.energy_J)},
          {"elapsed_s", number_or_null(r.elapsed_s)}};
}

Json summary_json(const Summary& s) {
  Json records = Json::array();
  for (const IterationSummary& r : s.records) records.push_back(record_json(r));
  return {{"method", to_string(s.method)},
          {"termination", to_string(s.termination)},
          {"message", s.message},
          {"raw_status", s.raw_status},
          {"iterations", s.iterations},
          {"inner_iterations", s.inner_iterations},
          {"ipopt_solves", s.ipopt_solves},
          {"wall_s", number_or_null(s.wall_s)},
          {"energy_history", numbers_json(s.energy_history)},
          {"records", std::move(records)}};
}

Json wind_json(const Scenario& scenario) {
  Json wind = {{"velocity", vec2_json(scenario.wind)}};
  if (scenario.wind_uncertainty)
    wind["uncertainty"] = wind_uncertainty_json(*scenario.wind_uncertainty);
  return wind;
}

Json probability_json(const Probability& p) {
  return {{"value", number_or_null(p.value)},
          {"ci95", Json::array({number_or_null(p.ci95_low), number_or_null(p.ci95_high)})}};
}

Json spread_json(const Spread& s) {
  return {{"mean", number_or_null(s.mean)},
          {"p50", number_or_null(s.p50)},
          {"p95", number_or_null(s.p95)},
          {"max", number_or_null(s.max)}};
}

// A plan with nothing to fly has no energy, duration or lower bound, the mission's or a
// lap's, and no slot length: the evaluator's 0 J of no trajectory would read as a free
// flight (issue 21: a failed job showed energy_J 0.0).
void without_figures(Json& plan) {
  for (Json* figures : {&plan, plan.contains("lap") ? &plan["lap"] : nullptr}) {
    if (!figures) continue;
    for (const char* key : {"energy_J", "duration_s", "lower_bound_J"})
      if (figures->contains(key)) (*figures)[key] = nullptr;
  }
  plan.erase("slot_s");
}

}  // namespace

namespace {

bool all_finite(const Trajectory& t) {
  if (t.v.size() != t.q.size() || (!t.uniform() && t.t.size() != t.q.size())) return false;
  if (!std::all_of(t.t.begin(), t.t.end(), [](double x) { return std::isfinite(x); })) return false;
  if (t.uniform() && !std::isfinite(t.slot_s)) return false;
  for (const std::vector<Vec2>* vs : {&t.q, &t.v, &t.a})
    for (const Vec2& v : *vs)
      if (!v.allFinite()) return false;
  return true;
}

}  // namespace

// Points n = 0..N+1. The last point starts no slot, so its acceleration is written as 0.
// A trajectory with a number that is not finite (a failed solve's) is no trajectory: it is
// written as [], so every point a reader gets is finite (the schema says number).
Json trajectory_json(const Trajectory& t) {
  Json points = Json::array();
  if (!all_finite(t)) return points;
  for (std::size_t n = 0; n < t.q.size(); ++n) {
    const Vec2 v = n < t.v.size() ? t.v[n] : Vec2(NAN, NAN);
    const Vec2 a = n < t.a.size() ? t.a[n] : Vec2::Zero();
    points.push_back({{"t", number_or_null(t.time_at(n))},
                      {"x", number_or_null(t.q[n].x())},
                      {"y", number_or_null(t.q[n].y())},
                      {"vx", number_or_null(v.x())},
                      {"vy", number_or_null(v.y())},
                      {"ax", number_or_null(a.x())},
                      {"ay", number_or_null(a.y())}});
  }
  return points;
}

// One row per slot n = 0..N, one entry (seconds) per buoy; [] when one is not finite.
Json schedule_json(const Schedule& s) {
  Json rows = Json::array();
  if (!s.tau.allFinite()) return rows;
  for (Eigen::Index n = 0; n < s.tau.rows(); ++n) {
    Json row = Json::array();
    for (Eigen::Index k = 0; k < s.tau.cols(); ++k) row.push_back(number_or_null(s.tau(n, k)));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json buoys_json(const std::vector<Buoy>& buoys) {
  Json out = Json::array();
  for (const Buoy& b : buoys)
    out.push_back({{"id", b.id},
                   {"position", vec2_json(b.position)},
                   {"data_bits", number_or_null(b.data_bits)}});
  return out;
}

Json shape_json(const LapShape& shape) {
  Json out = {{"pattern", to_string(shape.pattern)},
              {"loops", shape.loops},
              {"radius_m", number_or_null(shape.radius_m)},
              {"center", vec2_json(shape.center)}};
  if (shape.pattern == Pattern::kEight)
    out["orientation_deg"] = number_or_null(shape.orientation_deg);
  return out;
}

// Same names as the scenario's "params" input, so the echo can be fed back as it is; an
// unknown battery stays out, as the input leaves it out.
Json params_json(const Parameters& p) {
  Json out = Json::object();
  for (const ParameterField& field : parameter_fields())
    out[field.name] = number_or_null(p.*field.member);
  if (p.battery_J) out["battery_J"] = number_or_null(*p.battery_J);
  return out;
}

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json evaluation_to_json(const Evaluation& e) {
  return {{"energy_J", number_or_null(e.energy_J)},
          {"collected_bits", numbers_json(e.collected_bits)},
          {"violations", violations_json(e.violations, e.feasible)},
          {"lower_bound_J", number_or_null(e.lower_bound_J)},
          {"duration_s", number_or_null(e.duration_s)},
          {"feasible", e.feasible}};
}

Json mission_evaluation_to_json(const MissionEvaluation& mission, int laps) {
  Json out = evaluation_to_json(mission.total);
  if (laps > 1) {
    out["laps"] = laps;
    out["lap"] = lap_json(mission.main);
  }
  if (mission.entry) out["entry"] = evaluation_to_json(*mission.entry);
  return out;
}

Json risk_to_json(const Risk& risk) {
  const Json battery = risk.battery ? probability_json(*risk.battery) : Json(nullptr);
  return {{"samples", risk.samples},
          {"seed", risk.seed},
          {"out_of_sample", risk.out_of_sample},
          {"probability",
           {{"any", probability_json(risk.any)},
            {"data_shortfall", probability_json(risk.data_shortfall)},
            {"envelope", probability_json(risk.envelope)},
            {"battery", battery}}},
          {"energy_J", spread_json(risk.energy_J)},
          {"duration_s", spread_json(risk.duration_s)},
          {"worst_buoy_fraction",
           {{"p5", number_or_null(risk.worst_fraction_p5)},
            {"min", number_or_null(risk.worst_fraction_min)}}}};
}

Json wind_uncertainty_json(const WindUncertainty& u) {
  Json out = {{"gust_std_mps", number_or_null(u.gust_std_mps)},
              {"gust_time_s", number_or_null(u.gust_time_s)}};
  if (u.ensemble()) {
    out["samples"] = Json::array();
    for (const Vec2& member : u.samples) out["samples"].push_back(vec2_json(member));
  } else {
    out["std_mps"] = vec2_json(u.std_mps);
  }
  return out;
}

Json gap_to_lower_bound(const Evaluation& e) {
  if (!(e.lower_bound_J > 0)) return nullptr;
  return number_or_null(e.energy_J / e.lower_bound_J - 1.0);
}

Json lap_json(const Evaluation& lap) {
  return {{"energy_J", number_or_null(lap.energy_J)},
          {"collected_bits", numbers_json(lap.collected_bits)},
          {"lower_bound_J", number_or_null(lap.lower_bound_J)},
          {"duration_s", number_or_null(lap.duration_s)}};
}

Json plan_to_json(const Plan& plan, const Scenario& scenario,
                  const std::optional<GeoOrigin>& origin,
                  const std::optional<UtcTime>& start_time) {
  Json out = evaluation_to_json(plan.evaluation);
  // A plan states feasibility once, under violations, beside the numbers it rests on.
  out.erase("feasible");
  out["status"] = to_string(plan.status);
  out["message"] = plan.message;
  // Slots that vary (a tour's legs) have no one length: the points' t say it.
  if (plan.trajectory.uniform()) out["slot_s"] = number_or_null(plan.trajectory.slot_s);
  out["trajectory"] = trajectory_json(plan.trajectory);
  out["schedule"] = schedule_json(plan.schedule);
  out["power_W"] = numbers_json(plan.evaluation.power_W);
  out["buoys"] = buoys_json(scenario.buoys);
  out["gap_to_lower_bound"] = gap_to_lower_bound(plan.evaluation);
  out["benchmark"] = benchmark_json(plan.benchmark);
  if (plan.infeasibility) out["infeasibility"] = infeasibility_json(*plan.infeasibility);
  out["solver"] = summary_json(plan.summary);
  out["params"] = params_json(plan.params);
  out["warnings"] = airframe_warnings(plan.params);
  out["wind"] = wind_json(scenario);
  const MissionJson& mission = mission_json(scenario.mission);
  out["mission"] = mission.echo(scenario);
  out["energy_J"] = number_or_null(plan.energy_J);  // the whole mission
  mission.add_result(out, plan);
  if (plan.risk) out["risk"] = risk_to_json(*plan.risk);
  // A fleet flies its parts' trajectories, not one of its own: its figures are theirs.
  if (out["trajectory"].empty() && !plan.fleet) without_figures(out);
  if (origin) out["origin"] = origin_to_json(*origin);
  if (start_time) out["start_time"] = rfc3339(*start_time);
  out["version"] = plan.version;
  return out;
}

Json progress_to_json(const IterationSummary& p) {
  return {{"phase", p.phase},
          {"iteration", p.iteration},
          {"best_energy_J", number_or_null(p.best_energy_J)},
          {"elapsed_s", number_or_null(p.elapsed_s)}};
}

}  // namespace buoyplan::api
