// Plans that bound their risk (issue 24): with solver.risk.max_probability = epsilon, the plan
// of least expected energy whose probability of failing as flown is at most epsilon.
//
// The method is sampling and discarding (Campi and Garatti's scenario approach with
// discarded constraints) over margins. A plan is made by the mission's own solver for the
// scenario with margins: each buoy's data scaled by its own factor, the least airspeed raised,
// a_max lowered. Each in-sample draw of the wind, flown by the flown simulator, says what
// margins it needs to fly without failing; the margins are the least that meet every draw
// but k discarded ones, k chosen so that the scenario approach's expected out-of-sample
// violation, (k + d) / (N + 1) for d margins, stays below epsilon. Because a margin changes
// the plan and with it what each draw needs, this repeats on the new plan until the plan's
// own in-sample failures are within k. The plan's reported risk comes from fresh draws.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "solver/flight_sim.h"

#include "solver/plan.h"

namespace buoyplan {

// How often the margins may fail epsilon out of sample (1 - the confidence they meet it).
inline constexpr double kConfidenceMiss = 0.05;
// No margin lowers a_max below this share of it.
inline constexpr double kLeastAccelerationScale = 0.2;

struct Margins {
  std::vector<double> data_factor;  // per buoy of the scenario: plan for this x its data, >= 1
  double airspeed_mps = 0;          // above the least airspeed V* = max(|wind|, v_stall)
  double acceleration_scale = 1;    // plan within a_max x this, in (0, 1]

  static Margins none(std::size_t num_buoys);
};

// The scenario a plan with `margins` is solved for: the same, with the margins applied.
Scenario with_margins(const Scenario& sc, const Margins& margins);

// The margins one in-sample flight asks for, of a plan made with margins `m`, so that it
// would fly without failing, taking each figure to scale with its margin (a buoy's bits
// with its data factor, the largest acceleration with the acceleration scale, the airspeed
// the path needs with the airspeed margin). Not fixable: no margin helps (the battery ran
// flat: margins only add energy; or above v_max).
struct DrawNeed {
  Margins margins;
  bool fixable = true;
};

// The least margins meeting every need but `discard` of them: the unfixable ones first,
// then greedily the need whose removal lowers the cost most. The cost adds each margin as a
// share of its base: the data factors' excess weighted by each buoy's share of the data,
// the airspeed margin over V*, and the acceleration scale's shortfall from 1. nullopt when
// more needs are unfixable than may be discarded.
std::optional<Margins> margins_meeting(const std::vector<DrawNeed>& needs,
                                       const std::vector<double>& data_bits, double v_star,
                                       int discard);

// The draws the method discards of n in-sample draws with d margins at epsilon: the most k
// with P(Binomial(n, epsilon) <= k + d - 1) <= kConfidenceMiss, the scenario approach's
// bound (without its combinatorial factor): with that confidence a plan that fails at most
// k of the draws fails at most epsilon out of sample. Negative when even none is too many.
int draws_to_discard(int n, int d, double epsilon);

// In-sample draws to take at epsilon with d margins: enough that at least two may be
// discarded, at least `samples`, and at most 20 000.
int in_sample_draws(int samples, int d, double epsilon);

// What a flight of a plan made with `margins` asks of the margins (see DrawNeed); `wind` is
// the wind it was flown in.
DrawNeed need_of(const FlightResult& flight, const WindField& wind, const Scenario& sc,
                 const Margins& margins);

// The seed of the fresh draws that measure a risk-bounded plan: never the planning seed, and
// below 2^53 as every seed a scenario may state.
std::uint64_t out_of_sample_seed(std::uint64_t planning_seed);

// Plans `sc` (sc.solver.risk.max_probability set, sc.wind_uncertainty set) with
// `solve_mission` (the mission module's solve) as above, within 10 x the nominal solve's
// time. The plan's numbers are judged against `sc` itself (not the margined scenario) by the
// one evaluator; its risk is measured on sc.solver.risk.samples fresh draws of a seed the
// planning did not use (Risk::out_of_sample). When no plan meets epsilon, its status says so
// (kFailed, with the best risk found).
Plan solve_risk_bounded(const Scenario& sc, const IterationCallback& progress,
                        Plan (*solve_mission)(const Scenario&, const IterationCallback&));

}  // namespace buoyplan
