// The risk of a plan as it is flown (issue 24): `samples` seeded draws of the wind the
// scenario's uncertainty allows, each flown by the flown simulator (flight_sim.h), judged
// against the scenario's data, the airframe's envelope and its battery.
//
// Determinism: draw d of seed s draws from its own std::mt19937_64, seeded by
// draw_seed(s, d) (splitmix64 of the seed, then of the draw's number), so the same seed gives
// the same Risk bit for bit whatever the order or the threads the draws are flown in.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "solver/flight_sim.h"
#include "solver/options.h"
#include "solver/plan.h"

namespace buoyplan {

// A buoy counts as short when it collects less than this share of its data below its need.
inline constexpr double kShortfallRelative = 1e-4;
// The gusts are drawn at this interval and interpolated linearly between: finer than a
// plan's slot (0.4-0.5 s), at which the simulator reads the wind. Between two grid points
// the variance dips, by (1 - phi) / 2 of sigma^2 midway (2.4 % for gust_time_s = 5).
inline constexpr double kGustGridStep_s = 0.25;

// The seed of draw `draw` of `seed` (counter-based: no draw depends on another).
std::uint64_t draw_seed(std::uint64_t seed, int draw);

// The wind one flight meets: the mean, drawn once (the forecast plus an N(0, std_mps) error
// per axis; or, for an ensemble, one member picked uniformly, which replaces the forecast),
// plus first-order Gauss-Markov gusts per axis on a fixed grid of kGustGridStep_s, by the
// exact discretisation x[k+1] = phi x[k] + sigma sqrt(1 - phi^2) xi, phi = exp(-dt / tau),
// started from the stationary distribution. The field is defined for every t >= 0 (t < 0
// reads t = 0) and is generated as far as it is read, in order, so reading it out of order
// gives the same wind.
WindField draw_wind(const Vec2& forecast, const WindUncertainty& u, std::uint64_t seed, int draw);
// Its mean alone (what the flight meets with the gusts left out).
Vec2 draw_mean_wind(const Vec2& forecast, const WindUncertainty& u, std::uint64_t seed, int draw);

// One flight's verdict. worst_fraction is the least over the buoys that need data of
// collected / needed, not capped: above 1 when every buoy got more than it needs (1 when
// none needs any).
struct FlightOutcome {
  double energy_J = 0;
  double duration_s = 0;
  double worst_fraction = 1;
  bool data_shortfall = false;
  bool envelope = false;  // any breach fly() reported, or the path could not be held
  bool battery = false;   // energy above params.battery_J (false without one)

  bool any() const { return data_shortfall || envelope || battery; }
};
FlightOutcome judge_flight(const FlightResult& flight, const std::vector<Buoy>& buoys,
                           const Parameters& params);

// The 95 % Wilson score interval of `hits` in `n` draws (n >= 1), value = hits / n.
Probability wilson(int hits, int n);

// The outcomes' risk: probabilities with their intervals, spreads (quantiles by the nearest
// rank: p-quantile = the ceil(p n)-th smallest), the worst fraction's p5 and min. `battery`
// is set only when `battery_known`. samples = outcomes.size(); seed and out_of_sample as given.
Risk summarise_risk(const std::vector<FlightOutcome>& outcomes, std::uint64_t seed,
                    bool out_of_sample, bool battery_known);

// What a solved plan flies: its trajectory (a cyclical plan's lap, flown laps times, after
// its entry leg; a tour's legs, all in its trajectory).
FlownPlan flown_plan(const Plan& plan);

// The plan's risk in the scenario's wind uncertainty: opt.samples draws of opt.seed, each
// flown along track_path(plan, sc.wind) and judged against sc.buoys' data, sc.params'
// envelope and battery. Without an uncertainty every draw is the forecast itself, so every
// probability is 0 or 1. A flight the wind cuts short (the path cannot be held) fails the
// envelope, and its energy and duration count as far as it flew. `keep_going` is asked
// before each draw with the number done; false stops and returns nothing.
// Throws std::invalid_argument for a plan with no trajectory to fly.
std::optional<Risk> measure_risk(const Scenario& sc, const FlownPlan& plan, const RiskOptions& opt,
                                 bool out_of_sample = false,
                                 const std::function<bool(int)>& keep_going = {});

// Whether a plan reports a risk beside its evaluation: when the scenario has wind
// uncertainty and the plan a trajectory to fly.
bool carries_risk(const Scenario& sc, const FlownPlan& plan);
// The risk solve(), `buoyplan check` and POST /v1/evaluate report: measure_risk by the
// scenario's solver.risk when carries_risk, else nothing; nothing too when stopped.
std::optional<Risk> risk_as_flown(const Scenario& sc, const FlownPlan& plan,
                                  const std::function<bool(int)>& keep_going = {});

}  // namespace buoyplan
