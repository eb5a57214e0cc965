#include "solver/closed_loop.h"

#include <chrono>
#include <random>
#include <stdexcept>

#include "solver/flight_sim.h"
#include "solver/replan.h"

namespace buoyplan {

const char* to_string(Policy policy) { return policy == Policy::kOpen ? "open" : "online"; }

namespace {

// How often the online policy measures the wind between its once-per-lap replans, s of
// planned flight; and by how much the measurement must move from the wind flown for to
// re-plan there and then.
constexpr double kCheckIntervalS = 10;
constexpr double kReplanWindChangeMps = 1;

// The measurement noise's own stream: not the wind's, so that the open and online policies
// meet the same wind in episode e.
constexpr std::uint64_t kMeasurementStream = 0x6d65617375726531ULL;

struct DrawnWind {
  WindField field;
  Vec2 mean;
};

DrawnWind drawn_wind(const Scenario& sc, std::uint64_t seed, int draw) {
  if (!sc.wind_uncertainty) return {constant_wind(sc.wind), sc.wind};
  return {draw_wind(sc.wind, *sc.wind_uncertainty, seed, draw),
          draw_mean_wind(sc.wind, *sc.wind_uncertainty, seed, draw)};
}

// The whole mission's flight, leg after leg: bits and energy add up, breaches gather, and
// the wind it met is kept with the mission's clock.
struct MissionFlight {
  FlightResult total;
  double time_s = 0;
  std::vector<double> wind_t;
  std::vector<Vec2> wind;

  // The wind met since `since` (s from the start), averaged over time (trapezoids).
  Vec2 average_wind_since(double since) const {
    Vec2 sum = Vec2::Zero();
    double span = 0;
    for (std::size_t n = 0; n + 1 < wind_t.size(); ++n) {
      if (wind_t[n] < since) continue;
      const double dt = wind_t[n + 1] - wind_t[n];
      sum += (wind[n] + wind[n + 1]) / 2 * dt;
      span += dt;
    }
    return span > 0 ? Vec2(sum / span) : (wind.empty() ? Vec2::Zero() : wind.back());
  }

  void add(const FlightResult& leg) {
    if (total.collected_bits.empty()) total.collected_bits.assign(leg.collected_bits.size(), 0);
    for (std::size_t k = 0; k < leg.collected_bits.size(); ++k)
      total.collected_bits[k] += leg.collected_bits[k];
    total.energy_J += leg.energy_J;
    total.duration_s += leg.duration_s;
    total.completed = total.completed && leg.completed;
    for (Breach b : leg.breaches) {
      b.time_s += time_s;
      total.breaches.push_back(b);
    }
    for (std::size_t n = 0; n < leg.wind.size() && n < leg.trajectory.t.size(); ++n) {
      wind_t.push_back(time_s + leg.trajectory.t[n]);
      wind.push_back(leg.wind[n]);
    }
    time_s += leg.duration_s;
  }
};

bool all_in(const std::vector<Buoy>& buoys, const std::vector<double>& bits) {
  for (std::size_t k = 0; k < buoys.size(); ++k)
    if (bits[k] < buoys[k].data_bits * (1 - kShortfallRelative)) return false;
  return true;
}

// A plan's next leg, flown before the next replan at the latest: its entry (the rest of
// the current lap), or its first lap when it has none; and how many laps the plan flies
// after it.
struct Leg {
  PathPart part;
  int laps_after = 0;
  double lap_s = 0;  // the plan's lap, as planned
};

Leg next_leg(const FlownPlan& plan, const Vec2& planned_wind) {
  FlyablePath whole = track_path(plan, planned_wind);
  Leg leg;
  leg.laps_after = whole.laps;
  leg.lap_s = plan.trajectory.duration_s();
  if (whole.entry.points.empty() && whole.laps > 0) {
    whole.entry = whole.lap;
    leg.laps_after -= 1;
  }
  leg.part = std::move(whole.entry);
  return leg;
}

// The segments [from, to) of a part, flown alone.
FlyablePath piece_of(const PathPart& part, std::size_t from, std::size_t to) {
  FlyablePath piece;
  piece.entry.points.assign(part.points.begin() + from, part.points.begin() + to + 1);
  piece.entry.segments.assign(part.segments.begin() + from, part.segments.begin() + to);
  piece.laps = 0;
  return piece;
}

// Where a piece that starts at segment `from` ends: after about `seconds` of planned flight.
std::size_t piece_end(const PathPart& part, std::size_t from, double seconds) {
  std::size_t to = from;
  for (double planned = 0; to < part.segments.size() && planned < seconds; ++to)
    planned += part.segments[to].step_s;
  return to;
}

// An online mission: re-planned at the start for the forecast (the gusts' reserve, before
// anything is measured), then at the end of every leg from the wind measured over it, until
// every buoy's data is in. Each replan re-times the last lap planned (a rest that ends its
// mission without a lap keeps the one before).
class OnlineEpisode {
 public:
  OnlineEpisode(const Scenario& sc, const FlownPlan& plan, const ClosedLoopOptions& opt, int draw)
      : sc_(sc), opt_(opt), wind_(drawn_wind(sc, opt.seed, draw)), flying_(plan),
        lap_source_(plan), lap_wind_(sc.wind),
        noise_(draw_seed(opt.seed ^ kMeasurementStream, draw)) {}

