#include "api/svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "api/fleet_plan.h"
#include "api/plan_view.h"
#include "api/text.h"

namespace buoyplan::api {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr const char* kInk = "#222222";
constexpr const char* kMuted = "#666666";
constexpr const char* kGrid = "#e6e6e6";

// ---------------------------------------------------------------------------------------
// Numbers and text.

// A coordinate of the drawing: 1/100 px, trailing zeros dropped.
std::string px(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", std::isfinite(x) ? x : 0.0);
  std::string s = buffer;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

// A number for people: fixed decimals and a typographic minus; "n/a" when unknown.
std::string label(double x, int decimals) {
  if (!std::isfinite(x)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  std::string s = buffer;
  if (s[0] == '-')
    s = s.find_first_not_of("-0.") == std::string::npos ? s.substr(1) : "\u2212" + s.substr(1);
  return s;
}

// ---------------------------------------------------------------------------------------
// Colours.

struct Rgb {
  double r, g, b;
};

std::string hex(const Rgb& c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", static_cast<int>(std::lround(c.r)),
                static_cast<int>(std::lround(c.g)), static_cast<int>(std::lround(c.b)));
  return buffer;
}

// Matplotlib's viridis at 0, 1/8, ..., 1: perceptually uniform, readable in grey.
constexpr std::array<Rgb, 9> kViridis = {{{68, 1, 84},
                                          {71, 45, 123},
                                          {59, 82, 139},
                                          {44, 114, 142},
                                          {33, 145, 140},
                                          {40, 174, 128},
                                          {94, 201, 98},
                                          {173, 220, 48},
                                          {253, 231, 37}}};

std::string viridis(double u) {
  const double s = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0) * (kViridis.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), kViridis.size() - 2);
  const double w = s - static_cast<double>(i);
  const Rgb &a = kViridis[i], &b = kViridis[i + 1];
  return hex({a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)});
}

// One colour per buoy (Tableau 10), apart from viridis' blues and greens where it can be.
constexpr std::array<const char*, 10> kBuoyColours = {"#e15759", "#f28e2b", "#b07aa1", "#4e79a7",
                                                      "#9c755f", "#ff9da7", "#76b7b2", "#edc948",
                                                      "#59a14f", "#bab0ac"};

const char* buoy_colour(std::size_t k) { return kBuoyColours[k % kBuoyColours.size()]; }

// ---------------------------------------------------------------------------------------
// Geometry: data ranges, boxes in pixels, and the linear maps between them.

struct Range {
  double lo = kInfinity, hi = -kInfinity;

  void include(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void include(const Range& other) {
    include(other.lo);
    include(other.hi);
  }
  bool empty() const { return !(lo <= hi); }
  double span() const { return hi - lo; }
  double mid() const { return 0.5 * (lo + hi); }
  // At least min_span wide (a default when empty), then a margin of `fraction` each side.
  Range padded(double fraction, double min_span, double fallback_mid = 0) const {
    const double c = empty() ? fallback_mid : mid();
    const double half = 0.5 * std::max(empty() ? 0.0 : span(), min_span) * (1 + 2 * fraction);
    return {c - half, c + half};
  }
};

struct Box {
  double left, top, width, height;
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

// Data value -> pixel: data.lo at `from`, data.hi at `to`.
struct Scale {
  Range data;
  double from, to;
  double operator()(double v) const { return from + (v - data.lo) / data.span() * (to - from); }
};

// y grows upward in the data and downward on the screen.
struct Axes {
  Box box;
  Scale x, y;
};

Axes axes_for(const Box& box, const Range& x, const Range& y) {
  return {box, {x, box.left, box.right()}, {y, box.bottom(), box.top}};
}

// 1, 2 or 5 times a power of ten, giving about `count` intervals over span.
double nice_step(double span, double count) {
  const double raw = span / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * magnitude >= raw * 0.999) return m * magnitude;
  return 10 * magnitude;
}

// The largest 1, 2 or 5 times a power of ten that is at most x (> 0).
double nice_floor(double x) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {5.0, 2.0})
    if (m * magnitude <= x * 1.000001) return m * magnitude;
  return magnitude;
}

Range snapped(const Range& r, double step) {
  return {std::floor(r.lo / step) * step, std::ceil(r.hi / step) * step};
}

std::vector<double> ticks(const Range& r, double step) {
  std::vector<double> out;
  for (double v = std::ceil(r.lo / step - 1e-9) * step; v <= r.hi + 1e-9 * step; v += step)
    out.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  return out;
}

