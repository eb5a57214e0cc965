// The closed loop (issue 25): missions flown in drawn winds by the flown simulator, open loop
// (the plan as exported, every lap) or online (re-planned once per lap from the wind the
// aircraft measured over the lap before, lapping until every buoy's data is in).
#pragma once

#include <cstdint>
#include <vector>

#include "solver/flight_sim.h"
#include "solver/plan.h"
#include "solver/risk.h"

namespace buoyplan {

enum class Policy { kOpen, kOnline };
const char* to_string(Policy policy);

struct ClosedLoopOptions {
  Policy policy = Policy::kOpen;
  int episodes = 100;
  std::uint64_t seed = 1;  // episode e flies draw e of this seed (risk.h, draw_wind)
  // An autopilot's wind estimate: the true wind averaged over the last lap, plus this noise
  // (1 sigma per axis), drawn anew for each measurement.
  double measurement_noise_mps = 0.5;
  // A stop for an online mission whose laps never collect what is owed.
  int most_legs = 200;
};

// One episode: the wind it met and how the mission went.
struct Episode {
  int draw = 0;
  Vec2 mean_wind = Vec2::Zero();  // the true mean (forecast + its drawn error)
  FlightOutcome outcome;
  int replans = 0;
  std::vector<double> collected_bits;  // per buoy of the scenario
  std::vector<Breach> breaches;        // every leg's, in flight order (times from the start)
};

// Flies options.episodes episodes of the scenario's wind uncertainty (none: the forecast,
// with no gusts). The plan is the scenario's, cyclical for the online policy; each replan
// is replan() with the measured wind and no deadline's cut but its own (the loop waits).
// Throws std::invalid_argument for an online policy on a plan that is not cyclical.
std::vector<Episode> fly_episodes(const Scenario& sc, const FlownPlan& plan,
                                  const ClosedLoopOptions& options);

// The episodes' figures as a Risk (probabilities with intervals, spreads).
Risk summarise_episodes(const Scenario& sc, const std::vector<Episode>& episodes,
                        std::uint64_t seed);

}  // namespace buoyplan
