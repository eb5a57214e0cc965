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

// For each column of a leg's schedule, the plan buoy it belongs to (npos: none). A leg
// without its own "buoys" has the plan's, in order.
std::vector<std::size_t> column_owners(JsonReader& r, const Field& leg,
                                       const std::vector<PlanBuoy>& buoys) {
  std::vector<std::size_t> owners;
  const Field own = member(leg, "buoys");
  if (!own.value) {
    for (std::size_t k = 0; k < buoys.size(); ++k) owners.push_back(k);
    return owners;
  }
  if (!r.array(own)) return owners;
  for (std::size_t j = 0; j < own.value->size(); ++j) {
    const auto id = r.string(member(element(own, j), "id"));
    std::size_t owner = std::string::npos;
    for (std::size_t k = 0; k < buoys.size() && id; ++k)
      if (buoys[k].id == *id) owner = k;
    owners.push_back(owner);
  }
  return owners;
}

// Rows of the plan's width: a leg's own columns moved to their buoys, 0 for the others.
std::vector<std::vector<double>> read_rows(JsonReader& r, const Field& leg,
                                           const std::vector<PlanBuoy>& buoys) {
  std::vector<std::vector<double>> rows;
  const Field f = member(leg, "schedule");
  if (!r.array(f)) return rows;
  const std::vector<std::size_t> owners = column_owners(r, leg, buoys);
  const double absent = member(leg, "buoys").value ? 0.0 : kNaN;
  for (std::size_t n = 0; n < f.value->size(); ++n) {
    const std::vector<double> own = numbers(r, element(f, n));
    std::vector<double> row(buoys.size(), absent);
    for (std::size_t j = 0; j < own.size() && j < owners.size(); ++j)
      if (owners[j] < row.size()) row[owners[j]] = own[j];
    rows.push_back(std::move(row));
  }
  return rows;
}

// What a leg says of itself: kind, laps, slot and the figures of one flight of it.
PlanLeg read_leg_figures(JsonReader& r, const Field& f, const char* default_kind,
                         double default_slot_s) {
  PlanLeg leg;
  leg.kind = default_kind;
  if (!r.object(f, kRequired)) return leg;
  assign_if(r.string(member(f, "kind")), leg.kind);
  assign_if(r.integer(member(f, "laps"), kAtLeastOne), leg.laps);
  const double slot_s = number_member(f, "slot_s");
  leg.slot_s = std::isfinite(slot_s) ? slot_s : default_slot_s;
  // A cyclical plan's lap is read from the plan, whose own figures are the mission's.
  const Field figures = member(f, "lap").value ? member(f, "lap") : f;
  leg.energy_J = number_member(figures, "energy_J");
  leg.duration_s = number_member(figures, "duration_s");
  return leg;
}

PlanLeg read_leg(JsonReader& r, const Field& f, const std::vector<PlanBuoy>& buoys,
                 const char* default_kind, double default_slot_s) {
  PlanLeg leg = read_leg_figures(r, f, default_kind, default_slot_s);
  if (!f.value || !f.value->is_object()) return leg;
  leg.points = read_points(r, member(f, "trajectory"));
  leg.tau_s = read_rows(r, f, buoys);
  leg.power_W = numbers(r, member(f, "power_W"));
  return leg;
}

template <class T>
std::vector<T> slice(const std::vector<T>& xs, std::size_t from, std::size_t to) {
  if (to > xs.size()) return {};
  return std::vector<T>(xs.begin() + from, xs.begin() + to);
}

// A tour's leg: its own figures, and one lap of its points [first_point, last_point] of the
// whole flight, t counted from the leg's start (as every leg's). A flight with no
// trajectory (a failed solve's) gives its legs no points.
PlanLeg read_tour_leg(JsonReader& r, const Field& f, const PlanLeg& flight) {
  PlanLeg leg = read_leg_figures(r, f, "leg", kNaN);
  const auto first = r.integer(member(f, "first_point"), kNonNegative, kRequired);
  const auto last = r.integer(member(f, "last_point"), kNonNegative, kRequired);
  if (!first || !last || flight.points.empty()) return leg;
  const auto from = static_cast<std::size_t>(*first), to = static_cast<std::size_t>(*last);
  if (to < from || to >= flight.points.size()) {
    r.fail(member(f, "last_point").at, "must be a point of the trajectory (< " +
                                           std::to_string(flight.points.size()) +
                                           "), at or after first_point");
    return leg;
  }
  const std::size_t lap_end = from + (to - from) / static_cast<std::size_t>(leg.laps);
  leg.points = slice(flight.points, from, lap_end + 1);
  for (PlanPoint& p : leg.points) p.t -= flight.points[from].t;
  leg.tau_s = slice(flight.tau_s, from, lap_end);
  leg.power_W = slice(flight.power_W, from, lap_end);
  return leg;
}