int decimals_for(double step) {
  return step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

// ---------------------------------------------------------------------------------------
// Elements. Each writer appends one element (or a few) to out.

using Points = std::vector<std::pair<double, double>>;

void line(std::string& out, double x1, double y1, double x2, double y2, const std::string& attrs) {
  out += "<line x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) + "\" y2=\"" + px(y2) +
         "\" " + attrs + "/>\n";
}

void rect(std::string& out, const Box& b, const std::string& attrs) {
  out += "<rect x=\"" + px(b.left) + "\" y=\"" + px(b.top) + "\" width=\"" + px(b.width) +
         "\" height=\"" + px(b.height) + "\" " + attrs + "/>\n";
}

void circle(std::string& out, double x, double y, double r, const std::string& attrs) {
  out += "<circle cx=\"" + px(x) + "\" cy=\"" + px(y) + "\" r=\"" + px(r) + "\" " + attrs + "/>\n";
}

void polyline(std::string& out, const char* element, const Points& points,
              const std::string& attrs) {
  if (points.size() < 2) return;
  out += std::string("<") + element + " points=\"";
  for (const auto& [x, y] : points) out += px(x) + "," + px(y) + " ";
  out.back() = '"';
  out += " " + attrs + "/>\n";
}

// content is plain text: it is escaped here.
void text(std::string& out, double x, double y, const std::string& content,
          const std::string& attrs = "") {
  out += "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" " + attrs + ">" + escape_xml(content) +
         "</text>\n";
}

// Text over a white outline, readable on top of the track and the grid. attrs must not hold
// a fill: the halo and the text each set their own (an attribute twice is not XML).
void halo_text(std::string& out, double x, double y, const std::string& content,
               const std::string& attrs, const char* ink = kInk) {
  text(out, x, y, content,
       attrs + " fill=\"#ffffff\" stroke=\"#ffffff\" stroke-width=\"4\" stroke-linejoin=\"round\"");
  text(out, x, y, content, attrs + " fill=\"" + ink + "\"");
}

void vertical_text(std::string& out, double x, double y, const std::string& content) {
  out += "<text transform=\"translate(" + px(x) + "," + px(y) +
         ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\" fill=\"" + kInk + "\">" +
         escape_xml(content) + "</text>\n";
}

// ---------------------------------------------------------------------------------------
// The page: where each part goes.

// The whole picture fits a 1200 x 900 screen (876 px tall but for many buoys' legend rows).
constexpr double kWidth = 1200;
constexpr double kPlotLeft = 90, kPlotWidth = 960;
constexpr double kMapTop = 104, kMinMapHeight = 240, kMaxMapHeight = 380;
constexpr double kSpeedHeight = 110, kScheduleHeight = 100, kLegendRow = 20;
// Top right, above the map (never on the track): the wind's arrow and words.
constexpr double kWindBoxWidth = 180, kWindBoxHeight = 84;
const Box kWindBox{kWidth - kWindBoxWidth - 20, 10, kWindBoxWidth, kWindBoxHeight};

struct Layout {
  Box map, colour_bar, speed, schedule;
  double legend_top, height;
};

Layout layout_for(double map_height, std::size_t legend_rows) {
  // Each legend row past the first is taken from the map, which keeps the height.
  const double extra_rows = legend_rows > 1 ? static_cast<double>(legend_rows - 1) : 0;
  map_height = std::max(kMinMapHeight, map_height - kLegendRow * extra_rows);
  Layout l;
  l.map = {kPlotLeft, kMapTop, kPlotWidth, map_height};
  l.colour_bar = {l.map.right() + 28, l.map.top + 20, 16, map_height - 40};
  l.speed = {kPlotLeft, l.map.bottom() + 72, kPlotWidth, kSpeedHeight};
  l.legend_top = l.speed.bottom() + 42;
  const double schedule_top = l.legend_top + kLegendRow * (extra_rows + 1) - 4;
  l.schedule = {kPlotLeft, schedule_top, kPlotWidth, kScheduleHeight};
  l.height = l.schedule.bottom() + 52;
  return l;
}

// ---------------------------------------------------------------------------------------
// What is drawn, read from the plan once.

struct Extent {
  Range x, y, time, airspeed;
  // Panel 2 shows the flight's time: leg i starts at leg_start_s[i] and is drawn
  // shown_laps times over, so that a tour's axis ends where its flight does (the subtitle's
  // time). A cyclical plan shows its lap once, as its subtitle says "lap ... x N laps".
  std::vector<double> leg_start_s;
};

double leg_end_s(const PlanLeg& leg) {
  return leg.points.empty() || !std::isfinite(leg.points.back().t) ? 0 : leg.points.back().t;
}

int shown_laps(const PlanView& view, const PlanLeg& leg) {
  return view.laps > 0 ? 1 : std::max(1, leg.laps);
}

Extent extent_of(const PlanView& view) {
  Extent e;
  double start = 0;
  for (const PlanLeg& leg : view.legs) {
    e.leg_start_s.push_back(start);
    for (const PlanPoint& p : leg.points) {
      e.x.include(p.x);
      e.y.include(p.y);
      e.time.include(start + p.t);
      e.airspeed.include(p.airspeed());
    }
    start += leg_end_s(leg) * shown_laps(view, leg);
    e.time.include(start);
  }
  for (const PlanBuoy& b : view.buoys) {
    e.x.include(b.position.x());
    e.y.include(b.position.y());
  }
  return e;
}

// Equal scale in x and y: the ranges grow until both fill the box at the same m per px.
Axes map_axes(const Box& box, const Extent& e) {
  const Range x = e.x.padded(0.06, 50), y = e.y.padded(0.10, 50);
  const double metres_per_px = std::max(x.span() / box.width, y.span() / box.height);
  const double half_w = 0.5 * metres_per_px * box.width, half_h = 0.5 * metres_per_px * box.height;
  return axes_for(box, {x.mid() - half_w, x.mid() + half_w}, {y.mid() - half_h, y.mid() + half_h});
}

// The box height that fits the data's aspect at full width, within limits.
double map_height_for(const Extent& e) {
  const Range x = e.x.padded(0.06, 50), y = e.y.padded(0.10, 50);
  return std::clamp(kPlotWidth * y.span() / x.span(), kMinMapHeight, kMaxMapHeight);
}

// ---------------------------------------------------------------------------------------
// Shared parts of every panel.

void panel_title(std::string& out, const Box& box, const std::string& title) {
  text(out, box.left, box.top - 12, title,
       std::string("font-size=\"14\" font-weight=\"bold\" fill=\"") + kInk + "\"");
}

void frame(std::string& out, const Box& box) {
  rect(out, box, std::string("fill=\"none\" stroke=\"") + kInk + "\" stroke-width=\"1\"");
}

// Where the vertical grid lines of an axis go, and their labels (none: unlabelled).
struct Ticks {
  std::vector<double> at;
  std::vector<std::string> labels;
};

Ticks numeric_ticks(const Range& r, double step) {
  Ticks t;
  t.at = ticks(r, step);
  for (double v : t.at) t.labels.push_back(label(v, decimals_for(step)));
  return t;
}

// Seconds that divide a clock's minutes and hours: 1, 2, 5, 10, 15, 30 s, 1, 2, 5, 10, 15,
// 30 min, 1, 2, 3, 6, 12 h; the first giving at most about `count` intervals over span.
double clock_step(double span, double count) {
  for (double s : {1, 2, 5, 10, 15, 30, 60, 120, 300, 600, 900, 1800, 3600, 7200, 10800, 21600})
    if (s * count >= span * 0.999) return s;
  return 43200;
}

// The time axis of panels 2 and 3, in s of flight; with a start time, lines at whole clock
// steps labelled HH:MM:SS (UTC).
Ticks time_ticks(const Range& r, const std::optional<UtcTime>& start, bool labelled) {
  Ticks t;
  if (!start) {
    t = numeric_ticks(r, nice_step(r.span(), 12));
  } else {
    const double step = clock_step(r.span(), 10);
    for (double clock : ticks({start->unix_s + r.lo, start->unix_s + r.hi}, step)) {
      t.at.push_back(clock - start->unix_s);
      t.labels.push_back(clock_of_day({clock}));
    }
  }
  if (!labelled) t.labels.clear();
  return t;
}

void vertical_grid(std::string& out, const Axes& a, const Ticks& ticks) {
  for (std::size_t i = 0; i < ticks.at.size(); ++i) {
    const double x = a.x(ticks.at[i]);
    line(out, x, a.box.top, x, a.box.bottom(), std::string("stroke=\"") + kGrid + "\"");
    if (i >= ticks.labels.size()) continue;
    line(out, x, a.box.bottom(), x, a.box.bottom() + 5, std::string("stroke=\"") + kInk + "\"");
    text(out, x, a.box.bottom() + 19, ticks.labels[i],
         std::string("font-size=\"12\" text-anchor=\"middle\" fill=\"") + kInk + "\"");
  }
}

void horizontal_grid(std::string& out, const Axes& a, double step, const std::string& unit = "") {
  for (double v : ticks(a.y.data, step)) {
    const double y = a.y(v);
    line(out, a.box.left, y, a.box.right(), y, std::string("stroke=\"") + kGrid + "\"");
    line(out, a.box.left - 5, y, a.box.left, y, std::string("stroke=\"") + kInk + "\"");
    text(out, a.box.left - 8, y + 4, label(v, decimals_for(step)) + unit,
         std::string("font-size=\"12\" text-anchor=\"end\" fill=\"") + kInk + "\"");
  }
}

void x_axis_title(std::string& out, const Box& box, const std::string& title) {
  text(out, box.left + box.width / 2, box.bottom() + 40, title,
       std::string("font-size=\"13\" text-anchor=\"middle\" fill=\"") + kInk + "\"");
}

// ---------------------------------------------------------------------------------------
// Title.

const char* status_colour(const std::string& status) {
  if (status == "optimal" || status == "met") return "#2e7d32";
  if (status == "feasible" || status == "time_limit") return "#b26a00";
  return "#c62828";
}

// "from 090°": the compass direction the wind blows from (docs/model.md, "Wind"), as sailors
// say it.
std::string wind_words(const Vec2& wind) {
  const double speed = wind.norm();
  if (!(speed > 0)) return "calm air";
  const double from = std::fmod(std::atan2(-wind.x(), -wind.y()) * 180 / kPi + 360, 360);
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%03.0f\u00b0", from >= 359.5 ? 0.0 : from);
  return "wind " + label(speed, 1) + " m/s from " + buffer;
}

// "flight 80.2 s · wind 5.0 m/s from 090° · straight-line benchmark 10.73 kJ"
std::string subtitle(const PlanView& view) {
  const std::string duration = label(view.duration_s, 1) + " s";
  std::string s = view.laps > 0
                      ? "lap " + duration + " \u00d7 " + std::to_string(view.laps) + " laps"
                      : "flight " + duration;
  s += " \u00b7 " + wind_words(view.wind);
  if (view.benchmark_energy_J > 0)
    s += " \u00b7 straight-line benchmark " + label(view.benchmark_energy_J / 1e3, 2) + " kJ";
  return s;
}

// "P(any) 48.2 % [45.1, 51.3] · energy p95 9.85 kJ · 1000 draws": the plan's risk as flown.
std::string risk_words(const PlanRisk& r) {
  return "P(any) " + label(100 * r.any, 1) + " % [" + label(100 * r.any_low, 1) + ", " +
         label(100 * r.any_high, 1) + "] \u00b7 energy p95 " + label(r.energy_p95_J / 1e3, 2) +
         " kJ \u00b7 " + std::to_string(r.samples) + (r.out_of_sample ? " fresh draws" : " draws");
}

void draw_title(std::string& out, const PlanView& view, const std::string& title,
                const std::string& subtitle) {
  text(out, kPlotLeft, 40, title,
       std::string("font-size=\"22\" font-weight=\"bold\" fill=\"") + kInk + "\"");
  const double pill_left = kPlotLeft + 14.5 * static_cast<double>(title.size()) + 16;
  const double pill_width = 8.0 * static_cast<double>(view.status.size()) + 22;
  rect(out, {pill_left, 22, pill_width, 24},
       std::string("rx=\"12\" fill=\"") + status_colour(view.status) + "\"");
  text(out, pill_left + pill_width / 2, 39, view.status,
       "font-size=\"13\" font-weight=\"bold\" text-anchor=\"middle\" fill=\"#ffffff\"");
  if (view.risk)
    text(out, pill_left + pill_width + 14, 39, risk_words(*view.risk),
         std::string("id=\"risk\" font-size=\"13\" font-weight=\"bold\" fill=\"") + kInk + "\"");
  text(out, kPlotLeft, 64, subtitle, std::string("font-size=\"13\" fill=\"") + kMuted + "\"");
}

// ---------------------------------------------------------------------------------------
// Panel 1: the map.

void arrowhead(std::string& out, double x, double y, double ux, double uy) {
  polyline(out, "polygon",
           {{x + 6 * ux, y + 6 * uy},
            {x - 5 * ux - 4.5 * uy, y - 5 * uy + 4.5 * ux},
            {x - 5 * ux + 4.5 * uy, y - 5 * uy - 4.5 * ux}},
           std::string("fill=\"#ffffff\" stroke=\"") + kInk + "\" stroke-width=\"1\"");
}

constexpr double kMarkSpacing = 110;  // px of track between arrowheads

// Small arrowheads along the track, pointing the way it is flown. since_last (px) carries
// the spacing on from one leg to the next.
void draw_direction_marks(std::string& out, const Axes& a, const PlanLeg& leg, double& since_last) {
  for (std::size_t n = 0; n + 1 < leg.points.size(); ++n) {
    const double x = a.x(leg.points[n + 1].x), y = a.y(leg.points[n + 1].y);
    const double dx = x - a.x(leg.points[n].x), dy = y - a.y(leg.points[n].y);
    const double length = std::hypot(dx, dy);
    if (!(length > 0)) continue;
    since_last += length;
    if (since_last < kMarkSpacing) continue;
    since_last = 0;
    arrowhead(out, x, y, dx / length, dy / length);
  }
}

void draw_track(std::string& out, const Axes& a, const PlanView& view, const Range& speeds) {
  double since_last_mark = kMarkSpacing / 2;
  for (const PlanLeg& leg : view.legs) {
    Points shadow;
    for (const PlanPoint& p : leg.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) shadow.emplace_back(a.x(p.x), a.y(p.y));
    polyline(out, "polyline", shadow,
             "fill=\"none\" stroke=\"#000000\" stroke-opacity=\"0.25\" stroke-width=\"5.5\" "
             "stroke-linejoin=\"round\" stroke-linecap=\"round\"");
    for (std::size_t n = 0; n + 1 < leg.points.size(); ++n) {
      const PlanPoint &p = leg.points[n], &q = leg.points[n + 1];
      const double speed = 0.5 * (p.airspeed() + q.airspeed());
      line(out, a.x(p.x), a.y(p.y), a.x(q.x), a.y(q.y),
           "stroke=\"" + viridis((speed - speeds.lo) / speeds.span()) +
               "\" stroke-width=\"3.5\" stroke-linecap=\"round\"");
    }
    draw_direction_marks(out, a, leg, since_last_mark);
  }
}

void draw_start_end(std::string& out, const Axes& a, const PlanView& view) {
  if (view.legs.empty() || view.legs.front().points.empty() || view.legs.back().points.empty())
    return;
  const PlanPoint &start = view.legs.front().points.front(), &end = view.legs.back().points.back();
  const std::string outline = std::string("stroke=\"") + kInk + "\" stroke-width=\"2\"";
  const std::string font = "font-size=\"12\" font-weight=\"bold\" text-anchor=\"middle\"";
  // A closed lap ends where it starts: one marker and one label, not two printed on top of
  // each other.
  const bool closed = std::hypot(end.x - start.x, end.y - start.y) < 1.0;
  if (!closed) {
    rect(out, {a.x(end.x) - 6, a.y(end.y) - 6, 12, 12}, "fill=\"" + std::string(kInk) + "\"");
    halo_text(out, a.x(end.x), a.y(end.y) + 24, "end", font);
  }
  circle(out, a.x(start.x), a.y(start.y), 7, "fill=\"#ffffff\" " + outline);
  halo_text(out, a.x(start.x), a.y(start.y) + 24, closed ? "start = end" : "start", font);
}

std::string megabits(double bits) { return label(bits / 1e6, 0) + " Mbit"; }

// Rough width of 12 px sans-serif text: enough to lay labels out.
double text_width(const std::string& s) { return 6.8 * static_cast<double>(s.size()); }

// The track as drawn, in pixels: one polyline per leg.
std::vector<Points> track_pixels(const Axes& a, const PlanView& view) {
  std::vector<Points> legs;
  for (const PlanLeg& leg : view.legs) {
    Points points;
    for (const PlanPoint& p : leg.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) points.emplace_back(a.x(p.x), a.y(p.y));
    legs.push_back(std::move(points));
  }
  return legs;
}

// How much of the track runs through the box: its points sampled every 2 px that fall inside.
int track_inside(const std::vector<Points>& track, const Box& box) {
  int count = 0;
  for (const Points& leg : track)
    for (std::size_t n = 0; n + 1 < leg.size(); ++n) {
      const auto [x0, y0] = leg[n];
      const auto [x1, y1] = leg[n + 1];
      const int steps = 1 + static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 2);
      for (int i = 0; i <= steps; ++i) {
        const double x = x0 + (x1 - x0) * i / steps, y = y0 + (y1 - y0) * i / steps;
        count += x >= box.left && x <= box.right() && y >= box.top && y <= box.bottom();
      }
    }
  return count;
}

