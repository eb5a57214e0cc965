#include "solver/model.h"

#include <algorithm>
#include <cmath>

namespace buoyplan {
namespace {

struct NamedValue {
  const char* name;
  double value;
};

}  // namespace

BadFields Parameters::problems() const {
  BadFields errors;
  const NamedValue positives[] = {
      {"altitude_m", altitude_m},
      {"bandwidth_hz", bandwidth_hz},
      {"v_max", v_max},
      {"v_stall", v_stall},
      {"a_max", a_max},
      {"A", A},
      {"C", C},
      {"g", g},
      {"mass_kg", mass_kg},
      {"slot_s", slot_s},
  };
  for (const NamedValue& x : positives)
    if (!(std::isfinite(x.value) && x.value > 0.0))
      errors.push_back({{x.name}, "must be a positive finite number"});
  if (!std::isfinite(snr_ref_db) || snr_ref_db < -50.0 || snr_ref_db > 200.0)
    errors.push_back({{"snr_ref_db"}, "must be a finite number in [-50, 200] dB"});
  if (!errors.empty()) return errors;  // the relations below need finite numbers
  if (v_stall >= v_max) errors.push_back({{"v_stall"}, "must be below v_max"});
  if (slot_s > 10.0)
    errors.push_back(
        {{"slot_s"}, "must be at most 10 s: the dynamics are a small-step Taylor model"});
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
