#include "api/plan_view.h"

#include <cmath>
#include <limits>

#include "api/scenario_json.h"

namespace buoyplan::api {
namespace {

constexpr Presence kRequired = Presence::kRequired;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number_or_nan(const Json* value) {
  return value && value->is_number() ? value->get<double>() : kNaN;
}

double number_member(const Field& object, const char* key) {
  return number_or_nan(member(object, key).value);
}

std::vector<double> numbers(JsonReader& r, const Field& f) {
  std::vector<double> xs;
  if (!r.array(f)) return xs;
  for (const Json& x : *f.value) xs.push_back(number_or_nan(&x));
  return xs;
}

PlanPoint read_point(JsonReader& r, const Field& f) {
  if (!r.object(f, kRequired)) return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  return {number_member(f, "t"),  number_member(f, "x"),  number_member(f, "y"),
          number_member(f, "vx"), number_member(f, "vy"), number_member(f, "ax"),
          number_member(f, "ay")};
}

std::vector<PlanPoint> read_points(JsonReader& r, const Field& f) {
  std::vector<PlanPoint> points;
  if (!r.array(f, kRequired)) return points;
  for (std::size_t n = 0; n < f.value->size(); ++n) points.push_back(read_point(r, element(f, n)));
  return points;
}

std::vector<std::vector<double>> read_rows(JsonReader& r, const Field& f) {
  std::vector<std::vector<double>> rows;
  if (!r.array(f)) return rows;
  for (std::size_t n = 0; n < f.value->size(); ++n) rows.push_back(numbers(r, element(f, n)));
  return rows;
}

PlanLeg read_leg(JsonReader& r, const Field& f) {
  PlanLeg leg;
  if (!r.object(f, kRequired)) return leg;
  leg.points = read_points(r, member(f, "trajectory"));
  leg.tau_s = read_rows(r, member(f, "schedule"));
  leg.power_W = numbers(r, member(f, "power_W"));
  return leg;
}

std::vector<PlanLeg> read_legs(JsonReader& r, const Field& plan) {
  const Field legs = member(plan, "legs");
  if (!legs.value) return {read_leg(r, plan)};
  std::vector<PlanLeg> out;
  if (r.array(legs))
    for (std::size_t i = 0; i < legs.value->size(); ++i) out.push_back(read_leg(r, element(legs, i)));
  return out;
}

PlanBuoy read_buoy(JsonReader& r, const Field& f, std::size_t index, double collected_bits) {
  PlanBuoy buoy;
  buoy.id = "b" + std::to_string(index + 1);
  buoy.collected_bits = collected_bits;
  if (!r.object(f, kRequired)) return buoy;
  assign_if(r.string(member(f, "id")), buoy.id);
  assign_if(r.vec2(member(f, "position"), kRequired), buoy.position);
  buoy.data_bits = number_member(f, "data_bits");
  return buoy;
}

std::vector<PlanBuoy> read_buoys(JsonReader& r, const Field& plan) {
  const std::vector<double> collected = numbers(r, member(plan, "collected_bits"));
  const Field buoys = member(plan, "buoys");
  std::vector<PlanBuoy> out;
  if (!r.array(buoys, kRequired)) return out;
  for (std::size_t k = 0; k < buoys.value->size(); ++k)
    out.push_back(read_buoy(r, element(buoys, k), k, k < collected.size() ? collected[k] : kNaN));
  return out;
}

}  // namespace

double PlanPoint::airspeed() const { return std::hypot(vx, vy); }

PlanView read_plan_view(const Json& plan) {
  JsonReader r;
  PlanView view;
  const Field root{&plan, Pointer()};
  if (r.object(root, kRequired)) {
    view.status = r.string(member(root, "status")).value_or("unknown");
    view.energy_J = number_member(root, "energy_J");
    view.duration_s = number_member(root, "duration_s");
    view.slot_s = number_member(root, "slot_s");
    view.benchmark_energy_J = number_member(member(root, "benchmark"), "energy_J");
    view.wind = r.vec2(member(member(root, "wind"), "velocity")).value_or(Vec2::Zero());
    view.legs = read_legs(r, root);
    view.buoys = read_buoys(r, root);
    view.origin = read_lat_lon(r, member(root, "origin"));
  }
  r.throw_if_failed();
  return view;
}

}  // namespace buoyplan::api