// Where a buoy's two label lines go: the first baseline at (x, y), anchored so.
struct LabelSpot {
  double x, y;
  const char* anchor;
  Box box;  // both lines, with the track's half width around them
};

// Beside the buoy, then farther out (past a loiter circle around it), to the right, left,
// above and below: the nearest spot no track crosses, else the one it crosses least.
LabelSpot label_spot(double x, double y, double width, const std::vector<Points>& track) {
  constexpr double kAscent = 12, kDescent = 19, kPad = 3;
  std::optional<LabelSpot> best;
  int best_count = 0;
  for (double d : {13.0, 30.0, 55.0, 90.0, 140.0}) {
    const std::array<LabelSpot, 4> spots = {{
        {x + d, y - 4, "start", {x + d, y - 4 - kAscent, width, kAscent + kDescent}},
        {x - d, y - 4, "end", {x - d - width, y - 4 - kAscent, width, kAscent + kDescent}},
        {x,
         y - d - kDescent,
         "middle",
         {x - width / 2, y - d - kDescent - kAscent, width, kAscent + kDescent}},
        {x, y + d + kAscent, "middle", {x - width / 2, y + d, width, kAscent + kDescent}},
    }};
    for (LabelSpot spot : spots) {
      spot.box = {spot.box.left - kPad, spot.box.top - kPad, spot.box.width + 2 * kPad,
                  spot.box.height + 2 * kPad};
      const int count = track_inside(track, spot.box);
      if (count == 0) return spot;
      if (!best || count < best_count) {
        best = spot;
        best_count = count;
      }
    }
  }
  return *best;
}

