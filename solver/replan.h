// Online re-planning (issue 25): the rest of a cyclical mission from the aircraft's state and
// the wind it measures, fast enough for the air. No Ipopt: the plan's lap is re-timed.
//
// Flying the same ground path with every slot stretched by a factor s keeps (P)'s dynamics
// exact in any constant wind: the ground velocity divides by s, the acceleration by s^2, and
// the airspeed becomes (v + w) / s - w'. Every buoy's bits per lap multiply by s, since the
// rate depends on the position alone. So the rest is a one-dimensional choice per number of
// laps left: the s of least energy whose laps collect what is still owed and whose airspeeds
// and accelerations stay in the envelope of the measured wind. The rest of the current lap is
// flown first, joined from the aircraft's position and ground velocity by two slots of
// constant acceleration; then the re-timed lap, laps_left times.
#pragma once

#include <optional>
#include <vector>

#include "solver/plan.h"
#include "solver/schedule_lp.h"

namespace buoyplan {

// Where the aircraft is, as its autopilot and the buoys report it.
struct AircraftState {
  Vec2 position = Vec2::Zero();        // in the scenario's frame, m
  Vec2 velocity = Vec2::Zero();        // ground velocity, m/s
  double time_s = 0;                   // since the mission began
  int lap = 1;                         // the lap being flown: 1..M (0: the entry leg)
  std::vector<double> collected_bits;  // so far, one per buoy of the scenario
};

struct ReplanRequest {
  AircraftState state;
  Vec2 wind = Vec2::Zero();  // measured, the velocity of the air
  // The measurement's uncertainty (PX4's WIND_COV); the scenario's when absent. It is kept
  // in reserve: the re-timing leaves each point room for a wind 2.5 sigma off the measured
  // (its error and gusts together), or as much of that as some re-timing can.
  std::optional<WindUncertainty> wind_uncertainty;
  // The most draws of the rest's risk (of solver.risk.samples): about 0.5 ms each for the
  // rest of a 6 Gbit 8-shape, so that 200 fit a 100 ms deadline with the replan. 0: none.
  int most_risk_samples = 200;
};

// The most a replan lets the aircraft be from the plan's lap: it joins the lap in two slots.
inline constexpr double kMaxJoinDistanceM = 200;

struct Replan {
  // What is left: each buoy owing what it has not sent, the measured wind, the laps left,
  // mission.start at the aircraft. `plan` is evaluated against it by the one evaluator.
  Scenario rest;
  Plan plan;                      // the rest: its entry is the rest of the current lap
  double time_scale = 1;          // s: the rest's slots are s x the plan's
  int laps_left = 0;              // whole laps after the current one
  double wind_reserve_mps = 0;    // the room left for the wind's error: 2.5 sigma, or less
                                  // (half, a quarter, none) when no re-timing leaves it
  bool deadline_reached = false;  // the risk of the rest was cut short or left out
  double elapsed_s = 0;
};

// The scenario and its (cyclical) plan as the job returned them. Bad requests throw
// InvalidScenario naming the request's field ("state.collected_bits", "mission.type").
// An aircraft too far from the lap, or a wind no re-timing can fly, is a failed plan that
// says why. The risk of the rest (when the scenario has wind.uncertainty) takes as many of
// solver.risk.samples as the deadline leaves time for.
Replan replan(const Scenario& scenario, const FlownPlan& plan, const ReplanRequest& request,
              Deadline deadline);

// Problems of a request against its scenario, each naming its field; empty when it makes sense.
BadFields replan_problems(const Scenario& scenario, const ReplanRequest& request);

}  // namespace buoyplan
