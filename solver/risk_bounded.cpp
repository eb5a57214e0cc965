#include "solver/risk_bounded.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "solver/flight_sim.h"
#include "solver/internal/clock.h"
#include "solver/number_text.h"
#include "solver/progress.h"
#include "solver/refine.h"
#include "solver/risk.h"
#include "solver/solve.h"

namespace buoyplan {

Margins Margins::none(std::size_t num_buoys) {
  Margins m;
  m.data_factor.assign(num_buoys, 1.0);
  return m;
}

Scenario with_margins(const Scenario& sc, const Margins& margins) {
  Scenario out = sc;
  for (std::size_t k = 0; k < out.buoys.size(); ++k)
    out.buoys[k].data_bits *= margins.data_factor[k];
  if (margins.airspeed_mps > 0)
    out.params.v_stall = min_airspeed(sc.params, sc.wind) + margins.airspeed_mps;
  out.params.a_max *= margins.acceleration_scale;
  return out;
}

namespace {

// P(X <= m) for X ~ Binomial(n, p), summed in logarithms (0.95^20000 underflows).
double binomial_cdf(int m, int n, double p) {
  double sum = 0;
  for (int i = 0; i <= std::min(m, n); ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                    i * std::log(p) + (n - i) * std::log1p(-p));
  return sum;
}

}  // namespace

int draws_to_discard(int n, int d, double epsilon) {
  int k = -1;
  while (k + 1 <= n && binomial_cdf(k + d, n, epsilon) <= kConfidenceMiss) ++k;
  return k;
}

int in_sample_draws(int samples, int d, double epsilon) {
  constexpr int kMostDraws = 20000;
  constexpr int kFewestDiscarded = 2;
  int n = std::clamp(samples, 1, kMostDraws);
  while (n < kMostDraws && draws_to_discard(n, d, epsilon) < kFewestDiscarded)
    n = std::min(kMostDraws, n + std::max(1, n / 50));
  return n;
}

namespace {

// One number per margin, larger = more margin: the data factors, the airspeed margin, and
// the acceleration scale's shortfall from 1. So every margin is met by the largest need.
constexpr std::size_t kAirspeed = 0, kAcceleration = 1, kFirstBuoy = 2;

// What a flight the wind stopped asks beyond the crosswind that stopped it (m/s).
constexpr double kAirspeedStepMps = 0.5;
// A buoy's data does not scale exactly with its factor (the plan changes with it): this much
// more than the proportional need keeps the draws on the edge from failing by a hair.
constexpr double kDataSpare = 2e-3;
// A buoy a flight collected nothing from: no factor helps, and this one is never chosen
// while another draw may be discarded instead.
constexpr double kNoDataFactor = 1e9;

double coordinate(const Margins& m, std::size_t j) {
  if (j == kAirspeed) return m.airspeed_mps;
  if (j == kAcceleration) return 1 - m.acceleration_scale;
  return m.data_factor[j - kFirstBuoy];
}

void set_coordinate(Margins& m, std::size_t j, double value) {
  if (j == kAirspeed) m.airspeed_mps = value;
  else if (j == kAcceleration) m.acceleration_scale = 1 - value;
  else m.data_factor[j - kFirstBuoy] = value;
}

// Each margin's cost per unit: the share of its base it adds (see margins_meeting).
std::vector<double> unit_costs(const std::vector<double>& data_bits, double v_star) {
  double total = 0;
  for (double q : data_bits) total += q;
  std::vector<double> w{1 / v_star, 1.0};
  for (double q : data_bits) w.push_back(total > 0 ? q / total : 0);
  return w;
}

}  // namespace

std::optional<Margins> margins_meeting(const std::vector<DrawNeed>& needs,
                                       const std::vector<double>& data_bits, double v_star,
                                       int discard) {
  std::vector<const Margins*> kept;
  for (const DrawNeed& n : needs)
    if (n.fixable) kept.push_back(&n.margins);
  int budget = discard - static_cast<int>(needs.size() - kept.size());
  if (budget < 0) return std::nullopt;
  Margins out = Margins::none(data_bits.size());
  if (kept.empty()) return out;

  // Per margin, the needs from the largest down, as far as the budget can reach: the margin
  // after removals is the first of its list not removed.
  const std::size_t dims = kFirstBuoy + data_bits.size();
  const std::size_t depth = std::min(kept.size(), static_cast<std::size_t>(budget) + 1);
  std::vector<std::vector<std::size_t>> order(dims);
  for (std::size_t j = 0; j < dims; ++j) {
    std::vector<std::size_t>& o = order[j];
    o.resize(kept.size());
    for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
    std::partial_sort(o.begin(), o.begin() + depth, o.end(), [&](std::size_t a, std::size_t b) {
      return coordinate(*kept[a], j) > coordinate(*kept[b], j);
    });
    o.resize(depth);
  }
  std::vector<bool> removed(kept.size(), false);
  const auto top = [&](std::size_t j) {
    for (std::size_t i : order[j])
      if (!removed[i]) return i;
    return order[j].back();  // unreachable while fewer than depth are removed
  };
  const std::vector<double> cost = unit_costs(data_bits, v_star);
  const auto total_cost = [&] {
    double c = 0;
    for (std::size_t j = 0; j < dims; ++j) c += cost[j] * coordinate(*kept[top(j)], j);
    return c;
  };
  for (; budget > 0; --budget) {
    const double now = total_cost();
    std::optional<std::size_t> best;
    double best_cost = now;
    for (std::size_t j = 0; j < dims; ++j) {
      const std::size_t candidate = top(j);
      removed[candidate] = true;
      const double c = total_cost();
      removed[candidate] = false;
      if (c < best_cost) best_cost = c, best = candidate;
    }
    if (!best) break;
    removed[*best] = true;
  }
  for (std::size_t j = 0; j < dims; ++j) set_coordinate(out, j, coordinate(*kept[top(j)], j));
  for (double& f : out.data_factor) f = std::max(f, 1.0);
  out.airspeed_mps = std::max(out.airspeed_mps, 0.0);
  out.acceleration_scale = std::clamp(out.acceleration_scale, kLeastAccelerationScale, 1.0);
  return out;
}

DrawNeed need_of(const FlightResult& flight, const WindField& wind, const Scenario& sc,
                 const Margins& margins) {
  DrawNeed need{margins, true};
  const Parameters& p = sc.params;
  if (p.battery_J && flight.energy_J > *p.battery_J) need.fixable = false;
  for (const Breach& b : flight.breaches) {
    if (b.kind == BreachKind::kAboveMaxAirspeed) need.fixable = false;
    // The wind stopped the flight where it outran the airspeed: that much more, and a
    // little, since nothing after that point was flown to say what else it needs.
    if (b.kind == BreachKind::kCannotHoldPath)
      need.margins.airspeed_mps = margins.airspeed_mps + b.worst_excess + kAirspeedStepMps;
  }
  if (!flight.completed) return need;

  for (std::size_t k = 0; k < sc.buoys.size(); ++k) {
    const double q = sc.buoys[k].data_bits;
    const double f = q > 0 ? flight.collected_bits[k] / q : 1.0;
    need.margins.data_factor[k] =
        f > 0 ? std::max(1.0, margins.data_factor[k] / f * (1 + kDataSpare)) : kNoDataFactor;
  }
  const Trajectory& t = flight.trajectory;
  double largest_a = 0;
  for (const Vec2& a : t.a) largest_a = std::max(largest_a, a.norm());
  if (largest_a > 0)
    need.margins.acceleration_scale =
        std::min(1.0, margins.acceleration_scale * p.a_max / largest_a);
  // The least room the airspeed had, above stall and above the crosswind the path needs.
  double room = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < t.v.size(); ++n) {
    const double airspeed = t.v[n].norm();
    const Vec2 w = wind(t.t[n]);
    const Vec2 ground = t.v[n] + w;
    const double g = ground.norm();
    const double cross = g > 0 ? std::abs(ground.x() * w.y() - ground.y() * w.x()) / g : 0.0;
    room = std::min({room, airspeed - p.v_stall, airspeed - cross});
  }
  need.margins.airspeed_mps = std::max(0.0, margins.airspeed_mps - room);
  return need;
}