// Each buoy a diamond in its colour (colours[k] for buoys[k]), labelled where the track
// leaves room.
void draw_buoy_marks(std::string& out, const Axes& a, const std::vector<PlanBuoy>& buoys,
                     const std::vector<Points>& track, const std::vector<std::string>& colours) {
  for (std::size_t k = 0; k < buoys.size(); ++k) {
    const PlanBuoy& b = buoys[k];
    const double x = a.x(b.position.x()), y = a.y(b.position.y());
    const std::string data = megabits(b.data_bits);
    const double width = std::max(text_width(b.id) * 13 / 12, text_width(data) * 11 / 12);
    const LabelSpot spot = label_spot(x, y, width, track);
    out += "<g><title>" + escape_xml(b.id + ": " + data) + "</title>\n";
    if (std::hypot(spot.x - x, spot.y - y) > 20) {  // moved out: a leader back to the buoy
      const double lx = std::clamp(x, spot.box.left, spot.box.right());
      const double ly = std::clamp(y, spot.box.top, spot.box.bottom());
      line(out, x, y, lx, ly, std::string("stroke=\"") + kMuted + "\" stroke-width=\"1\"");
    }
    out += "<path d=\"M" + px(x) + "," + px(y - 9) + " L" + px(x + 9) + "," + px(y) + " L" + px(x) +
           "," + px(y + 9) + " L" + px(x - 9) + "," + px(y) + " Z\" fill=\"" + colours[k] +
           "\" stroke=\"" + kInk + "\" stroke-width=\"1.5\"/>\n";
    const std::string anchor = std::string(" text-anchor=\"") + spot.anchor + "\"";
    halo_text(out, spot.x, spot.y, b.id, "font-size=\"13\" font-weight=\"bold\"" + anchor);
    halo_text(out, spot.x, spot.y + 16, data, "font-size=\"11\"" + anchor);
    out += "</g>\n";
  }
}

void draw_buoys(std::string& out, const Axes& a, const PlanView& view) {
  std::vector<std::string> colours;
  for (std::size_t k = 0; k < view.buoys.size(); ++k) colours.push_back(buoy_colour(k));
  draw_buoy_marks(out, a, view.buoys, track_pixels(a, view), colours);
}

// Above the map, top right (kWindBox): the direction the air moves, and its speed. The arrow
// fits a circle of kArrowRadius, which ends kLabelGap px above the words' cap height.
void draw_wind(std::string& out, const Vec2& wind) {
  constexpr double kArrowRadius = 22, kLabelGap = 10, kCapHeight = 9;
  const double speed = wind.norm();
  const Box inset = kWindBox;
  out += "<g id=\"wind\">\n";
  rect(out, inset, "rx=\"6\" fill=\"#ffffff\" stroke=\"#bbbbbb\"");
  const double cx = inset.left + inset.width / 2, cy = inset.top + 8 + kArrowRadius;
  const double baseline = speed > 0 ? cy + kArrowRadius + kLabelGap + kCapHeight : cy + 4;
  text(out, cx, baseline, wind_words(wind),
       std::string("font-size=\"12\" text-anchor=\"middle\" fill=\"") + kInk + "\"");
  if (speed > 0) {
    const double ux = wind.x() / speed, uy = -wind.y() / speed;  // screen y points down
    const double tip_x = cx + kArrowRadius * ux, tip_y = cy + kArrowRadius * uy;
    line(out, cx - kArrowRadius * ux, cy - kArrowRadius * uy, tip_x - 10 * ux, tip_y - 10 * uy,
         "stroke=\"#1565c0\" stroke-width=\"3\"");
    polyline(out, "polygon",
             {{tip_x, tip_y},
              {tip_x - 12 * ux - 6 * uy, tip_y - 12 * uy + 6 * ux},
              {tip_x - 12 * ux + 6 * uy, tip_y - 12 * uy - 6 * ux}},
             "fill=\"#1565c0\"");
  }
  out += "</g>\n";
}

// Bottom left inside the map: about a fifth of its width, in a round number of metres.
void draw_scale_bar(std::string& out, const Axes& a) {
  const double length = nice_floor(0.2 * a.x.data.span());
  const double left = a.box.left + 16, bottom = a.box.bottom() - 16;
  const double width = a.x(a.x.data.lo + length) - a.x(a.x.data.lo);
  rect(out, {left - 6, bottom - 30, width + 12, 38},
       "rx=\"4\" fill=\"#ffffff\" fill-opacity=\"0.9\"");
  rect(out, {left, bottom - 6, width / 2, 6}, std::string("fill=\"") + kInk + "\"");
  rect(out, {left + width / 2, bottom - 6, width / 2, 6},
       std::string("fill=\"#ffffff\" stroke=\"") + kInk + "\"");
  rect(out, {left, bottom - 6, width, 6}, std::string("fill=\"none\" stroke=\"") + kInk + "\"");
  const std::string words = length >= 1000 ? label(length / 1000, length >= 2000 ? 0 : 1) + " km"
                                           : label(length, 0) + " m";
  text(out, left + width / 2, bottom - 12, words,
       std::string("font-size=\"12\" text-anchor=\"middle\" fill=\"") + kInk + "\"");
}

void draw_colour_bar(std::string& out, const Box& bar, const Range& speeds) {
  out += "<defs><linearGradient id=\"airspeed-gradient\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">\n";
  for (std::size_t i = 0; i < kViridis.size(); ++i) {
    const double u = static_cast<double>(i) / (kViridis.size() - 1);
    out += "<stop offset=\"" + px(u) + "\" stop-color=\"" + hex(kViridis[i]) + "\"/>\n";
  }
  out += "</linearGradient></defs>\n";
  rect(out, bar, std::string("fill=\"url(#airspeed-gradient)\" stroke=\"") + kInk + "\"");
  const Scale y{speeds, bar.bottom(), bar.top};
  const double step = nice_step(speeds.span(), 6);
  for (double v : ticks(speeds, step)) {
    line(out, bar.right(), y(v), bar.right() + 4, y(v), std::string("stroke=\"") + kInk + "\"");
    text(out, bar.right() + 7, y(v) + 4, label(v, decimals_for(step)),
         std::string("font-size=\"11\" fill=\"") + kInk + "\"");
  }
  vertical_text(out, bar.right() + 52, bar.top + bar.height / 2, "airspeed (m/s)");
}

// "54.500°N", "10.400°E": degrees, the hemisphere's letter instead of a sign.
std::string degrees(double value, int decimals, const char* positive, const char* negative) {
  return label(std::abs(value), decimals) + "\u00b0" + (value < 0 ? negative : positive);
}

