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
  return errors;
}

}  // namespace buoyplan
