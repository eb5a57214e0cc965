#include "api/scenario_document.h"

#include <string>

#include "api/mission_json.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "solver/evaluate.h"
#include "solver/solve.h"

namespace buoyplan::api {
namespace {

Json solver_json(const SolverOptions& s) {
  Json risk = {{"samples", s.risk.samples}, {"seed", s.risk.seed}};
  if (s.risk.max_probability) risk["max_probability"] = *s.risk.max_probability;
  return {{"method", to_string(s.method)},
          {"max_iterations", s.max_iterations},
          {"time_limit_s", s.time_limit_s},
          {"sca_tolerance", s.sca_tolerance},
          {"max_slots", s.max_slots},
          {"risk", std::move(risk)}};
}

PlanStatus status_named(const Field& f) {
  for (PlanStatus s : {PlanStatus::kOptimal, PlanStatus::kFeasible, PlanStatus::kInfeasible,
                       PlanStatus::kTimeLimit, PlanStatus::kCancelled, PlanStatus::kFailed})
    if (f.value && f.value->is_string() && f.value->get<std::string>() == to_string(s)) return s;
  throw InvalidInput({{f.at.to_string(), "must be a plan status"}});
}

// Leg i of the flight: one pass (a loiter's one lap) cut out of the joined trajectory at its
// first point, on its own slot; its schedule's columns are its buoys'.
Leg read_leg(JsonReader& r, const Field& f, const FlownPlan& flight, const Scenario& tour) {
  Leg leg;
  assign_if(r.string(member(f, "kind"), Presence::kRequired), leg.name);
  assign_if(r.integer(member(f, "laps"), kAtLeastOne, Presence::kRequired), leg.laps);
  assign_if(r.integer(member(f, "first_point"), kNonNegative, Presence::kRequired),
            leg.first_point);
  int last_point = leg.first_point;
  assign_if(r.integer(member(f, "last_point"), kNonNegative, Presence::kRequired), last_point);
  assign_if(r.number(member(f, "slot_s"), kPositive, Presence::kRequired), leg.trajectory.slot_s);
  const Field buoys = member(f, "buoys");
  if (r.array(buoys, Presence::kRequired))
    for (std::size_t k = 0; k < buoys.value->size(); ++k) {
      const Field b = element(buoys, k);
      Buoy buoy;
      assign_if(r.string(member(b, "id"), Presence::kRequired), buoy.id);
      assign_if(r.vec2(member(b, "position"), Presence::kRequired), buoy.position);
      assign_if(r.number(member(b, "data_bits"), kNonNegative, Presence::kRequired),
                buoy.data_bits);
      leg.buoys.push_back(buoy);
    }
  leg.shape = read_lap_shape(r, member(f, "shape"));
  const Trajectory& t = flight.trajectory;
  const int slots = (last_point - leg.first_point) / std::max(leg.laps, 1);
  if (!r.ok() || slots < 1 || leg.first_point + slots >= static_cast<int>(t.q.size())) {
    r.fail(f.at / "last_point", "must lie after first_point, within the trajectory");
    return leg;
  }
  Trajectory& own = leg.trajectory;
  own.q.assign(t.q.begin() + leg.first_point, t.q.begin() + leg.first_point + slots + 1);
  own.v.assign(t.v.begin() + leg.first_point, t.v.begin() + leg.first_point + slots + 1);
  own.a.assign(t.a.begin() + leg.first_point, t.a.begin() + leg.first_point + slots);
  leg.schedule.tau = Eigen::MatrixXd::Zero(slots, static_cast<Eigen::Index>(leg.buoys.size()));
  for (std::size_t j = 0; j < leg.buoys.size(); ++j)
    for (std::size_t k = 0; k < tour.buoys.size(); ++k)
      if (tour.buoys[k].id == leg.buoys[j].id)
        leg.schedule.tau.col(j) = flight.schedule.tau.block(leg.first_point, k, slots, 1);
  Boundary boundary;
  boundary.closed = leg.name == "loiter";
  leg.evaluation =
      evaluate(leg.buoys, tour.wind, tour.params, boundary, leg.trajectory, leg.schedule);
  return leg;
}

}  // namespace

Json scenario_to_json(const Scenario& s) {
  Json wind = {{"velocity", vec2_json(s.wind)}};
  if (s.wind_uncertainty) wind["uncertainty"] = wind_uncertainty_json(*s.wind_uncertainty);
  return {{"buoys", buoys_json(s.buoys)},
          {"wind", std::move(wind)},
          {"mission", mission_json(s.mission).echo(s)},
          {"params", params_json(s.params)},
          {"solver", solver_json(s.solver)}};
}

namespace {

// A cyclical plan's own part: its laps and shape; its totals are those of laps x the lap
// (and the entry, which a loiter has none of), re-evaluated.
void read_cyclical_result(JsonReader& r, const Field& root, const Scenario& sc,
                          const FlownPlan& flight, Plan& plan) {
  CyclicalResult c;
  assign_if(r.integer(member(root, "laps"), kAtLeastOne, Presence::kRequired), c.laps);
  if (const auto shape = read_lap_shape(r, member(member(root, "initial"), "shape"))) c.shape = *shape;
  r.throw_if_failed();
  const MissionEvaluation whole = evaluate_mission(sc, flight);
  c.mission = whole.total;
  plan.evaluation = whole.main;
  plan.energy_J = whole.total.energy_J;
  plan.cyclical = c;
}

}  // namespace

Plan plan_from_json(const Json& document, const Scenario& sc) {
  const Field root{&document, Pointer()};
  Plan plan;
  plan.status = status_named(member(root, "status"));
  if (const Field message = member(root, "message"); message.value && message.value->is_string())
    plan.message = message.value->get<std::string>();
  plan.params = sc.params;
  // A plan with nothing to fly (a failed or stopped solve's) has no trajectory to read.
  const Field points = member(root, "trajectory");
  if (points.value && points.value->is_array() && points.value->empty()) return plan;
  JsonReader r;
  const FlownPlan flight = parse_plan(document, sc.buoys.size());
  plan.trajectory = flight.trajectory;
  plan.schedule = flight.schedule;
  if (std::holds_alternative<CyclicalMission>(sc.mission)) {
    read_cyclical_result(r, root, sc, flight, plan);
    return plan;
  }
  const Field legs = member(root, "legs");
  if (r.array(legs))
    for (std::size_t i = 0; i < legs.value->size(); ++i)
      plan.legs.push_back(read_leg(r, element(legs, i), flight, sc));
  r.throw_if_failed();
  if (check_shapes(plan.trajectory, plan.schedule, sc.buoys.size()).empty()) {
    plan.evaluation = evaluate_mission(sc, flight).total;
    plan.energy_J = plan.evaluation.energy_J;
  }
  return plan;
}

}  // namespace buoyplan::api