std::uint64_t out_of_sample_seed(std::uint64_t planning_seed) {
  // splitmix64's golden-ratio increment, modulo 2^53: a seed a JSON reader holds exactly
  // (solver.risk.seed's range), so the plan's risk can be drawn again from its document.
  constexpr std::uint64_t kSeeds = 1ULL << 53;
  return (planning_seed % kSeeds + (0x9E3779B97F4A7C15ULL % kSeeds)) % kSeeds;
}

namespace {

// A plan made for the scenario with margins, judged against the scenario itself: every
// evaluation again by the one evaluator, the user's data and parameters echoed.
void judge_against(Plan& plan, const Scenario& sc, const Margins& margins) {
  const MissionEvaluation verdict = evaluate_mission(sc, flown_plan(plan));
  plan.params = sc.params;
  plan.energy_J = verdict.total.energy_J;
  if (plan.cyclical) {
    plan.evaluation = verdict.main;
    plan.cyclical->mission = verdict.total;
    if (plan.cyclical->entry && verdict.entry) plan.cyclical->entry->evaluation = *verdict.entry;
  } else {
    plan.evaluation = verdict.total;
  }
  std::map<std::string, double> factor;
  for (std::size_t k = 0; k < sc.buoys.size(); ++k) factor[sc.buoys[k].id] = margins.data_factor[k];
  for (Leg& leg : plan.legs)
    for (Buoy& b : leg.buoys) b.data_bits /= factor[b.id];
}

// The in-sample flights of one plan: each draw's need and whether it failed as flown.
struct InSample {
  std::vector<DrawNeed> needs;
  int failures = 0;
  double mean_energy_J = 0;
};

class RiskBoundedSolve {
 public:
  RiskBoundedSolve(const Scenario& sc, const IterationCallback& progress,
                   Plan (*solve_mission)(const Scenario&, const IterationCallback&))
      : sc_(sc), progress_(progress), solve_mission_(solve_mission),
        epsilon_(*sc.solver.risk.max_probability), start_(internal::Clock::now()) {}