// With an origin, the lat/lon lines over the map (dashed), labelled along its top and right
// edges: each line is mapped point by point, so that it bends as the local frame does.
void draw_graticule(std::string& out, const Axes& a, const GeoOrigin& origin) {
  const GeoFrame frame(origin);
  Range lat, lon;
  for (double x : {a.x.data.lo, a.x.data.hi})
    for (double y : {a.y.data.lo, a.y.data.hi}) {
      const LatLon p = frame.to_geo(Vec2(x, y));
      lat.include(p.lat);
      lon.include(p.lon);
    }
  const double lat_step = nice_step(lat.span(), 4), lon_step = nice_step(lon.span(), 6);
  const std::string style = "fill=\"none\" stroke=\"#7f9cc0\" stroke-dasharray=\"6,4\"";
  const std::string font = "font-size=\"11\"";
  const char* const ink = "#3d5a80";
  constexpr int kSamples = 24;
  constexpr double kCornerPx = 80;
  for (double v : ticks(lon, lon_step)) {
    Points meridian;
    for (int i = 0; i <= kSamples; ++i) {
      const Vec2 q = frame.to_local({lat.lo + lat.span() * i / kSamples, v});
      meridian.emplace_back(a.x(q.x()), a.y(q.y()));
    }
    polyline(out, "polyline", meridian, style);
    const Vec2 top = frame.to_local({frame.to_geo(Vec2(a.x.data.mid(), a.y.data.hi)).lat, v});
    if (a.x(top.x()) < a.box.right() - kCornerPx)  // the corner is the parallels' labels'
      halo_text(out, a.x(top.x()) + 4, a.box.top + 14, degrees(v, decimals_for(lon_step), "E", "W"),
                font, ink);
  }
  for (double v : ticks(lat, lat_step)) {
    Points parallel;
    for (int i = 0; i <= kSamples; ++i) {
      const Vec2 q = frame.to_local({v, lon.lo + lon.span() * i / kSamples});
      parallel.emplace_back(a.x(q.x()), a.y(q.y()));
    }
    polyline(out, "polyline", parallel, style);
    const Vec2 right = frame.to_local({v, frame.to_geo(Vec2(a.x.data.hi, a.y.data.mid())).lon});
    if (a.y(right.y()) > a.box.top + 24)  // below the meridians' labels
      halo_text(out, a.box.right() - 6, a.y(right.y()) - 4,
                degrees(v, decimals_for(lat_step), "N", "S"), font + " text-anchor=\"end\"", ink);
  }
}

// The planned track under a flown one: thin, grey, dashed.
void draw_planned_track(std::string& out, const Axes& a, const std::vector<PlanLeg>& legs) {
  for (const PlanLeg& leg : legs) {
    Points points;
    for (const PlanPoint& p : leg.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) points.emplace_back(a.x(p.x), a.y(p.y));
    polyline(out, "polyline", points,
             std::string("class=\"planned\" fill=\"none\" stroke=\"") + kMuted +
                 "\" stroke-width=\"2\" stroke-dasharray=\"6,4\"");
  }
}

// `planned`: legs drawn under the view's own, when the view is a flight of them.
void draw_map(std::string& out, const Layout& layout, const PlanView& view, const Extent& e,
              const Range& speeds, const std::vector<PlanLeg>& planned = {}) {
  const Axes a = map_axes(layout.map, e);
  const std::string what =
      planned.empty() ? "Ground track" : "Flown track over the planned one (grey)";
  panel_title(out, a.box,
              what + ", coloured by airspeed (equal scale, x east, y north" +
                  (view.origin ? "; dashed: latitude and longitude, WGS84)" : ")"));
  // The same step both ways (equal axes), and at least a few lines across the short side.
  const double step = std::min(nice_step(a.x.data.span(), 10), nice_step(a.y.data.span(), 4));
  vertical_grid(out, a, numeric_ticks(a.x.data, step));
  horizontal_grid(out, a, step);
  out += "<defs><clipPath id=\"map-clip\">";
  rect(out, a.box, "");
  out += "</clipPath></defs>\n<g clip-path=\"url(#map-clip)\">\n";
  if (view.origin) draw_graticule(out, a, *view.origin);
  draw_scale_bar(out, a);  // under the track and its labels, which stay readable on it
  draw_planned_track(out, a, planned);
  draw_track(out, a, view, speeds);
  draw_buoys(out, a, view);
  draw_start_end(out, a, view);
  out += "</g>\n";
  draw_wind(out, view.wind);
  frame(out, a.box);
  x_axis_title(out, a.box, "x east (m)");
  vertical_text(out, a.box.left - 62, a.box.top + a.box.height / 2, "y north (m)");
  draw_colour_bar(out, layout.colour_bar, speeds);
}

// ---------------------------------------------------------------------------------------
// Panel 2: airspeed and the TDMA schedule over time.

// Where each leg begins (a dashed line), and what it is: "entry", "loiter \u00d73", ...
void draw_leg_bounds(std::string& out, const Axes& a, const PlanView& view, const Extent& e,
                     bool labelled) {
  if (view.legs.size() < 2) return;
  for (std::size_t i = 0; i < view.legs.size(); ++i) {
    const double x = a.x(e.leg_start_s[i]);
    if (i > 0)
      line(out, x, a.box.top, x, a.box.bottom(),
           std::string("stroke=\"") + kInk + "\" stroke-dasharray=\"5,4\"");
    const PlanLeg& leg = view.legs[i];
    for (int lap = 1; lap < shown_laps(view, leg); ++lap) {
      const double between = a.x(e.leg_start_s[i] + lap * leg_end_s(leg));
      line(out, between, a.box.top, between, a.box.bottom(),
           std::string("stroke=\"") + kMuted + "\" stroke-dasharray=\"1,3\"");
    }
    if (labelled)
      halo_text(out, x + 6, a.box.top + 16,
                leg.kind + (leg.laps > 1 ? " \u00d7" + std::to_string(leg.laps) : ""),
                "font-size=\"12\" font-weight=\"bold\"");
  }
}

void draw_airspeed(std::string& out, const Box& box, const PlanView& view, const Extent& e) {
  const double step = nice_step(e.airspeed.padded(0.1, 2).span(), 4);
  const Axes a = axes_for(box, e.time.padded(0, 1), snapped(e.airspeed.padded(0.1, 2), step));
  panel_title(out, box, "Airspeed over time");
  vertical_grid(out, a, time_ticks(a.x.data, view.start_time, false));
  horizontal_grid(out, a, step);
  for (std::size_t i = 0; i < view.legs.size(); ++i)
    for (int lap = 0; lap < shown_laps(view, view.legs[i]); ++lap) {
      const double start = e.leg_start_s[i] + lap * leg_end_s(view.legs[i]);
      Points points;
      for (const PlanPoint& p : view.legs[i].points)
        if (std::isfinite(p.t) && std::isfinite(p.airspeed()))
          points.emplace_back(a.x(start + p.t), a.y(p.airspeed()));
      polyline(out, "polyline", points,
               "fill=\"none\" stroke=\"#3b528b\" stroke-width=\"2\" stroke-linejoin=\"round\"");
    }
  draw_leg_bounds(out, a, view, e, true);
  frame(out, box);
  vertical_text(out, box.left - 62, box.top + box.height / 2, "airspeed (m/s)");
}

double share_percent(const PlanLeg& leg, std::size_t n, std::size_t k) {
  if (n >= leg.tau_s.size() || k >= leg.tau_s[n].size()) return 0;
  const double share = 100 * leg.tau_s[n][k] / leg.slot_s;
  return std::isfinite(share) ? std::clamp(share, 0.0, 100.0) : 0;
}

