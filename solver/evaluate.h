// The one evaluator. Every plan passes through it before it is returned; the numbers a plan
// reports (energy, bits, violations, lower bound) come from here and nowhere else.
#pragma once

#include <string>
#include <vector>

#include "solver/plan.h"

namespace buoyplan {

// Recomputes, from the trajectory and schedule alone, the exact energy (with the absolute
// value), the bits collected per buoy, the worst violation of every constraint of (P), and
// the lower bound P_min * duration + kinetic-energy change. Each slot n is judged with its
// own length, trajectory.slot_length(n): slot_s, or t[n+1] - t[n] when the slots vary.
// Throws std::invalid_argument when the shapes do not fit (see check_shapes).
Evaluation evaluate(const std::vector<Buoy>& buoys, const Vec2& wind, const Parameters& params,
                    const Boundary& boundary, const Trajectory& trajectory,
                    const Schedule& schedule, const Tolerances& tolerances = {});

// One part of a mission as it is flown: its evaluation, and how often (a lap's laps).
struct FlownPart {
  const Evaluation& evaluation;
  int times = 1;
};

// The whole mission flown in parts (an entry leg, then a lap `laps` times), which together
// must collect `buoys`' data: energy, bits, duration and lower bound add up; every other
// violation is the worst of any part. power_W is left empty: each part has its own.
Evaluation sum_of_parts(const std::vector<Buoy>& buoys, const std::vector<FlownPart>& parts,
                        const Tolerances& tolerances = {});

// Empty when sizes agree (q, v: N+2 points; a: N+1 slots; tau: N+1 rows, one column per
// buoy; slot_s > 0, or N+2 increasing times t; every number finite); else what is wrong.
std::string check_shapes(const Trajectory& trajectory, const Schedule& schedule,
                         std::size_t num_buoys);

// The worst violation, each scaled by its tolerance (<= 1 means within tolerance).
double worst_scaled_violation(const Violations& v, const Tolerances& tol);

}  // namespace buoyplan