  Plan run() {
    Margins margins = Margins::none(sc_.buoys.size());
    Plan plan = solve_with(margins, "nominal");
    nominal_s_ = elapsed_s();
    if (!flyable(plan)) return plan;
    // At most 10 x the nominal solve: each round is a solve and its in-sample flights.
    for (int round = 1; round <= kMostRounds && !stopped_; ++round) {
      const InSample flown = fly_in_sample(plan, margins);
      if (stopped_) break;
      ++rounds_;
      const int discard = draws_to_discard(draws_, active_margins(margins), epsilon_);
      consider(plan, margins, flown, discard);
      std::optional<Margins> next = margins_meeting(flown.needs, data_bits(),
                                                    min_airspeed(sc_.params, sc_.wind), discard);
      // A margin changes the plan, and what the draws need with it; when that made things
      // worse, go back half way toward the best margins so far.
      if (next && flown.failures > best_failures_) next = halfway(best_margins_, margins);
      if (!next || same(*next, margins) || !time_for_a_round()) break;
      margins = *next;
      plan = solve_with(margins, "margins " + std::to_string(round));
      if (!flyable(plan)) break;
    }
    if (!best_) return cancelled(std::move(plan));
    return finish();
  }

 private:
  static constexpr int kMostRounds = 6;

  // The nominal solve has the scenario's time limit; a margined one what is left of it and of
  // the 10 x budget, keeping back a round's worth for the fresh draws.
  Plan solve_with(const Margins& margins, const std::string& name) {
    Scenario s = with_margins(sc_, margins);
    double left = sc_.solver.time_limit_s - elapsed_s();
    if (nominal_s_ > 0) left = std::min(left, budget_s() - elapsed_s() - draws_s_);
    s.solver.time_limit_s = std::max(1e-3, left);
    const IterationCallback part = part_of(progress_, name);
    Plan plan = solve_mission_(s, [&](const IterationSummary& it) {
      if (part && !part(it)) stopped_ = true;
      return !stopped_;
    });
    judge_against(plan, sc_, margins);
    return plan;
  }

