// Bad input as data: every problem the solver finds in a scenario is a field, named in the
// solver's own terms ({"buoys", "2", "data_bits"}), and what is wrong with it. api/ maps a
// field to a JSON pointer; nothing parses these messages.
#pragma once

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace buoyplan {

struct Scenario;
struct WindUncertainty;

// A field of the scenario: member names and indices, outermost first.
using FieldPath = std::vector<std::string>;

struct BadField {
  FieldPath field;      // empty: the scenario as a whole
  std::string message;  // what is wrong, e.g. "must be a finite number >= 0"
};
using BadFields = std::vector<BadField>;

// The numbers a field accepts: finite, and within [low, high] (low itself refused when
// low_open), in `unit` (named in messages; "" for none).
struct NumberRange {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_open = false;
  const char* unit = "";

  bool contains(double x) const;
  std::string bounds() const;  // "" when unbounded, else "> 0", ">= 1", "in [1, 50] m/s", ...
  // What a bad value is told: "must be a finite number", "must be a number in [1, 50] m/s".
  std::string rule() const;
};
inline const NumberRange kFinite{};
inline const NumberRange kPositive{0.0, std::numeric_limits<double>::infinity(), true};
inline const NumberRange kNonNegative{0.0, std::numeric_limits<double>::infinity(), false};
inline const NumberRange kAtLeastOne{1.0, std::numeric_limits<double>::infinity(), false};

// The fields of a section ("params", "solver", "buoys" / "2") named from the scenario.
BadFields within(const FieldPath& section, BadFields errors);

// A position in the local frame (m): finite and within half the Earth's circumference of
// the frame's origin, so that no distance, grid or lap built from it overflows.
bool is_position(const Eigen::Vector2d& p);
inline constexpr const char* kPositionRule =
    "must be finite and within 20000 km of the frame's origin";

// The most members of a wind ensemble (WindUncertainty::samples): an ensemble forecast has
// some 20 to 50; a climatology of hourly winds a month.
inline constexpr std::size_t kMaxEnsembleMembers = 1000;
// What an ensemble of the wrong size is told.
std::string ensemble_size_rule();
// The fastest wind any part of an uncertainty may give (m/s): beyond any forecast, and
// far from overflowing what is built from it.
inline constexpr double kLargestUncertainWindMps = 100;

// The fields of a scenario's wind uncertainty (issue 24), named from the scenario
// ({"wind", "uncertainty", "std_mps"}); empty when it makes sense. Members faster than
// v_max are valid: flying in them is a failure the risk counts, not bad input.
BadFields wind_uncertainty_problems(const WindUncertainty& uncertainty);

// "buoys.2.data_bits: must be ...; wind: ..." for people (logs, exception texts).
std::string describe(const BadFields& errors);

// Ceres-style IsValid(&error) over a list of problems: false with the first in *error.
bool first_problem(const BadFields& problems, std::string* error);

// Thrown by solve() for a scenario that validate_scenario() rejects: every bad field.
class InvalidScenario : public std::invalid_argument {
 public:
  explicit InvalidScenario(BadFields errors);
  BadFields errors;
};

// What every mission checks: parameters, solver options, buoys and wind, every problem at
// once. A check that relates a field to the parameters (the wind to v_max) is made only when
// the parameters are good: otherwise it would only echo their problem.
BadFields validate_common(const Scenario& scenario);

}  // namespace buoyplan
