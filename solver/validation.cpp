#include "solver/validation.h"

#include <cmath>

#include "solver/number_text.h"
#include "solver/plan.h"

namespace buoyplan {

bool NumberRange::contains(double x) const {
  return std::isfinite(x) && (low_open ? x > low : x >= low) && x <= high;
}

std::string NumberRange::bounds() const {
  const bool has_low = std::isfinite(low), has_high = std::isfinite(high);
  std::string text;
  if (has_low && has_high)
    text = "in " + std::string(low_open ? "(" : "[") + number_text(low) + ", " + number_text(high) +
           "]";
  else if (has_low)
    text = (low_open ? "> " : ">= ") + number_text(low);
  else if (has_high)
    text = "<= " + number_text(high);
  if (!text.empty() && *unit) text += std::string(" ") + unit;
  return text;
}

std::string NumberRange::rule() const {
  const std::string b = bounds();
  return b.empty() ? "must be a finite number" : "must be a number " + b;
}

BadFields within(const FieldPath& section, BadFields errors) {
  for (BadField& e : errors) e.field.insert(e.field.begin(), section.begin(), section.end());
  return errors;
}

std::string describe(const BadFields& errors) {
  std::string text;
  for (const BadField& e : errors) {
    if (!text.empty()) text += "; ";
    std::string path;
    for (const std::string& name : e.field) path += (path.empty() ? "" : ".") + name;
    text += path.empty() ? e.message : path + ": " + e.message;
  }
  return text;
}

bool first_problem(const BadFields& problems, std::string* error) {
  if (!problems.empty() && error) *error = describe({problems.front()});
  return problems.empty();
}

InvalidScenario::InvalidScenario(BadFields errs)
    : std::invalid_argument(describe(errs)), errors(std::move(errs)) {}

bool is_position(const Eigen::Vector2d& p) {
  constexpr double kLargestCoordinateM = 2.0e7;
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= kLargestCoordinateM;
}

std::string ensemble_size_rule() {
  return "must hold at least 2 wind vectors (an ensemble's members) and at most " +
         std::to_string(kMaxEnsembleMembers);
}

namespace {

const NumberRange kUncertainWindSpeed{0, kLargestUncertainWindMps, false, "m/s"};

bool within_uncertain_speed(const Vec2& w) {
  return w.allFinite() && w.norm() <= kLargestUncertainWindMps;
}

// A bound on the risk needs a risk: without an uncertain wind every flight is the plan's.
BadFields risk_problems(const Scenario& sc) {
  BadFields errors;
  if (sc.wind_uncertainty) errors = wind_uncertainty_problems(*sc.wind_uncertainty);
  if (sc.solver.risk.max_probability && !sc.wind_uncertainty)
    errors.push_back({{"solver", "risk", "max_probability"},
                      "needs wind.uncertainty: without it no flight differs from the plan, "
                      "and there is no risk to bound"});
  return errors;
}

}  // namespace

BadFields wind_uncertainty_problems(const WindUncertainty& u) {
  BadFields errors;
  const auto at = [](std::string name) {
    return FieldPath{"wind", "uncertainty", std::move(name)};
  };
  if (!kUncertainWindSpeed.contains(u.std_mps.x()) || !kUncertainWindSpeed.contains(u.std_mps.y()))
    errors.push_back({at("std_mps"), "each axis " + kUncertainWindSpeed.rule()});
  if (!kUncertainWindSpeed.contains(u.gust_std_mps))
    errors.push_back({at("gust_std_mps"), kUncertainWindSpeed.rule()});
  if (!kPositive.contains(u.gust_time_s)) errors.push_back({at("gust_time_s"), kPositive.rule()});
  // One member is no spread: an ensemble of one would report a certain wind as a risk.
  if (u.samples.size() == 1 || u.samples.size() > kMaxEnsembleMembers)
    errors.push_back({at("samples"), ensemble_size_rule()});
  for (std::size_t i = 0; i < u.samples.size(); ++i)
    if (!within_uncertain_speed(u.samples[i]))
      errors.push_back({{"wind", "uncertainty", "samples", std::to_string(i)},
                        "must be a finite wind of at most " +
                            number_text(kLargestUncertainWindMps) + " m/s"});
  return errors;
}

BadFields validate_common(const Scenario& sc) {
  BadFields errors = within({"params"}, sc.params.problems());
  const bool limits_known = errors.empty();  // v_max means something
  const BadFields options = within({"solver"}, sc.solver.problems());
  errors.insert(errors.end(), options.begin(), options.end());
  if (sc.buoys.empty()) errors.push_back({{"buoys"}, "at least one buoy is needed"});
  for (std::size_t k = 0; k < sc.buoys.size(); ++k) {
    const Buoy& b = sc.buoys[k];
    const std::string at = std::to_string(k);
    if (!is_position(b.position)) errors.push_back({{"buoys", at, "position"}, kPositionRule});
    if (!(std::isfinite(b.data_bits) && b.data_bits >= 0))
      errors.push_back({{"buoys", at, "data_bits"}, "must be a finite number >= 0"});
  }
  if (!sc.wind.allFinite())
    errors.push_back({{"wind"}, "must be finite"});
  else if (limits_known && sc.wind.norm() >= sc.params.v_max)
    errors.push_back({{"wind"}, "its speed (" + number_text(sc.wind.norm()) +
                                    " m/s) must be below params.v_max (" +
                                    number_text(sc.params.v_max) + " m/s)"});
  const BadFields risk = risk_problems(sc);
  errors.insert(errors.end(), risk.begin(), risk.end());
  return errors;
}

}  // namespace buoyplan
