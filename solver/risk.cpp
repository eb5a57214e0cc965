#include "solver/risk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>

namespace buoyplan {
namespace {

// The 97.5 % point of the standard normal: a two-sided 95 % interval.
constexpr double kZ95 = 1.959963984540054;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The mean wind of one draw, the first numbers of its generator.
Vec2 mean_wind(const Vec2& forecast, const WindUncertainty& u, std::mt19937_64& rng) {
  if (u.ensemble()) {
    std::uniform_int_distribution<std::size_t> member(0, u.samples.size() - 1);
    return u.samples[member(rng)];
  }
  std::normal_distribution<double> normal;
  const double east = normal(rng), north = normal(rng);
  return forecast + Vec2(u.std_mps.x() * east, u.std_mps.y() * north);
}

// Gusts about a mean: the Gauss-Markov process on its grid, extended as far as it is read.
// Shared by the copies of the WindField that holds it (std::function copies its target).
class GustField {
 public:
  GustField(const Vec2& mean, double sigma, double tau_s, std::mt19937_64 rng)
      : mean_(mean), sigma_(sigma), phi_(std::exp(-kGustGridStep_s / tau_s)), rng_(std::move(rng)) {
    grid_.push_back(sigma_ * Vec2(normal_(rng_), normal_(rng_)));  // stationary start
  }

  Vec2 at(double t) {
    if (!std::isfinite(t))
      throw std::invalid_argument("the wind is read at a time that is not finite");
    const double k = std::max(t, 0.0) / kGustGridStep_s;
    const auto below = static_cast<std::size_t>(k);
    while (grid_.size() < below + 2) extend();
    const double frac = k - static_cast<double>(below);
    return mean_ + (1 - frac) * grid_[below] + frac * grid_[below + 1];
  }

 private:
  void extend() {
    const double innovation = sigma_ * std::sqrt(1 - phi_ * phi_);
    const Vec2 xi(normal_(rng_), normal_(rng_));
    grid_.push_back(phi_ * grid_.back() + innovation * xi);
  }

  Vec2 mean_;
  double sigma_, phi_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  std::vector<Vec2> grid_;
};

// The nearest-rank p-quantile of sorted values: the ceil(p n)-th smallest.
double quantile(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

Spread spread_of(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  Spread s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  s.p50 = quantile(values, 0.50);
  s.p95 = quantile(values, 0.95);
  s.max = values.back();
  return s;
}

template <class Hit>
Probability probability_of(const std::vector<FlightOutcome>& outcomes, Hit hit) {
  const auto hits = std::count_if(outcomes.begin(), outcomes.end(), hit);
  return wilson(static_cast<int>(hits), static_cast<int>(outcomes.size()));
}

// A flight that flew nothing collected nothing (fly() leaves its bits empty).
double collected(const FlightResult& flight, std::size_t buoy) {
  return buoy < flight.collected_bits.size() ? flight.collected_bits[buoy] : 0.0;
}

}  // namespace

std::uint64_t draw_seed(std::uint64_t seed, int draw) {
  return splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(draw));
}

Vec2 draw_mean_wind(const Vec2& forecast, const WindUncertainty& u, std::uint64_t seed, int draw) {
  std::mt19937_64 rng(draw_seed(seed, draw));
  return mean_wind(forecast, u, rng);
}

WindField draw_wind(const Vec2& forecast, const WindUncertainty& u, std::uint64_t seed, int draw) {
  std::mt19937_64 rng(draw_seed(seed, draw));
  const Vec2 mean = mean_wind(forecast, u, rng);
  if (u.gust_std_mps == 0) return constant_wind(mean);
  if (!(u.gust_std_mps > 0 && u.gust_time_s > 0))
    throw std::invalid_argument("gusts need gust_std_mps >= 0 and gust_time_s > 0");
  auto gusts = std::make_shared<GustField>(mean, u.gust_std_mps, u.gust_time_s, std::move(rng));
  return [gusts](double t) { return gusts->at(t); };
}

FlightOutcome judge_flight(const FlightResult& flight, const std::vector<Buoy>& buoys,
                           const Parameters& params) {
  FlightOutcome o;
  o.energy_J = flight.energy_J;
  o.duration_s = flight.duration_s;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < buoys.size(); ++k)
    if (buoys[k].data_bits > 0) least = std::min(least, collected(flight, k) / buoys[k].data_bits);
  o.worst_fraction = std::isfinite(least) ? least : 1.0;
  o.data_shortfall = o.worst_fraction < 1 - kShortfallRelative;
  o.envelope = !flight.breaches.empty() || !flight.completed;
  o.battery = params.battery_J && flight.energy_J > *params.battery_J;
  return o;
}