  Episode run(int draw) {
    Episode e;
    e.draw = draw;
    e.mean_wind = wind_.mean;
    // At the start the wind is the forecast, known as the scenario says.
    e.replans += replan(start_state(), sc_.wind, sc_.wind_uncertainty) ? 1 : 0;
    for (int leg = 1; leg <= opt_.most_legs && !done_; ++leg) {
      const Leg next = next_leg(flying_, flying_wind_);
      if (fly_leg(next, leg, e.replans)) continue;  // re-planned on the way
      if (done_) break;
      // The leg's end, a lap's end: re-plan whatever the wind did.
      if (replan(state(leg), measured(next.lap_s), measurement_uncertainty())) {
        ++e.replans;
      } else if (next.laps_after > 0) {  // nothing new to fly: the plan's laps as they are
        flying_.entry.reset();
        flying_.laps = next.laps_after;
      } else {
        break;
      }
    }
    e.collected_bits = flight_.total.collected_bits;
    e.breaches = flight_.total.breaches;
    e.outcome = judge_flight(flight_.total, sc_.buoys, sc_.params);
    return e;
  }

 private:
  // Flies a leg in pieces of about kCheckIntervalS, measuring the wind after each; true when
  // it moved by more than kReplanWindChangeMps from the wind flown for, and was re-planned
  // for. Sets done_ when the mission ends on the way.
  bool fly_leg(const Leg& leg, int lap, int& replans) {
    for (std::size_t from = 0; from < leg.part.segments.size();) {
      const std::size_t to = piece_end(leg.part, from, kCheckIntervalS);
      const double t0 = flight_.time_s;
      const WindField& field = wind_.field;
      const FlightResult flown = fly(piece_of(leg.part, from, to), sc_.buoys,
                                     [&](double t) { return field(t0 + t); }, sc_.params);
      flight_.add(flown);
      last_ = flown;
      if (!flown.completed || all_in(sc_.buoys, flight_.total.collected_bits)) {
        done_ = true;
        return false;
      }
      if (to == leg.part.segments.size()) return false;
      const Vec2 wind = measured(leg.lap_s);
      if ((wind - flying_wind_).norm() > kReplanWindChangeMps &&
          replan(state(lap), wind, measurement_uncertainty())) {
        ++replans;
        return true;
      }
      from = to;
    }
    return false;
  }

  AircraftState start_state() const {
    const Trajectory& first = flying_.entry ? *flying_.entry : flying_.trajectory;
    AircraftState s;
    s.position = first.q.front();
    s.velocity = first.v.front() + sc_.wind;
    s.lap = flying_.entry ? 0 : 1;
    s.collected_bits.assign(sc_.buoys.size(), 0.0);
    return s;
  }

