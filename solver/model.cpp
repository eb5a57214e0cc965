#include "solver/model.h"

#include <algorithm>
#include <cmath>

namespace buoyplan {
namespace {

bool positive(double value, const char* name, std::string* error) {
  if (std::isfinite(value) && value > 0.0) return true;
  if (error) *error = std::string(name) + " must be a positive finite number";
  return false;
}

}  // namespace

bool Parameters::IsValid(std::string* error) const {
  if (!positive(altitude_m, "altitude_m", error) || !positive(bandwidth_hz, "bandwidth_hz", error) ||
      !positive(v_max, "v_max", error) || !positive(v_stall, "v_stall", error) ||
      !positive(a_max, "a_max", error) || !positive(A, "A", error) || !positive(C, "C", error) ||
      !positive(g, "g", error) || !positive(mass_kg, "mass_kg", error) ||
      !positive(slot_s, "slot_s", error)) {
    return false;
  }
  if (!std::isfinite(snr_ref_db) || snr_ref_db < -50.0 || snr_ref_db > 200.0) {
    if (error) *error = "snr_ref_db must be a finite number in [-50, 200] dB";
    return false;
  }
  if (v_stall >= v_max) {
    if (error) *error = "v_stall must be below v_max";
    return false;
  }
  if (slot_s > 10.0) {
    if (error) *error = "slot_s must be at most 10 s: the dynamics are a small-step Taylor model";
    return false;
  }
  return true;
}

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