// One polygon per buoy and leg: slot by slot, from the shares below it to its own on top.
void draw_buoy_band(std::string& out, const Axes& a, const PlanLeg& leg, double start_s,
                    std::size_t k) {
  Points top, bottom;
  for (std::size_t n = 0; n < leg.num_slots(); ++n) {
    double below = 0;
    for (std::size_t j = 0; j < k; ++j) below += share_percent(leg, n, j);
    const double above = std::min(100.0, below + share_percent(leg, n, k));
    below = std::min(100.0, below);
    for (double t : {leg.points[n].t, leg.points[n + 1].t}) {
      top.emplace_back(a.x(start_s + t), a.y(above));
      bottom.emplace_back(a.x(start_s + t), a.y(below));
    }
  }
  top.insert(top.end(), bottom.rbegin(), bottom.rend());
  polyline(out, "polygon", top, std::string("fill=\"") + buoy_colour(k) + "\" stroke=\"none\"");
}

std::vector<std::string> legend_entries(const PlanView& view) {
  std::vector<std::string> entries;
  // A cyclical plan's collected bits are one lap's: "400 Mbit per lap x 15 laps = 6000 Mbit".
  for (const PlanBuoy& b : view.buoys) {
    std::string collected = megabits(b.collected_bits);
    if (view.laps > 0)
      collected += " per lap \u00d7 " + std::to_string(view.laps) +
                   " laps = " + megabits(b.collected_bits * view.laps) + ",";
    entries.push_back(b.id + "  " + collected + " of " + megabits(b.data_bits));
  }
  return entries;
}

std::size_t legend_rows(const std::vector<std::string>& entries) {
  std::size_t rows = entries.empty() ? 0 : 1;
  double x = 0;
  for (const std::string& entry : entries) {
    const double w = 30 + text_width(entry);
    if (x > 0 && x + w > kPlotWidth) {
      ++rows;
      x = 0;
    }
    x += w;
  }
  return rows;
}

void draw_legend(std::string& out, double top, const std::vector<std::string>& entries) {
  double x = kPlotLeft, y = top;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const double w = 30 + text_width(entries[k]);
    if (x > kPlotLeft && x + w > kPlotLeft + kPlotWidth) {
      x = kPlotLeft;
      y += kLegendRow;
    }
    rect(out, {x, y - 11, 14, 14}, std::string("fill=\"") + buoy_colour(k) + "\"");
    text(out, x + 20, y, entries[k], std::string("font-size=\"12\" fill=\"") + kInk + "\"");
    x += w;
  }
}

// "time (s)", or "UTC time of day, 2026-12-21T09:30:00.000Z at t = 0"; "..., first lap".
std::string time_axis_title(const PlanView& view) {
  std::string title = view.start_time
                          ? "UTC time of day (" + rfc3339(*view.start_time) + " at the start)"
                          : "time (s)";
  return view.laps > 0 ? title + ", one lap" + (view.start_time ? " (the first)" : "") : title;
}

void draw_schedule(std::string& out, const Layout& layout, const PlanView& view, const Extent& e) {
  const Axes a = axes_for(layout.schedule, e.time.padded(0, 1), {0, 100});
  text(out, a.box.left, layout.legend_top - 22,
       "TDMA schedule: each slot's time given to each buoy, collected of required",
       std::string("font-size=\"14\" font-weight=\"bold\" fill=\"") + kInk + "\"");
  draw_legend(out, layout.legend_top, legend_entries(view));
  vertical_grid(out, a, time_ticks(a.x.data, view.start_time, true));
  horizontal_grid(out, a, 50, " %");
  for (std::size_t i = 0; i < view.legs.size(); ++i)
    for (int lap = 0; lap < shown_laps(view, view.legs[i]); ++lap)
      for (std::size_t k = 0; k < view.buoys.size(); ++k)
        draw_buoy_band(out, a, view.legs[i], e.leg_start_s[i] + lap * leg_end_s(view.legs[i]), k);
  draw_leg_bounds(out, a, view, e, false);
  frame(out, a.box);
  x_axis_title(out, a.box, time_axis_title(view));
  vertical_text(out, a.box.left - 62, a.box.top + a.box.height / 2, "share of slot");
}

// The document's start: its size, its title, a white page.
std::string svg_head(double height, const std::string& title) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + px(kWidth) +
         "\" height=\"" + px(height) + "\" viewBox=\"0 0 " + px(kWidth) + " " + px(height) +
         "\" font-family=\"sans-serif\">\n";
  out += "<title>" + escape_xml(title) + "</title>\n";
  rect(out, {0, 0, kWidth, height}, "fill=\"#ffffff\"");
  return out;
}

// ---------------------------------------------------------------------------------------
// A flown flight (buoyplan simulate) over its plan.

// The plan's view with the flight in its place: one leg, the flight's wind, bits and verdict.
PlanView flown_view(const PlanView& planned, const FlightView& flight) {
  PlanView flown = planned;
  flown.legs = {flight.leg};
  flown.laps = 0;  // the whole flight, every lap flown
  flown.risk.reset();
  flown.energy_J = flight.leg.energy_J;
  flown.duration_s = flight.leg.duration_s;
  flown.benchmark_energy_J = 0;
  flown.wind = flight.wind;
  for (std::size_t k = 0; k < flown.buoys.size(); ++k)
    flown.buoys[k].collected_bits =
        k < flight.collected_bits.size() ? flight.collected_bits[k] : NAN;
  flown.status = flight.failed ? "failed" : "met";
  return flown;
}

// "flight 812.3 s · wind 10.0 m/s from 180° (drawn) · below_stall 12 steps"
std::string flight_subtitle(const PlanView& flown, const FlightView& flight) {
  std::string s = subtitle(flown) + " (" + flight.wind_source + ")";
  for (const std::string& breach : flight.breaches) s += " \u00b7 " + breach;
  return s;
}

// ---------------------------------------------------------------------------------------
// The closed loop's episodes (buoyplan simulate --episodes).

// One outcome's share of the episodes as a bar with its 95 % interval as a whisker.
void share_bar(std::string& out, const Axes& a, double row, const std::string& name,
               const nlohmann::json& probability, const char* colour) {
  const double value = probability.value("value", 0.0);
  const double y = a.y(row);
  rect(out, {a.box.left, y - 11, a.x(value) - a.box.left, 22},
       std::string("fill=\"") + colour + "\" fill-opacity=\"0.8\"");
  const nlohmann::json& ci = probability["ci95"];
  if (ci.is_array() && ci.size() == 2 && ci[0].is_number() && ci[1].is_number()) {
    const double lo = a.x(ci[0].get<double>()), hi = a.x(ci[1].get<double>());
    const std::string ink = std::string("stroke=\"") + kInk + "\" stroke-width=\"1.5\"";
    line(out, lo, y, hi, y, ink);
    line(out, lo, y - 6, lo, y + 6, ink);
    line(out, hi, y - 6, hi, y + 6, ink);
  }
  text(out, a.box.left - 10, y + 5, name,
       std::string("font-size=\"13\" text-anchor=\"end\" fill=\"") + kInk + "\"");
  text(out, a.box.right() + 10, y + 5, label(100 * value, 1) + " %",
       std::string("font-size=\"13\" fill=\"") + kInk + "\"");
}

// How many of `values` fall in each of `bins` equal bins over r.
std::vector<int> histogram(const std::vector<double>& values, const Range& r, int bins) {
  std::vector<int> counts(bins, 0);
  for (double v : values) {
    const int i = static_cast<int>((v - r.lo) / r.span() * bins);
    ++counts[std::clamp(i, 0, bins - 1)];
  }
  return counts;
}