  static bool flyable(const Plan& plan) {
    return plan.status == PlanStatus::kOptimal || plan.status == PlanStatus::kFeasible;
  }

  InSample fly_in_sample(const Plan& plan, const Margins& margins) {
    const int d = active_margins(margins) + 1;  // room for one more margin to come in
    draws_ = in_sample_draws(sc_.solver.risk.samples, std::max(d, 3), epsilon_);
    const FlightRoute route(track_path(flown_plan(plan), sc_.wind));
    const double started_s = elapsed_s();
    InSample out;
    for (int draw = 0; draw < draws_; ++draw) {
      if (draw % kReportEvery == 0 && !report("risk", draw)) return out;
      const WindField wind = draw_wind(sc_.wind, *sc_.wind_uncertainty, sc_.solver.risk.seed, draw);
      const FlightResult flight = fly(route, sc_.buoys, wind, sc_.params);
      out.needs.push_back(need_of(flight, wind, sc_, margins));
      out.failures += judge_flight(flight, sc_.buoys, sc_.params).any();
      out.mean_energy_J += flight.energy_J / draws_;
    }
    // The fresh draws are as many or fewer, of a plan like this one.
    draws_s_ = (elapsed_s() - started_s) * sc_.solver.risk.samples / draws_;
    return out;
  }

  // The plan is a candidate when its own in-sample failures are within what may be
  // discarded; the best is the one of least expected energy. Without any, the one that
  // fails least, to report.
  void consider(const Plan& plan, const Margins& margins, const InSample& flown, int discard) {
    const bool meets = discard >= 0 && flown.failures <= discard;
    const auto better = [&] {
      if (!best_) return true;
      if (meets != best_meets_) return meets;
      return meets ? flown.mean_energy_J < best_energy_J_ : flown.failures < best_failures_;
    };
    if (!better()) return;
    best_ = plan, best_margins_ = margins, best_meets_ = meets;
    best_energy_J_ = flown.mean_energy_J, best_failures_ = flown.failures;
  }

  // Stopped before any plan was flown: the one solved, as far as it got.
  static Plan cancelled(Plan plan) {
    plan.status = PlanStatus::kCancelled;
    plan.message = "cancelled before the plan's risk was measured";
    return plan;
  }

  Plan finish() {
    Plan plan = std::move(*best_);
    RiskOptions fresh = sc_.solver.risk;
    fresh.seed = out_of_sample_seed(sc_.solver.risk.seed);
    plan.risk = measure_risk(sc_, flown_plan(plan), fresh, true, [&](int done) {
      return done % kReportEvery != 0 || report("risk (fresh draws)", done);
    });
    // The fresh draws are the verdict: the in-sample ones chose the plan, and say no more.
    if (!plan.risk) plan.status = PlanStatus::kCancelled, plan.message = "cancelled";
    else if (plan.risk->any.value > epsilon_)
      plan.status = PlanStatus::kFailed,
      plan.message = no_plan_message(*plan.risk) + "; " + margins_message();
    else
      plan.status = PlanStatus::kFeasible, plan.message = margins_message();
    plan.summary.wall_s = elapsed_s();
    return plan;
  }

