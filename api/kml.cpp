#include "api/kml.h"

#include <cmath>

#include "api/airframe.h"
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

std::string leg_placemark(const GeoFrame& frame, const PlanView& view, std::size_t index) {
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
         "<styleUrl>#path</styleUrl><LineString><tessellate>1</tessellate>"
         "<altitudeMode>relativeToGround</altitudeMode><coordinates>" +
         coordinates + "</coordinates></LineString></Placemark>\n";
}

std::string data(const std::string& name, double value) {
  return "<Data name=\"" + escape_xml(name) + "\">" + element("value", shortest_number(value)) +
         "</Data>";
}

std::string buoy_placemark(const GeoFrame& frame, const PlanBuoy& buoy) {
  return "<Placemark>" + element("name", buoy.id) +
         element("description", fixed_number(buoy.data_bits / 1e6, 1) + " Mbit to collect, " +
                                    fixed_number(buoy.collected_bits / 1e6, 1) + " Mbit planned") +
         "<styleUrl>#buoy</styleUrl><ExtendedData>" + data("data_bits", buoy.data_bits) +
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

}  // namespace buoyplan::api