void energy_histogram(std::string& out, const Box& box, const std::vector<double>& energy_kJ,
                      const nlohmann::json& spread) {
  constexpr int kBins = 30;
  Range r;
  for (double e : energy_kJ) r.include(e);
  r = r.padded(0.02, 1e-3);
  const std::vector<int> counts = histogram(energy_kJ, r, kBins);
  Range y{0, static_cast<double>(*std::max_element(counts.begin(), counts.end()))};
  y = {0, std::max(1.0, y.hi * 1.1)};
  const Axes a = axes_for(box, r, y);
  frame(out, box);
  vertical_grid(out, a, numeric_ticks(r, nice_step(r.span(), 8)));
  horizontal_grid(out, a, std::max(1.0, nice_step(y.span(), 5)));
  for (int i = 0; i < kBins; ++i) {
    const double lo = r.lo + r.span() * i / kBins, hi = r.lo + r.span() * (i + 1) / kBins;
    rect(out, {a.x(lo), a.y(counts[i]), a.x(hi) - a.x(lo), a.y(0) - a.y(counts[i])},
         "fill=\"#3b6ea8\" fill-opacity=\"0.8\"");
  }
  for (const auto& [key, name] : {std::pair{"mean", "mean"}, std::pair{"p95", "p95"}}) {
    if (!spread.contains(key) || !spread[key].is_number()) continue;
    const double x = a.x(spread[key].get<double>() / 1e3);
    line(out, x, box.top, x, box.bottom(),
         std::string("stroke=\"") + kInk + "\" stroke-dasharray=\"5,4\"");
    text(out, x + 4, box.top + 16, name, std::string("font-size=\"12\" fill=\"") + kInk + "\"");
  }
  panel_title(out, box, "Energy of each episode");
  x_axis_title(out, box, "energy (kJ)");
}

// ---------------------------------------------------------------------------------------
// A fleet: every aircraft's track in its own colour on one map, each buoy in the colour of
// the aircraft that serves it, and one legend: each aircraft's energy against its battery.

constexpr double kFleetMinMapHeight = 300, kFleetMaxMapHeight = 560, kAircraftRow = 30;
constexpr double kBatteryBarWidth = 220;

Extent fleet_extent(const FleetView& fleet) {
  Extent e;
  for (const FleetFlight& a : fleet.aircraft) {
    if (a.plan) {
      const Extent own = extent_of(*a.plan);
      e.x.include(own.x);
      e.y.include(own.y);
    }
    if (a.start) {
      e.x.include(a.start->x());
      e.y.include(a.start->y());
    }
  }
  for (const PlanBuoy& b : fleet.totals.buoys) {
    e.x.include(b.position.x());
    e.y.include(b.position.y());
  }
  return e;
}

// "2 aircraft · last home after 149.0 s · wind 3.6 m/s from 124° · baseline 34.12 kJ (0.0 %
// saved)"
std::string fleet_subtitle(const FleetView& fleet) {
  std::string s = std::to_string(fleet.aircraft.size()) + " aircraft \u00b7 last home after " +
                  label(fleet.totals.duration_s, 1) + " s \u00b7 " + wind_words(fleet.totals.wind);
  if (std::isfinite(fleet.baseline_energy_J) && fleet.baseline_energy_J > 0)
    s += " \u00b7 baseline " + label(fleet.baseline_energy_J / 1e3, 2) + " kJ (" +
         label(100 * (1 - fleet.totals.energy_J / fleet.baseline_energy_J), 1) + " % saved)";
  return s;
}

// One track per aircraft in its colour, over a dark shadow that keeps it apart from the
// others where they cross, with arrowheads the way it is flown.
void draw_aircraft_track(std::string& out, const Axes& a, const PlanView& view,
                         const std::string& colour) {
  double since_last_mark = kMarkSpacing / 2;
  for (const Points& leg : track_pixels(a, view)) {
    polyline(out, "polyline", leg,
             "fill=\"none\" stroke=\"#000000\" stroke-opacity=\"0.3\" stroke-width=\"6\" "
             "stroke-linejoin=\"round\" stroke-linecap=\"round\"");
    polyline(out, "polyline", leg,
             "fill=\"none\" stroke=\"" + colour +
                 "\" stroke-width=\"3.5\" stroke-linejoin=\"round\" stroke-linecap=\"round\"");
  }
  for (const PlanLeg& leg : view.legs) draw_direction_marks(out, a, leg, since_last_mark);
}

// Where each aircraft launches: a circle in its colour, its id above.
void draw_launch_points(std::string& out, const Axes& a, const FleetView& fleet) {
  for (std::size_t i = 0; i < fleet.aircraft.size(); ++i) {
    const FleetFlight& f = fleet.aircraft[i];
    if (!f.start) continue;
    const double x = a.x(f.start->x()), y = a.y(f.start->y());
    circle(out, x, y, 8,
           std::string("fill=\"#ffffff\" stroke=\"") + aircraft_colour(i) + "\" stroke-width=\"4\"");
    halo_text(out, x, y - 14, f.uav,
              "font-size=\"13\" font-weight=\"bold\" text-anchor=\"middle\"");
  }
}

void draw_fleet_map(std::string& out, const Box& box, const FleetView& fleet, const Extent& e) {
  const Axes a = map_axes(box, e);
  panel_title(out, box,
              std::string("Ground tracks, one colour per aircraft (equal scale") +
                  (fleet.totals.origin ? "; dashed: latitude and longitude)" : ")"));
  const double step = std::min(nice_step(a.x.data.span(), 10), nice_step(a.y.data.span(), 4));
  vertical_grid(out, a, numeric_ticks(a.x.data, step));
  horizontal_grid(out, a, step);
  out += "<defs><clipPath id=\"map-clip\">";
  rect(out, box, "");
  out += "</clipPath></defs>\n<g clip-path=\"url(#map-clip)\">\n";
  if (fleet.totals.origin) draw_graticule(out, a, *fleet.totals.origin);
  draw_scale_bar(out, a);
  std::vector<Points> tracks;
  for (std::size_t i = 0; i < fleet.aircraft.size(); ++i) {
    const FleetFlight& f = fleet.aircraft[i];
    if (!f.plan) continue;
    out += "<g class=\"aircraft\" data-uav=\"" + escape_xml(f.uav) + "\">\n";
    draw_aircraft_track(out, a, *f.plan, aircraft_colour(i));
    out += "</g>\n";
    for (Points& leg : track_pixels(a, *f.plan)) tracks.push_back(std::move(leg));
  }
  std::vector<std::string> colours;
  for (const PlanBuoy& b : fleet.totals.buoys) {
    const std::size_t i = fleet.served_by(b.id);
    colours.push_back(i == std::string::npos ? "#ffffff" : aircraft_colour(i));
  }
  draw_buoy_marks(out, a, fleet.totals.buoys, tracks, colours);
  draw_launch_points(out, a, fleet);
  out += "</g>\n";
  draw_wind(out, fleet.totals.wind);
  frame(out, box);
  x_axis_title(out, box, "x east (m)");
  vertical_text(out, box.left - 62, box.top + box.height / 2, "y north (m)");
}

// "16.95 of 40.00 kJ (42 %) · 148.5 s · w2 → w1", or why it stays (the plan's message:
// "nothing to collect: it stays at its launch point").
std::string aircraft_words(const FleetFlight& f) {
  if (!f.plan) return f.message;
  std::string s = label(f.energy_J / 1e3, 2) + " of " + label(f.battery_J / 1e3, 2) + " kJ (" +
                  label(100 * f.energy_J / f.battery_J, 0) + " %) \u00b7 " +
                  label(f.duration_s, 1) + " s \u00b7 ";
  for (std::size_t k = 0; k < f.buoys.size(); ++k) s += (k ? " \u2192 " : "") + f.buoys[k];
  if (!f.within_battery) s += " \u00b7 OVER ITS BATTERY";
  if (f.plan->status != "optimal") s += " \u00b7 tour " + f.plan->status;
  return s;
}