  std::string no_plan_message(const Risk& r) const {
    return "no plan met solver.risk.max_probability " + number_text(epsilon_) +
           ": the best found fails with probability " + number_text(r.any.value) +
           " (95 % interval " + number_text(r.any.ci95_low) + "-" + number_text(r.any.ci95_high) +
           ", fresh draws)";
  }

  std::string margins_message() const {
    std::string text = "risk-bounded: planned with margins (data x";
    for (std::size_t k = 0; k < best_margins_.data_factor.size(); ++k)
      text += (k ? ", " : " ") + number_text(best_margins_.data_factor[k]);
    return text + "; airspeed +" + number_text(best_margins_.airspeed_mps) + " m/s; a_max x " +
           number_text(best_margins_.acceleration_scale) + ")";
  }

  bool report(const char* phase, int done) {
    if (progress_ && !progress_(IterationSummary::of_phase(phase, done, best_energy(), elapsed_s())))
      stopped_ = true;
    return !stopped_;
  }

  double best_energy() const { return best_ ? best_->energy_J : IterationSummary::kUnknown; }
  std::vector<double> data_bits() const {
    std::vector<double> q;
    for (const Buoy& b : sc_.buoys) q.push_back(b.data_bits);
    return q;
  }
  static int active_margins(const Margins& m) {
    int d = (m.airspeed_mps > 0) + (m.acceleration_scale < 1);
    for (double f : m.data_factor) d += f > 1;
    return d;
  }
  static bool same(const Margins& a, const Margins& b) {
    constexpr double kClose = 1e-3;
    bool close = std::abs(a.airspeed_mps - b.airspeed_mps) < kClose &&
                 std::abs(a.acceleration_scale - b.acceleration_scale) < kClose;
    for (std::size_t k = 0; k < a.data_factor.size(); ++k)
      close = close && std::abs(a.data_factor[k] - b.data_factor[k]) < kClose;
    return close;
  }
  // One more round fits when the rounds so far leave room for another of the same length
  // and the fresh draws within 10 x the nominal solve.
  bool time_for_a_round() const {
    const double per_round = (elapsed_s() - nominal_s_) / std::max(rounds_, 1);
    return elapsed_s() + per_round + draws_s_ < budget_s();
  }
  double budget_s() const { return kTimesNominal * nominal_s_; }

  static Margins halfway(const Margins& a, const Margins& b) {
    Margins m = a;
    for (std::size_t k = 0; k < m.data_factor.size(); ++k)
      m.data_factor[k] = (a.data_factor[k] + b.data_factor[k]) / 2;
    m.airspeed_mps = (a.airspeed_mps + b.airspeed_mps) / 2;
    m.acceleration_scale = (a.acceleration_scale + b.acceleration_scale) / 2;
    return m;
  }
  double elapsed_s() const { return internal::seconds_since(start_); }

  static constexpr int kReportEvery = 200;
  static constexpr double kTimesNominal = 10;

  const Scenario& sc_;
  const IterationCallback& progress_;
  Plan (*solve_mission_)(const Scenario&, const IterationCallback&);
  const double epsilon_;
  const internal::Clock::time_point start_;
  double nominal_s_ = 0;
  int draws_ = 0;
  int rounds_ = 0;       // in-sample flights done
  double draws_s_ = 0;   // what the fresh draws will take, by the last in-sample ones
  bool stopped_ = false;
  std::optional<Plan> best_;
  Margins best_margins_;
  bool best_meets_ = false;
  double best_energy_J_ = 0;
  int best_failures_ = 0;
};

}  // namespace

Plan solve_risk_bounded(const Scenario& sc, const IterationCallback& progress,
                        Plan (*solve_mission)(const Scenario&, const IterationCallback&)) {
  return RiskBoundedSolve(sc, progress, solve_mission).run();
}

}  // namespace buoyplan