  // Where the last piece flown left the aircraft, in lap `lap`.
  AircraftState state(int lap) const {
    AircraftState s;
    s.position = last_.trajectory.q.back();
    s.velocity = last_.trajectory.v.back() + last_.wind.back();
    s.time_s = flight_.time_s;
    s.lap = lap;
    s.collected_bits = flight_.total.collected_bits;
    return s;
  }

  // What the autopilot reports: the true wind averaged over the last lap (or what was flown
  // of it), plus its noise.
  Vec2 measured(double lap_s) {
    std::normal_distribution<double> noise(0, opt_.measurement_noise_mps);
    const double east = noise(noise_), north = noise(noise_);
    return flight_.average_wind_since(flight_.time_s - lap_s) + Vec2(east, north);
  }

  // A measurement's error, with the scenario's gusts on top.
  std::optional<WindUncertainty> measurement_uncertainty() const {
    WindUncertainty u = sc_.wind_uncertainty.value_or(WindUncertainty{});
    u.samples.clear();
    u.std_mps = Vec2::Constant(opt_.measurement_noise_mps);
    return u;
  }

  // Re-plans the rest from `state` in `wind`, known to within `uncertainty`; false when the
  // replan has nothing to fly.
  bool replan(const AircraftState& state, const Vec2& wind,
              const std::optional<WindUncertainty>& uncertainty) {
    ReplanRequest req;
    req.state = state;
    req.wind = wind;
    req.wind_uncertainty = uncertainty;
    req.most_risk_samples = 0;  // the loop flies the rest: it needs no risk of it
    Scenario planned = sc_;
    planned.wind = lap_wind_;
    const Replan r = buoyplan::replan(planned, lap_source_, req, Deadline::max());
    if (r.plan.trajectory.q.empty() || r.plan.status == PlanStatus::kFailed) return false;
    flying_ = flown_plan(r.plan);
    flying_wind_ = wind;
    if (r.plan.cyclical) lap_source_ = flying_, lap_wind_ = wind;
    return true;
  }

  const Scenario& sc_;
  const ClosedLoopOptions& opt_;
  DrawnWind wind_;
  FlownPlan flying_;        // what the aircraft flies next
  Vec2 flying_wind_ = sc_.wind;
  FlownPlan lap_source_;    // the last plan with a lap, which replans re-time
  Vec2 lap_wind_;
  std::mt19937_64 noise_;
  MissionFlight flight_;
  FlightResult last_;  // the last piece flown
  bool done_ = false;
};

Episode open_episode(const Scenario& sc, const FlyablePath& path, const ClosedLoopOptions& opt,
                     int draw) {
  const DrawnWind wind = drawn_wind(sc, opt.seed, draw);
  const FlightResult flown = fly(path, sc.buoys, wind.field, sc.params);
  Episode e;
  e.draw = draw;
  e.mean_wind = wind.mean;
  e.collected_bits = flown.collected_bits;
  e.breaches = flown.breaches;
  e.outcome = judge_flight(flown, sc.buoys, sc.params);
  return e;
}

}  // namespace

std::vector<Episode> fly_episodes(const Scenario& sc, const FlownPlan& plan,
                                  const ClosedLoopOptions& opt) {
  if (opt.policy == Policy::kOnline && !std::holds_alternative<CyclicalMission>(sc.mission))
    throw std::invalid_argument("the online policy re-plans a cyclical plan's laps");
  std::vector<Episode> episodes;
  const FlyablePath path = track_path(plan, sc.wind);
  for (int e = 0; e < opt.episodes; ++e)
    episodes.push_back(opt.policy == Policy::kOpen ? open_episode(sc, path, opt, e)
                                                   : OnlineEpisode(sc, plan, opt, e).run(e));
  return episodes;
}

Risk summarise_episodes(const Scenario& sc, const std::vector<Episode>& episodes,
                        std::uint64_t seed) {
  std::vector<FlightOutcome> outcomes;
  for (const Episode& e : episodes) outcomes.push_back(e.outcome);
  return summarise_risk(outcomes, seed, true, sc.params.battery_J.has_value());
}

}  // namespace buoyplan
