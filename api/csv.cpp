#include "api/csv.h"

#include <cmath>
#include <optional>
#include <vector>

#include "api/geo_output.h"
#include "api/plan_view.h"
#include "api/text.h"

namespace buoyplan::api {
namespace {

constexpr const char* kLineEnd = "\r\n";

// A field with a comma, quote or line break is quoted, its quotes doubled (RFC 4180 2.6-7).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

double at_or_nan(const std::vector<double>& xs, std::size_t i) {
  return i < xs.size() ? xs[i] : std::nan("");
}

void append_row(std::string& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
  out += kLineEnd;
}

std::vector<std::string> header(const PlanView& view, bool with_leg) {
  std::vector<std::string> names;
  if (with_leg) names.insert(names.end(), {"leg", "kind"});
  for (const char* name : {"t", "x", "y", "vx", "vy", "speed", "ax", "ay", "power_W"})
    names.push_back(name);
  for (const PlanBuoy& buoy : view.buoys) names.push_back(csv_field("tau_" + buoy.id));
  if (view.origin) names.insert(names.end(), {"lat", "lon"});
  if (view.start_time) names.push_back("time_utc");
  return names;
}

// The point's degrees as GeoJSON writes them; empty fields for a point without a position.
void append_lat_lon(std::vector<std::string>& fields, const GeoFrame& frame, const PlanPoint& p) {
  const bool placed = std::isfinite(p.x) && std::isfinite(p.y);
  const LatLon q = placed ? output_lat_lon(frame, Vec2(p.x, p.y)) : LatLon{NAN, NAN};
  fields.push_back(shortest_number(q.lat));
  fields.push_back(shortest_number(q.lon));
}

// The clock time of point n of leg l, in its first flight; empty when its t is null.
std::string time_utc(UtcTime start, const PlanView& view, std::size_t l, std::size_t n) {
  const double t = view.legs[l].points[n].t;
  return std::isfinite(t) ? rfc3339(later(start, view.leg_start_s(l) + t)) : "";
}

std::vector<std::string> slot_row(const PlanLeg& leg, std::size_t n, std::size_t num_buoys) {
  const PlanPoint& p = leg.points[n];
  std::vector<std::string> fields;
  for (double x : {p.t, p.x, p.y, p.vx, p.vy, p.airspeed(), p.ax, p.ay, at_or_nan(leg.power_W, n)})
    fields.push_back(shortest_number(x));
  const std::vector<double> no_row;
  const std::vector<double>& tau = n < leg.tau_s.size() ? leg.tau_s[n] : no_row;
  for (std::size_t k = 0; k < num_buoys; ++k) fields.push_back(shortest_number(at_or_nan(tau, k)));
  return fields;
}

}  // namespace

std::string render_csv(const nlohmann::json& plan) {
  const PlanView view = read_plan_view(plan);
  const bool with_leg = view.legs.size() > 1;
  const std::optional<GeoFrame> frame =
      view.origin ? std::optional<GeoFrame>(GeoFrame(*view.origin)) : std::nullopt;
  std::string out;
  append_row(out, header(view, with_leg));
  for (std::size_t l = 0; l < view.legs.size(); ++l) {
    for (std::size_t n = 0; n < view.legs[l].num_slots(); ++n) {
      std::vector<std::string> fields = slot_row(view.legs[l], n, view.buoys.size());
      if (with_leg)
        fields.insert(fields.begin(), {std::to_string(l), csv_field(view.legs[l].kind)});
      if (frame) append_lat_lon(fields, *frame, view.legs[l].points[n]);
      if (view.start_time) fields.push_back(time_utc(*view.start_time, view, l, n));
      append_row(out, fields);
    }
  }
  return out;
}

}  // namespace buoyplan::api