Probability wilson(int hits, int n) {
  if (n < 1 || hits < 0 || hits > n)
    throw std::invalid_argument("wilson needs 0 <= hits <= n, n >= 1");
  const double p = static_cast<double>(hits) / n;
  const double z2n = kZ95 * kZ95 / n;
  const double center = (p + z2n / 2) / (1 + z2n);
  const double half = kZ95 / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4 * n));
  Probability out;
  out.value = p;
  // The interval's end at 0 or n is exactly 0 or 1; rounding must not leave it off by 1e-17.
  out.ci95_low = hits == 0 ? 0.0 : std::max(0.0, center - half);
  out.ci95_high = hits == n ? 1.0 : std::min(1.0, center + half);
  return out;
}

Risk summarise_risk(const std::vector<FlightOutcome>& outcomes, std::uint64_t seed,
                    bool out_of_sample, bool battery_known) {
  if (outcomes.empty()) throw std::invalid_argument("a risk needs at least one flight");
  Risk r;
  r.samples = static_cast<int>(outcomes.size());
  r.seed = seed;
  r.out_of_sample = out_of_sample;
  r.any = probability_of(outcomes, [](const FlightOutcome& o) { return o.any(); });
  r.data_shortfall =
      probability_of(outcomes, [](const FlightOutcome& o) { return o.data_shortfall; });
  r.envelope = probability_of(outcomes, [](const FlightOutcome& o) { return o.envelope; });
  if (battery_known)
    r.battery = probability_of(outcomes, [](const FlightOutcome& o) { return o.battery; });
  std::vector<double> energy, duration, worst;
  for (const FlightOutcome& o : outcomes) {
    energy.push_back(o.energy_J);
    duration.push_back(o.duration_s);
    worst.push_back(o.worst_fraction);
  }
  r.energy_J = spread_of(std::move(energy));
  r.duration_s = spread_of(std::move(duration));
  std::sort(worst.begin(), worst.end());
  r.worst_fraction_p5 = quantile(worst, 0.05);
  r.worst_fraction_min = worst.front();
  return r;
}

FlownPlan flown_plan(const Plan& plan) {
  FlownPlan f{plan.trajectory, plan.schedule, 1, std::nullopt, {}};
  if (!plan.cyclical) return f;
  f.laps = plan.cyclical->laps;
  if (plan.cyclical->entry) {
    f.entry = plan.cyclical->entry->trajectory;
    f.entry_schedule = plan.cyclical->entry->schedule;
  }
  return f;
}

std::optional<Risk> measure_risk(const Scenario& sc, const FlownPlan& plan, const RiskOptions& opt,
                                 bool out_of_sample, const std::function<bool(int)>& keep_going) {
  if (plan.trajectory.q.empty()) throw std::invalid_argument("the plan has no trajectory to fly");
  const FlightRoute route(track_path(plan, sc.wind));
  const WindUncertainty certain;  // no error, no gusts: the forecast itself
  const WindUncertainty& u = sc.wind_uncertainty ? *sc.wind_uncertainty : certain;
  std::vector<FlightOutcome> outcomes;
  outcomes.reserve(static_cast<std::size_t>(opt.samples));
  for (int draw = 0; draw < opt.samples; ++draw) {
    if (keep_going && !keep_going(draw)) return std::nullopt;
    const FlightResult flight =
        fly(route, sc.buoys, draw_wind(sc.wind, u, opt.seed, draw), sc.params);
    outcomes.push_back(judge_flight(flight, sc.buoys, sc.params));
  }
  return summarise_risk(outcomes, opt.seed, out_of_sample, sc.params.battery_J.has_value());
}

bool carries_risk(const Scenario& sc, const FlownPlan& plan) {
  return sc.wind_uncertainty && !plan.trajectory.q.empty();
}

std::optional<Risk> risk_as_flown(const Scenario& sc, const FlownPlan& plan,
                                  const std::function<bool(int)>& keep_going) {
  if (!carries_risk(sc, plan)) return std::nullopt;
  return measure_risk(sc, plan, sc.solver.risk, false, keep_going);
}

}  // namespace buoyplan
