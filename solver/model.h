// Section II of the paper: parameters, channel rate, fixed-wing power, wind kinematics.
// Units are SI; the frame is x east, y north (docs/model.md, "Units and frame").
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "solver/validation.h"

namespace buoyplan {

using Vec2 = Eigen::Vector2d;

// The paper's numerical defaults, plus the two values it does not give (mass, slot length).
struct Parameters {
  double altitude_m = 100.0;  // H: the UAV flies this high above every buoy
  double bandwidth_hz = 1e6;  // B
  double snr_ref_db = 70.0;   // gamma0, the SNR at 1 m, in dB (used linear)
  double v_max = 100.0;       // maximum airspeed, m/s
  double v_stall = 3.0;       // V_s, stall speed, m/s
  double a_max = 5.0;         // maximum acceleration, m/s^2
  double A = 9.26e-4;         // parasitic-power coefficient
  double C = 2250.0;          // induced-power coefficient
  double g = 9.8;             // m/s^2
  double mass_kg = 10.0;      // an assumption: neither paper gives it
  double slot_s = 0.5;        // T_t, nominal slot length: an assumption
  // Usable propulsion energy (J), when known: a flight that needs more fails (issue 24).
  // Optional, so outside parameter_fields()' table of numbers every plan has.
  std::optional<double> battery_J;

  double snr_ref_linear() const { return std::pow(10.0, snr_ref_db / 10.0); }
  // Every bad field, named as here ("v_max"); empty when the parameters make sense.
  BadFields problems() const;
  // Ceres style: false with the first problem in *error ("v_max: must be ...").
  bool IsValid(std::string* error) const;
};

// Every field of Parameters, by the name the scenario document gives it, and the range of
// values a real aircraft and radio can have (the table of docs/model.md, "Parameter
// ranges"). The one table of them: Parameters::problems(), the JSON reader, the plan's echo
// and openapi.yaml's minimum and maximum (a unit test compares the spec with it).
struct ParameterField {
  const char* name;
  double Parameters::*member;
  NumberRange range;
};
const std::vector<ParameterField>& parameter_fields();

// V* = max(|v_w|, V_s): the paper's simplified minimum airspeed in wind.
double min_airspeed(const Parameters& p, const Vec2& wind);

// The two airspeed-only terms of the power, A v^3 + C / v: least at (C / 3A)^(1/4).
double level_flight_power(const Parameters& p, double speed);
// The least of level_flight_power over [lo, hi].
double min_level_flight_power(const Parameters& p, double lo, double hi);

// Achievable rate (bit/s) to a buoy at horizontal squared distance d2, free-space LoS.
template <class S>
S rate_at_squared_distance(const Parameters& p, const S& d2) {
  using std::log;
  const double h2 = p.altitude_m * p.altitude_m;
  return p.bandwidth_hz * log(1.0 + p.snr_ref_linear() / (h2 + d2)) / std::log(2.0);
}

inline double rate(const Parameters& p, const Vec2& uav, const Vec2& buoy) {
  return rate_at_squared_distance(p, (uav - buoy).squaredNorm());
}

// The signed power of eq. (energyModel) for slot n, before the absolute value:
//   A|v|^3 + C/|v| (1 + (|a|^2 - (a.v)^2/|v|^2) / g^2) + m a.v_mid,
// with v = v[n] and a = a[n]. The kinetic term uses the slot's mean airspeed
// v_mid = v[n] + a[n] T_t / 2 (= (v[n] + v[n+1]) / 2). Why: with the discrete dynamics
// v[n+1] = v[n] + a[n] T_t, only this choice makes sum(m a.v T_t) the exact kinetic-energy
// change (the telescoping docs/model.md, "Energy", and the paper rely on). Taking v[n] instead adds
// -m T_t |a|^2 / 2 per slot: -40 W on the paper's best circle (119 W), a discretisation
// artefact an optimiser would exploit by turning hard. See docs/model-notes.md.
template <class S>
S signed_power(const Parameters& p, const S& vx, const S& vy, const S& ax, const S& ay,
               const S& slot) {
  using std::sqrt;
  const S v2 = vx * vx + vy * vy;
  const S speed = sqrt(v2);
  const S a2 = ax * ax + ay * ay;
  const S av = ax * vx + ay * vy;
  const S induced = p.C / speed * (1.0 + (a2 - av * av / v2) / (p.g * p.g));
  const S kinetic = p.mass_kg * (av + 0.5 * slot * a2);
  return p.A * v2 * speed + induced + kinetic;
}

// P(v, a) of eq. (energyModel), with the absolute value: what the evaluator reports.
inline double power(const Parameters& p, const Vec2& v, const Vec2& a, double slot) {
  return std::abs(signed_power(p, v.x(), v.y(), a.x(), a.y(), slot));
}

// Wind given meteorologically: speed and the compass direction it blows FROM (0 = north,
// clockwise). Returns the velocity of the air over the sea.
Vec2 wind_from_direction(double speed, double from_deg);

}  // namespace buoyplan