// The legend: per aircraft its colour, its id, a bar of its battery filled to the energy
// its tour takes (red past the end), and its figures.
void draw_aircraft_legend(std::string& out, double top, const FleetView& fleet) {
  text(out, kPlotLeft, top, "Aircraft: energy of its battery, flight time, buoys in visiting order",
       std::string("font-size=\"14\" font-weight=\"bold\" fill=\"") + kInk + "\"");
  for (std::size_t i = 0; i < fleet.aircraft.size(); ++i) {
    const FleetFlight& f = fleet.aircraft[i];
    const double y = top + 14 + kAircraftRow * static_cast<double>(i);
    const std::string colour = aircraft_colour(i);
    out += "<g class=\"legend-aircraft\" data-uav=\"" + escape_xml(f.uav) + "\">\n";
    line(out, kPlotLeft, y + 10, kPlotLeft + 28, y + 10,
         "stroke=\"" + colour + "\" stroke-width=\"5\" stroke-linecap=\"round\"");
    text(out, kPlotLeft + 38, y + 15, f.uav,
         std::string("font-size=\"13\" font-weight=\"bold\" fill=\"") + kInk + "\"");
    const Box bar{kPlotLeft + 130, y + 2, kBatteryBarWidth, 16};
    const double used = std::isfinite(f.energy_J / f.battery_J) ? f.energy_J / f.battery_J : 0;
    rect(out, {bar.left, bar.top, bar.width * std::clamp(used, 0.0, 1.0), bar.height},
         "fill=\"" + std::string(f.within_battery ? colour : "#c62828") + "\"");
    rect(out, bar, std::string("fill=\"none\" stroke=\"") + kInk + "\"");
    text(out, bar.right() + 12, y + 15, aircraft_words(f),
         std::string("font-size=\"12\" fill=\"") + kInk + "\"");
    out += "</g>\n";
  }
}

}  // namespace

std::string render_svg(const nlohmann::json& plan) {
  const PlanView view = read_plan_view(plan);
  const Extent e = extent_of(view);
  const Range speeds = e.airspeed.padded(0, 1, 30);
  const Layout layout = layout_for(map_height_for(e), legend_rows(legend_entries(view)));
  std::string out = svg_head(layout.height, "buoyplan plan: " + view.status + ", " +
                                                label(view.energy_J / 1e3, 2) + " kJ");
  draw_title(out, view, "Energy " + label(view.energy_J / 1e3, 2) + " kJ", subtitle(view));
  draw_map(out, layout, view, e, speeds);
  draw_airspeed(out, layout.speed, view, e);
  draw_schedule(out, layout, view, e);
  return out + "</svg>\n";
}

std::string render_fleet_svg(const nlohmann::json& plan) {
  const FleetView fleet = read_fleet_view(plan);
  const Extent e = fleet_extent(fleet);
  const Range x = e.x.padded(0.06, 50), y = e.y.padded(0.10, 50);
  const Box map{kPlotLeft, kMapTop, kPlotWidth,
                std::clamp(kPlotWidth * y.span() / x.span(), kFleetMinMapHeight, kFleetMaxMapHeight)};
  const double legend_top = map.bottom() + 72;
  const double height = legend_top + 14 + kAircraftRow * static_cast<double>(fleet.aircraft.size()) + 24;
  const std::string energy = label(fleet.totals.energy_J / 1e3, 2) + " kJ";
  std::string out =
      svg_head(height, "buoyplan fleet plan: " + fleet.totals.status + ", " + energy);
  draw_title(out, fleet.totals, "Fleet energy " + energy, fleet_subtitle(fleet));
  draw_fleet_map(out, map, fleet, e);
  draw_aircraft_legend(out, legend_top, fleet);
  return out + "</svg>\n";
}

std::string render_flight_svg(const nlohmann::json& plan, const nlohmann::json& flight) {
  const PlanView planned = read_plan_view(plan);
  const FlightView flight_view = read_flight_view(flight);
  const PlanView flown = flown_view(planned, flight_view);
  // The map holds both tracks; time and airspeed are the flight's.
  Extent e = extent_of(flown);
  const Extent plan_extent = extent_of(planned);
  e.x.include(plan_extent.x);
  e.y.include(plan_extent.y);
  const Range speeds = e.airspeed.padded(0, 1, 30);
  const std::vector<std::string> legend = legend_entries(flown);
  const Layout layout = layout_for(map_height_for(e), legend_rows(legend));
  const double height =
      layout.legend_top + kLegendRow * static_cast<double>(legend_rows(legend)) + 20;
  std::string out = svg_head(
      height, "buoyplan flight: " + flown.status + ", " + label(flown.energy_J / 1e3, 2) + " kJ");
  draw_title(out, flown,
             "Flown " + label(flown.energy_J / 1e3, 2) + " kJ (planned " +
                 label(planned.energy_J / 1e3, 2) + ")",
             flight_subtitle(flown, flight_view));
  draw_map(out, layout, flown, e, speeds, planned.legs);
  draw_airspeed(out, layout.speed, flown, e);
  text(out, kPlotLeft, layout.legend_top - 22, "Data collected of required",
       std::string("font-size=\"14\" font-weight=\"bold\" fill=\"") + kInk + "\"");
  draw_legend(out, layout.legend_top, legend);
  return out + "</svg>\n";
}

std::string render_episodes_svg(const nlohmann::json& episodes) {
  const nlohmann::json& summary = episodes.at("summary");
  const nlohmann::json& probability = summary.at("probability");
  std::vector<double> energy_kJ;
  for (const nlohmann::json& e : episodes.at("episodes"))
    if (e["energy_J"].is_number()) energy_kJ.push_back(e["energy_J"].get<double>() / 1e3);
  const std::string policy = episodes.value("policy", "open");
  const std::string title = "buoyplan closed loop: " + std::to_string(energy_kJ.size()) +
                            " episodes, policy " + policy;
  constexpr double kSharesTop = 90, kSharesHeight = 130, kHistogramHeight = 300;
  const Box shares{kPlotLeft + 110, kSharesTop, kPlotWidth - 200, kSharesHeight};
  const Box energy{kPlotLeft, shares.bottom() + 70, kPlotWidth, kHistogramHeight};
  std::string out = svg_head(energy.bottom() + 70, title);
  text(out, kPlotLeft, 40, title,
       std::string("font-size=\"20\" font-weight=\"bold\" fill=\"") + kInk + "\"");
  text(out, kPlotLeft, 64,
       "Share of episodes, with 95 % intervals; seed " + episodes.value("seed", nlohmann::json(0)).dump(),
       std::string("font-size=\"13\" fill=\"") + kMuted + "\"");
  const Axes a = axes_for(shares, {0, 1}, {0, 4});
  share_bar(out, a, 3.4, "every buoy's data in", summary.at("data_in"), "#2e8b57");
  share_bar(out, a, 2.2, "an envelope breach", probability.at("envelope"), "#c0392b");
  if (probability.at("battery").is_object())
    share_bar(out, a, 1.0, "a battery breach", probability.at("battery"), "#d68910");
  if (!energy_kJ.empty()) energy_histogram(out, energy, energy_kJ, summary.at("energy_J"));
  return out + "</svg>\n";
}

}  // namespace buoyplan::api