// A tour's "legs", parts of its one flight; else a cyclical plan's "entry" and lap, or a
// transit's one flight.
std::vector<PlanLeg> read_legs(JsonReader& r, const Field& plan,
                               const std::vector<PlanBuoy>& buoys) {
  const double slot_s = number_member(plan, "slot_s");
  const Field legs = member(plan, "legs"), entry = member(plan, "entry");
  std::vector<PlanLeg> out;
  if (legs.value) {
    const PlanLeg flight = read_leg(r, plan, buoys, "flight", slot_s);
    if (r.array(legs))
      for (std::size_t i = 0; i < legs.value->size(); ++i)
        out.push_back(read_tour_leg(r, element(legs, i), flight));
    return out;
  }
  if (entry.value) out.push_back(read_leg(r, entry, buoys, "entry", slot_s));
  out.push_back(read_leg(r, plan, buoys, member(plan, "laps").value ? "lap" : "flight", slot_s));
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

// The buoys of `plan`, with the collected_bits of `figures` (the plan, or its lap).
std::vector<PlanBuoy> read_buoys(JsonReader& r, const Field& figures, const Field& plan) {
  const std::vector<double> collected = numbers(r, member(figures, "collected_bits"));
  const Field buoys = member(plan, "buoys");
  std::vector<PlanBuoy> out;
  if (!r.array(buoys, kRequired)) return out;
  for (std::size_t k = 0; k < buoys.value->size(); ++k)
    out.push_back(read_buoy(r, element(buoys, k), k, k < collected.size() ? collected[k] : kNaN));
  return out;
}

std::optional<PlanRisk> read_risk(JsonReader& r, const Field& plan) {
  const Field risk = member(plan, "risk");
  if (!r.object(risk)) return std::nullopt;
  const Field any = member(member(risk, "probability"), "any");
  PlanRisk out;
  out.any = number_member(any, "value");
  const std::vector<double> ci95 = numbers(r, member(any, "ci95"));
  out.any_low = ci95.size() == 2 ? ci95[0] : kNaN;
  out.any_high = ci95.size() == 2 ? ci95[1] : kNaN;
  out.energy_p95_J = number_member(member(risk, "energy_J"), "p95");
  assign_if(r.integer(member(risk, "samples"), kAtLeastOne), out.samples);
  const Json* fresh = member(risk, "out_of_sample").value;
  out.out_of_sample = fresh && fresh->is_boolean() && fresh->get<bool>();
  return out;
}

}  // namespace

double PlanPoint::airspeed() const { return std::hypot(vx, vy); }

double PlanView::leg_flown_s(std::size_t i) const {
  const PlanLeg& leg = legs[i];
  const bool timed = !leg.points.empty() && std::isfinite(leg.points.back().t);
  return timed ? leg.laps * leg.points.back().t : 0;
}

double PlanView::leg_start_s(std::size_t i) const {
  double start = 0;
  for (std::size_t l = 0; l < i && l < legs.size(); ++l) start += leg_flown_s(l);
  return start;
}

PlanView read_plan_view(const Json& plan) {
  JsonReader r;
  PlanView view;
  const Field root{&plan, Pointer()};
  if (r.object(root, kRequired)) {
    view.status = r.string(member(root, "status")).value_or("unknown");
    view.energy_J = number_member(root, "energy_J");
    // A cyclical plan's figures per lap are under "lap": its trajectory is one lap.
    const Field lap = member(root, "lap");
    view.duration_s = number_member(lap.value ? lap : root, "duration_s");
    view.benchmark_energy_J = number_member(member(root, "benchmark"), "energy_J");
    assign_if(r.integer(member(root, "laps"), kAtLeastOne), view.laps);
    view.wind = r.vec2(member(member(root, "wind"), "velocity")).value_or(Vec2::Zero());
    for (const ParameterField& field : parameter_fields())
      assign_if(r.number(member(member(root, "params"), field.name), field.range),
                view.params.*field.member);
    view.buoys = read_buoys(r, lap.value ? lap : root, root);
    view.legs = read_legs(r, root, view.buoys);
    view.origin = read_lat_lon(r, member(root, "origin"));
    const Field start_time = member(root, "start_time");
    view.start_time = read_utc_time(r, start_time);
    view.risk = read_risk(r, root);
    if (view.start_time && !view.legs.empty())
      require_end_writable(
          r, start_time, *view.start_time,
          view.leg_start_s(view.legs.size() - 1) + view.leg_flown_s(view.legs.size() - 1));
  }
  r.throw_if_failed();
  return view;
}

FlightView read_flight_view(const Json& flight) {
  JsonReader r;
  FlightView view;
  view.leg.kind = "flown";
  const Field root{&flight, Pointer()};
  if (r.object(root, kRequired)) {
    view.leg.points = read_points(r, member(root, "trajectory"));
    view.leg.energy_J = number_member(root, "energy_J");
    view.leg.duration_s = number_member(root, "duration_s");
    const Field wind = member(root, "wind");
    view.wind = r.vec2(member(wind, "mean")).value_or(Vec2::Zero());
    view.wind_source = r.string(member(wind, "source")).value_or("unknown");
    const Field buoys = member(root, "buoys");
    if (r.array(buoys))
      for (std::size_t k = 0; k < buoys.value->size(); ++k)
        view.collected_bits.push_back(number_member(element(buoys, k), "collected_bits"));
    const Field outcome = member(root, "outcome");
    if (r.object(outcome)) {
      view.failed = false;
      for (const char* failure : {"data_shortfall", "envelope", "battery"}) {
        const Json* hit = member(outcome, failure).value;
        view.failed = view.failed || !hit || !hit->is_boolean() || hit->get<bool>();
      }
    }
    const Field breaches = member(root, "breaches");
    if (r.array(breaches))
      for (std::size_t i = 0; i < breaches.value->size(); ++i) {
        const Field b = element(breaches, i);
        const std::optional<int> steps = r.integer(member(b, "steps"));
        view.breaches.push_back(r.string(member(b, "kind")).value_or("breach") + " " +
                                std::to_string(steps.value_or(0)) + " steps");
      }
  }
  r.throw_if_failed();
  return view;
}

}  // namespace buoyplan::api
