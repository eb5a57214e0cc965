#include "solver/model.h"

#include <algorithm>
#include <cmath>

#include "solver/number_text.h"

namespace buoyplan {

const std::vector<ParameterField>& parameter_fields() {
  // Wide enough for the paper's defaults (V_s 3 m/s and V_max 100 m/s describe no real
  // airframe, docs/model.md) and every example; narrow enough that no product or power of
  // them overflows, and that a slot stays a small step of the dynamics (a Taylor model).
  static const std::vector<ParameterField> fields = {
      // From a metre above the sea to a high-altitude UAV's ceiling.
      {"altitude_m", &Parameters::altitude_m, {1, 20000, false, "m"}},
      // A narrowband telemetry channel to a millimetre-wave link.
      {"bandwidth_hz", &Parameters::bandwidth_hz, {1e3, 1e10, false, "Hz"}},
      // The SNR at 1 m: 150 dB takes some 40 W into a 1 kHz channel.
      {"snr_ref_db", &Parameters::snr_ref_db, {-50, 150, false, "dB"}},
      // A paraglider's top speed to about Mach 1.
      {"v_max", &Parameters::v_max, {5, 350, false, "m/s"}},
      // Slower than any fixed wing stalls (the paper's 3 m/s) to an airliner's stall.
      {"v_stall", &Parameters::v_stall, {1, 100, false, "m/s"}},
      // An airliner's gentle turn (3 degrees of bank) to a 10 g manoeuvre.
      {"a_max", &Parameters::a_max, {0.5, 100, false, "m/s^2"}},
      // 0.5 rho C_D0 S (rho the air's density, C_D0 S the drag area): below a micro drone's
      // to an airliner's.
      {"A", &Parameters::A, {1e-6, 10, false, "kg/m"}},
      // 2 W^2 / (rho pi e b^2) (W the weight, b the span): below a micro drone's to a
      // heavy airliner's.
      {"C", &Parameters::C, {1e-2, 1e10, false, "kg m^3/s^4"}},
      // The Earth's, from the equator to the poles, at sea level and up to 20 km.
      {"g", &Parameters::g, {9.7, 9.9, false, "m/s^2"}},
      // A micro drone to a heavy airliner.
      {"mass_kg", &Parameters::mass_kg, {0.1, 1e6, false, "kg"}},
      // A 100 Hz autopilot's step to 10 s, beyond which the dynamics are no small step.
      {"slot_s", &Parameters::slot_s, {0.01, 10, false, "s"}},
  };
  return fields;
}

BadFields Parameters::problems() const {
  BadFields errors;
  for (const ParameterField& field : parameter_fields())
    if (!field.range.contains(this->*field.member))
      errors.push_back({{field.name}, field.range.rule()});
  // A relation is judged only between fields in range: a bad one is listed above already.
  const auto listed = [&](const char* name) {
    return std::any_of(errors.begin(), errors.end(),
                       [&](const BadField& e) { return e.field.front() == name; });
  };
  if (!listed("v_stall") && !listed("v_max") && !(v_stall < v_max))
    errors.push_back({{"v_stall"}, "must be below v_max (" + number_text(v_max) + " m/s)"});
  if (battery_J && !kPositive.contains(*battery_J))
    errors.push_back({{"battery_J"}, kPositive.rule()});
  return errors;
}

bool Parameters::IsValid(std::string* error) const { return first_problem(problems(), error); }

double min_airspeed(const Parameters& p, const Vec2& wind) {
  return std::max(wind.norm(), p.v_stall);
}

double level_flight_power(const Parameters& p, double speed) {
  return p.A * speed * speed * speed + p.C / speed;
}

double min_level_flight_power(const Parameters& p, double lo, double hi) {
  const double unconstrained = std::pow(p.C / (3.0 * p.A), 0.25);
  return level_flight_power(p, std::clamp(unconstrained, lo, hi));
}

Vec2 wind_from_direction(double speed, double from_deg) {
  const double theta = from_deg * M_PI / 180.0;
  return -speed * Vec2(std::sin(theta), std::cos(theta));
}

}  // namespace buoyplan
