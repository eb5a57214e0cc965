#include "solver/validation.h"

#include <cmath>

#include "solver/plan.h"

namespace buoyplan {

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
  const BadFields options = within({"solver"}, sc.solver.problems());
  errors.insert(errors.end(), options.begin(), options.end());
  if (!errors.empty()) return errors;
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
  else if (sc.wind.norm() >= sc.params.v_max)
    errors.push_back({{"wind"}, "its speed must be below params.v_max"});
  return errors;
}

}  // namespace buoyplan
