#include "api/kml.h"

#include <cmath>

#include "api/airframe.h"
#include "api/fleet_plan.h"
#include "api/geo_output.h"
#include "api/plan_view.h"
#include "api/text.h"

namespace buoyplan::api {
namespace {

constexpr int kDegreeDecimals = 7;  // as every format writes them (geo_output.h)

std::string element(const std::string& name, const std::string& text) {
  return "<" + name + ">" + escape_xml(text) + "</" + name + ">";
}

std::string coordinate(const GeoFrame& frame, const Vec2& q, double altitude_m) {
  const LatLon p = output_lat_lon(frame, q);
  return fixed_number(p.lon, kDegreeDecimals) + "," + fixed_number(p.lat, kDegreeDecimals) + "," +
         shortest_number(altitude_m);
}

std::string leg_name(const PlanLeg& leg, std::size_t index) {
  std::string name = "leg " + std::to_string(index) + ": " + leg.kind;
  if (leg.laps > 1) name += ", drawn once, flown " + std::to_string(leg.laps) + " times";
  return name;
}

// When the leg is flown, all its laps (KML 2.2, 9.16): empty without a start time.
std::string time_span(const PlanView& view, std::size_t index) {
  if (!view.start_time) return "";
  const UtcTime start = later(*view.start_time, view.leg_start_s(index));
  return "<TimeSpan>" + element("begin", rfc3339(start)) +
         element("end", rfc3339(later(start, view.leg_flown_s(index)))) + "</TimeSpan>";
}

std::string leg_placemark(const GeoFrame& frame, const PlanView& view, std::size_t index,
                          const std::string& style = "path") {
  const PlanLeg& leg = view.legs[index];
  std::string coordinates;
  for (const PlanPoint& p : leg.points)
    if (std::isfinite(p.x) && std::isfinite(p.y))
      coordinates += coordinate(frame, Vec2(p.x, p.y), view.params.altitude_m) + " ";
  const double duration = leg.points.empty() ? 0 : leg.points.back().t;
  return "<Placemark>" + element("name", leg_name(leg, index)) +
         element("description", fixed_number(duration, 1) + " s per flight of the leg, " +
                                    std::to_string(leg.points.size()) + " points") +
         time_span(view, index) +
         "<styleUrl>#" + style + "</styleUrl><LineString><tessellate>1</tessellate>"
         "<altitudeMode>relativeToGround</altitudeMode><coordinates>" +
         coordinates + "</coordinates></LineString></Placemark>\n";
}

std::string data(const std::string& name, double value) {
  return "<Data name=\"" + escape_xml(name) + "\">" + element("value", shortest_number(value)) +
         "</Data>";
}

std::string buoy_placemark(const GeoFrame& frame, const PlanBuoy& buoy,
                           const std::string& style = "buoy") {
  return "<Placemark>" + element("name", buoy.id) +
         element("description", fixed_number(buoy.data_bits / 1e6, 1) + " Mbit to collect, " +
                                    fixed_number(buoy.collected_bits / 1e6, 1) + " Mbit planned") +
         "<styleUrl>#" + style + "</styleUrl><ExtendedData>" + data("data_bits", buoy.data_bits) +
         data("collected_bits", buoy.collected_bits) + "</ExtendedData><Point><coordinates>" +
         coordinate(frame, buoy.position, 0) + "</coordinates></Point></Placemark>\n";
}

std::string description(const PlanView& view) {
  std::string text = "status " + view.status + ", energy " + fixed_number(view.energy_J / 1e3, 2) +
                     " kJ, altitude " + shortest_number(view.params.altitude_m) +
                     " m above the sea";
  if (view.laps > 0) text += ", " + std::to_string(view.laps) + " laps";
  for (const std::string& warning : airframe_warnings(view.params)) text += ". Warning: " + warning;
  return element("description", text);
}

constexpr const char* kStyles =
    "<Style id=\"path\"><LineStyle><color>ff0080ff</color><width>3</width></LineStyle>"
    "</Style>\n<Style id=\"buoy\"><IconStyle><color>ffff8000</color></IconStyle></Style>\n";

// ---------------------------------------------------------------------------------------
// A fleet: a Folder per aircraft, its track and its buoys in its own colour.

// "#4e79a7" as KML writes a colour: alpha, blue, green, red.
std::string kml_colour(const std::string& rgb) {
  return "ff" + rgb.substr(5, 2) + rgb.substr(3, 2) + rgb.substr(1, 2);
}

std::string aircraft_styles(const FleetView& fleet) {
  std::string out;
  for (std::size_t i = 0; i < fleet.aircraft.size(); ++i) {
    const std::string colour = kml_colour(aircraft_colour(i));
    out += "<Style id=\"uav" + std::to_string(i) + "\"><LineStyle><color>" + colour +
           "</color><width>3</width></LineStyle><IconStyle><color>" + colour +
           "</color></IconStyle></Style>\n";
  }
  return out;
}

std::string aircraft_description(const FleetFlight& a) {
  std::string text = fixed_number(a.energy_J / 1e3, 2) + " kJ of its " +
                     fixed_number(a.battery_J / 1e3, 2) + " kJ battery, " +
                     fixed_number(a.duration_s, 1) + " s";
  if (!a.within_battery) text += ", OVER ITS BATTERY";
  if (!a.plan) text += ": " + a.message;
  return element("description", text);
}

// Its legs and its buoys; an aircraft with nothing to fly is a placemark where it stays.
std::string aircraft_folder(const GeoFrame& frame, const FleetView& fleet, std::size_t i) {
  const FleetFlight& a = fleet.aircraft[i];
  const std::string style = "uav" + std::to_string(i);
  std::string out = "<Folder>" + element("name", a.uav) + aircraft_description(a) + "\n";
  if (a.plan)
    for (std::size_t leg = 0; leg < a.plan->legs.size(); ++leg)
      out += leg_placemark(frame, *a.plan, leg, style);
  else if (a.start)
    out += "<Placemark>" + element("name", a.uav + " stays at its launch point") + "<styleUrl>#" +
           style + "</styleUrl><Point><coordinates>" + coordinate(frame, *a.start, 0) +
           "</coordinates></Point></Placemark>\n";
  for (const PlanBuoy& buoy : fleet.totals.buoys)
    if (fleet.served_by(buoy.id) == i) out += buoy_placemark(frame, buoy, style);
  return out + "</Folder>\n";
}

std::string fleet_description(const FleetView& fleet) {
  return element("description", "status " + fleet.totals.status + ", " +
                                    std::to_string(fleet.aircraft.size()) + " aircraft, energy " +
                                    fixed_number(fleet.totals.energy_J / 1e3, 2) +
                                    " kJ, last home after " +
                                    fixed_number(fleet.totals.duration_s, 1) + " s");
}

}  // namespace

std::string render_kml(const nlohmann::json& plan) {
  const PlanView view = read_plan_view(plan);
  const GeoFrame frame = plan_frame(view, "kml");
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>" +
      element("name", "buoyplan: " + view.status) + description(view) + "\n" + kStyles +
      "<Folder>" + element("name", "flight path") + "\n";
  for (std::size_t leg = 0; leg < view.legs.size(); ++leg) out += leg_placemark(frame, view, leg);
  out += "</Folder>\n<Folder>" + element("name", "buoys") + "\n";
  for (const PlanBuoy& buoy : view.buoys) out += buoy_placemark(frame, buoy);
  return out + "</Folder>\n</Document>\n</kml>\n";
}

std::string render_fleet_kml(const nlohmann::json& plan) {
  const FleetView fleet = read_fleet_view(plan);
  const GeoFrame frame = plan_frame(fleet.totals, "kml");
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>" +
      element("name", "buoyplan fleet: " + fleet.totals.status) + fleet_description(fleet) +
      "\n" + kStyles + aircraft_styles(fleet);
  for (std::size_t i = 0; i < fleet.aircraft.size(); ++i) out += aircraft_folder(frame, fleet, i);
  std::string unserved;
  for (const PlanBuoy& buoy : fleet.totals.buoys)
    if (fleet.served_by(buoy.id) == std::string::npos) unserved += buoy_placemark(frame, buoy);
  if (!unserved.empty())
    out += "<Folder>" + element("name", "buoys no aircraft serves") + "\n" + unserved + "</Folder>\n";
  return out + "</Document>\n</kml>\n";
}

}  // namespace buoyplan::api
