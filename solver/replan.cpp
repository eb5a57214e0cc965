#include "solver/replan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Dense>

#include "solver/evaluate.h"
#include "solver/refine.h"
#include "solver/risk.h"
#include "solver/solve.h"
#include "solver/validation.h"

namespace buoyplan {
namespace {

using Clock = std::chrono::steady_clock;

// The time scales tried: the lap flown from 4x as fast to 4x as slow, 1 % apart.
constexpr double kLeastScale = 0.25, kMostScale = 4.0;
constexpr int kScalesTried = 280;
// The share of the time left before the deadline the risk's draws may take: the answer
// must still be rendered and sent.
constexpr double kRiskShareOfTimeLeft = 0.5;
// The risk's pilot: flown first to time one draw.
constexpr int kPilotSamples = 8;
// How much the join weighs a ground-velocity mismatch against distance: seconds of flight.
constexpr double kJoinVelocityWeightS = 3;

// The lap as it is re-timed: slot s T, ground velocities (v + w) / s, accelerations a / s^2.
Vec2 retimed_airspeed(const Vec2& v, const Vec2& planned_wind, const Vec2& wind, double s) {
  return (v + planned_wind) / s - wind;
}

Trajectory retimed(const Trajectory& lap, const Vec2& planned_wind, const Vec2& wind, double s) {
  Trajectory t = lap;
  t.slot_s = lap.slot_s * s;
  for (Vec2& v : t.v) v = retimed_airspeed(v, planned_wind, wind, s);
  for (Vec2& a : t.a) a /= s * s;
  return t;
}

// The lap's point nearest the aircraft, ground velocity counted as distance flown in
// kJoinVelocityWeightS: an 8-shape passes its crossing twice, in two headings.
int nearest_point(const Trajectory& lap, const Vec2& planned_wind, const AircraftState& state) {
  int best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (int n = 0; n + 1 < static_cast<int>(lap.q.size()); ++n) {
    const Vec2 ground = lap.v[n] + planned_wind;
    const double score = (lap.q[n] - state.position).squaredNorm() +
                         std::pow(kJoinVelocityWeightS, 2) * (ground - state.velocity).squaredNorm();
    if (score < best_score) best = n, best_score = score;
  }
  return best;
}

// Where the aircraft joins the lap: the lap's point nearest it, and how far past it the
// aircraft is, in slots.
struct Join {
  int nearest = 0;
  double fraction = 0;
};

Join join_of(const Trajectory& lap, const Vec2& planned_wind, const AircraftState& state) {
  Join j;
  j.nearest = nearest_point(lap, planned_wind, state);
  const Vec2 along = lap.q[j.nearest + 1] - lap.q[j.nearest];
  if (along.squaredNorm() > 0)
    j.fraction = std::clamp((state.position - lap.q[j.nearest]).dot(along) / along.squaredNorm(),
                            0.0, 1.0);
  return j;
}

// What the wind may add to a planned point as it is flown, kept in reserve when a re-timing
// is chosen (never in the evaluator's verdict): a wind g m/s off the one planned for changes
// the airspeed by about g (a gust is faster than the autopilot's airspeed loop) and the
// ground speed by up to g, so the acceleration a turn needs by the factor
// (1 + g / ground speed)^2.
struct WindReserve {
  double wind_mps = 0;

  double airspeed_mps() const { return wind_mps; }
  double acceleration_factor(double ground_speed) const {
    return ground_speed > 0 ? std::pow(1 + wind_mps / ground_speed, 2) : 1.0;
  }
};

// How many sigmas the reserve holds: a point's wind beyond it about once in 80.
constexpr double kReserveSigmas = 2.5;

// The 1-sigma wind error of the wind planned for, per axis at most: the mean's error (or the
// ensemble's spread) and the gusts together.
double wind_sigma(const WindUncertainty& u) {
  Vec2 spread = u.std_mps;
  if (u.ensemble()) {
    Vec2 mean = Vec2::Zero();
    for (const Vec2& m : u.samples) mean += m;
    mean /= static_cast<double>(u.samples.size());
    Vec2 var = Vec2::Zero();
    for (const Vec2& m : u.samples) var += (m - mean).cwiseAbs2();
    spread = (var / static_cast<double>(u.samples.size())).cwiseSqrt();
  }
  return std::hypot(spread.maxCoeff(), u.gust_std_mps);
}

WindReserve reserve_for(const std::optional<WindUncertainty>& u) {
  return {u ? kReserveSigmas * wind_sigma(*u) : 0.0};
}

// The joining slots tried, fewest first: a change of ground speed or an aircraft off the
// lap may need more than two to stay within a_max.
constexpr int kJoinSlots[] = {2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};

// k slots of h seconds from the aircraft (q0, v0) to the re-timed lap's point at (qk, vk):
// each slot's acceleration is the lap's own there (base) plus a correction, the corrections
// of least weighted norm that meet both ends by (P)'s dynamics exactly. A slot's weight is
// its slack under a_max, squared, so that the lap's hardest turns are corrected least.
//   vk = v0 + h sum(a_i);  qk = q0 + k h (v0 + w) + h^2 sum((k - i - 1/2) a_i).
std::vector<Vec2> joining_accelerations(const std::vector<Vec2>& base, const Vec2& q0,
                                        const Vec2& v0, const Vec2& qk, const Vec2& vk,
                                        const Vec2& wind, double h, double a_max) {
  const int k = static_cast<int>(base.size());
  Eigen::Matrix2Xd J(2, k);
  Eigen::VectorXd weight(k);
  for (int i = 0; i < k; ++i) {
    J(0, i) = h;
    J(1, i) = h * h * (k - i - 0.5);
    weight(i) = std::pow(std::max(a_max - base[i].norm(), 0.05 * a_max), 2);
  }
  Eigen::Matrix2d residual;  // rows: velocity, position; columns: east, north
  Vec2 v_end = v0, q_end = q0 + k * h * (v0 + wind);
  for (int i = 0; i < k; ++i) {
    v_end += h * base[i];
    q_end += J(1, i) * base[i];
  }
  residual.row(0) = (vk - v_end).transpose();
  residual.row(1) = (qk - q_end).transpose();
  const Eigen::Matrix2Xd JW = J * weight.asDiagonal();
  const Eigen::Matrix2d multipliers = (JW * J.transpose()).ldlt().solve(residual);
  const Eigen::MatrixX2d correction = JW.transpose() * multipliers;  // k x 2
  std::vector<Vec2> a(base);
  for (int i = 0; i < k; ++i) a[i] += correction.row(i).transpose();
  return a;
}

// The rest of the current lap at scale s: k joining slots from the aircraft to the re-timed
// lap's point k past the nearest (wrapping into the next lap), then that lap's points to its
// end. The joining slots last, together, the plan's time to that point at the mean of the
// aircraft's timing and the new one; the first k with every acceleration within a_max is
// taken (with the wind's reserve), else the one of least excess. Each slot is shared among the buoys as the plan's
// slot there is.
struct RestOfLap {
  Trajectory trajectory;
  Schedule schedule;
  int joining_slots = 2;
  bool join_in_envelope = false;
};

RestOfLap rest_of_lap(const Trajectory& lap, const Schedule& sched, const Trajectory& retimed_lap,
                      const Vec2& wind, const Parameters& params, const AircraftState& state,
                      const Join& j, double s, const WindReserve& reserve) {
  const int last = static_cast<int>(lap.q.size()) - 1;  // N + 1, the first point again
  auto wrap = [&](int n) { return n % last; };          // a point or slot of the lap
  const double tol = Tolerances{}.acceleration_mps2;
  RestOfLap best;
  double best_excess = std::numeric_limits<double>::infinity();
  for (int k : kJoinSlots) {
    if (k > last) break;
    const int target = wrap(j.nearest + k - 1) + 1;  // in 1..N+1
    const double h = (k - j.fraction) * lap.slot_s * (1 + s) / 2 / k;
    std::vector<Vec2> base;
    for (int i = 0; i < k; ++i) base.push_back(retimed_lap.a[wrap(j.nearest + i)]);
    const Vec2 v0 = state.velocity - wind;
    const std::vector<Vec2> a =
        joining_accelerations(base, state.position, v0, retimed_lap.q[target],
                              retimed_lap.v[target], wind, h, params.a_max);
    double excess = 0;
    for (int i = 0; i < k; ++i) {
      const double ground = (retimed_lap.v[wrap(j.nearest + i)] + wind).norm();
      excess = std::max(excess, a[i].norm() * reserve.acceleration_factor(ground) - params.a_max);
    }
    if (excess >= best_excess) continue;
    best_excess = excess;
    RestOfLap r;
    r.joining_slots = k;
    r.join_in_envelope = excess <= tol;
    Trajectory& t = r.trajectory;
    t.q = {state.position};
    t.v = {v0};
    t.t = {0};
    const int slots = k + (last - target);
    r.schedule.tau.resize(slots, sched.tau.cols());
    for (int i = 0; i < k; ++i) {
      t.a.push_back(a[i]);
      t.q.push_back(t.q.back() + (t.v.back() + wind) * h + a[i] * h * h / 2);
      t.v.push_back(t.v.back() + a[i] * h);
      t.t.push_back(t.t.back() + h);
      r.schedule.tau.row(i) = sched.tau.row(wrap(j.nearest + i)) * (h / lap.slot_s);
    }
    // The joining slots end on the target exactly, up to rounding: start the lap's part there.
    t.q.back() = retimed_lap.q[target];
    t.v.back() = retimed_lap.v[target];
    for (int n = target; n < last; ++n) {
      t.q.push_back(retimed_lap.q[n + 1]);
      t.v.push_back(retimed_lap.v[n + 1]);
      t.a.push_back(retimed_lap.a[n]);
      t.t.push_back(t.t.back() + retimed_lap.slot_s);
      r.schedule.tau.row(t.a.size() - 1) = sched.tau.row(n) * s;
    }
    best = std::move(r);
    if (best.join_in_envelope) break;
  }
  return best;
}

// Bits per buoy a trajectory's slots collect by a schedule (the evaluator's sum).
std::vector<double> bits_of(const std::vector<Buoy>& buoys, const Parameters& p,
                            const Trajectory& t, const Schedule& sched) {
  std::vector<double> bits(buoys.size(), 0.0);
  for (int n = 0; n < t.num_slots(); ++n)
    for (std::size_t k = 0; k < buoys.size(); ++k)
      bits[k] += sched.tau(n, k) * rate(p, t.q[n], buoys[k].position);
  return bits;
}

double energy_of(const Parameters& p, const Trajectory& t) {
  double e = 0;
  for (int n = 0; n < t.num_slots(); ++n) {
    const double slot = t.slot_length(n);
    e += power(p, t.v[n], t.a[n], slot) * slot;
  }
  return e;
}

// Whether the points from `first` on keep airspeed and acceleration in the envelope, with
// the wind's reserve.
bool in_envelope(const Parameters& p, const Vec2& wind, const Trajectory& t, int first,
                 const WindReserve& reserve) {
  const Tolerances tol{};
  const double least = min_airspeed(p, wind) + reserve.airspeed_mps() - tol.velocity_mps;
  const double most = p.v_max - reserve.airspeed_mps() + tol.velocity_mps;
  for (std::size_t n = first; n < t.v.size(); ++n) {
    const double speed = t.v[n].norm();
    if (speed < least || speed > most) return false;
  }
  for (std::size_t n = first; n < t.a.size(); ++n) {
    const double factor = reserve.acceleration_factor((t.v[n] + wind).norm());
    if (t.a[n].norm() * factor > p.a_max + tol.acceleration_mps2) return false;
  }
  return true;
}

// One time scale's figures: what the rest of the lap and one lap cost and collect.
struct ScaleFigures {
  double s = 1;
  bool flyable = false;  // the lap, and the rest of this one past the join, in the envelope
  bool join_ok = false;  // the joining slots too
  double entry_J = 0, lap_J = 0;
  std::vector<double> entry_bits, lap_bits;

  bool collects(const std::vector<double>& owed, int laps) const {
    for (std::size_t k = 0; k < owed.size(); ++k)
      if (entry_bits[k] + laps * lap_bits[k] < owed[k]) return false;
    return true;
  }
  // The scale at which `laps` laps would collect what is owed if the bits were linear in s
  // (the lap's are; the joining slots' nearly): infinity when some buoy is never in range.
  double scale_for(const std::vector<double>& owed, int laps) const {
    double most = 0;
    for (std::size_t k = 0; k < owed.size(); ++k) {
      if (!(owed[k] > 0)) continue;
      const double bits = entry_bits[k] + laps * lap_bits[k];
      if (!(bits > 0)) return std::numeric_limits<double>::infinity();
      most = std::max(most, owed[k] / bits);
    }
    return s * most * (1 + 1e-9);
  }
};

// The choice: laps after the current one, and the time scale. A join within the envelope
// beats any without; then the least energy.
struct Choice {
  int laps = 0;
  double s = 1;
  bool join_ok = false;
  double energy_J = std::numeric_limits<double>::infinity();

  bool found() const { return std::isfinite(energy_J); }
  bool better_than(const Choice& o) const {
    return join_ok != o.join_ok ? join_ok : energy_J < o.energy_J;
  }
};

class Replanner {
 public:
  Replanner(const Scenario& sc, const FlownPlan& plan, const ReplanRequest& req)
      : sc_(sc), plan_(plan), req_(req), lap_(plan.trajectory),
        full_reserve_(reserve_for(req.wind_uncertainty ? req.wind_uncertainty : sc.wind_uncertainty)) {
    for (std::size_t k = 0; k < sc.buoys.size(); ++k)
      owed_.push_back(std::max(0.0, sc.buoys[k].data_bits - req.state.collected_bits[k]));
  }

  Replan run(Deadline deadline) {
    const auto start = Clock::now();
    Replan out;
    out.rest = rest_scenario();
    if (all_in()) {
      out.plan = nothing_left();
    } else {
      join_ = join_of(lap_, sc_.wind, req_.state);
      const double distance = (lap_.q[join_.nearest] - req_.state.position).norm();
      if (distance > kMaxJoinDistanceM) {
        out.plan = too_far(distance);
      } else {
        const Choice c = choose_with_reserve();
        out.wind_reserve_mps = reserve_.wind_mps;
        out.time_scale = c.found() ? c.s : 1.0;
        out.laps_left = c.found() ? c.laps : planned_laps_left();
        out.plan = plan_of(out.rest, out.time_scale, out.laps_left, c.found());
        out.deadline_reached = !attach_risk(out, deadline);
      }
    }
    out.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    out.plan.summary.wall_s = out.elapsed_s;
    return out;
  }

 private:
  bool all_in() const {
    for (std::size_t k = 0; k < owed_.size(); ++k)
      if (owed_[k] > Tolerances{}.throughput_relative * sc_.buoys[k].data_bits)
        return false;
    return true;
  }

  int planned_laps_left() const { return std::max(0, plan_.laps - std::max(1, req_.state.lap)); }

  Scenario rest_scenario() const {
    Scenario rest = sc_;
    for (std::size_t k = 0; k < rest.buoys.size(); ++k) rest.buoys[k].data_bits = owed_[k];
    rest.wind = req_.wind;
    if (req_.wind_uncertainty) rest.wind_uncertainty = req_.wind_uncertainty;
    CyclicalMission& m = std::get<CyclicalMission>(rest.mission);
    m.start = req_.state.position;
    return rest;
  }

  ScaleFigures figures_at(double s) const {
    ScaleFigures f;
    f.s = s;
    const Trajectory lap = retimed(lap_, sc_.wind, req_.wind, s);
    const RestOfLap entry = rest_of(lap, s);
    f.flyable = in_envelope(sc_.params, req_.wind, lap, 0, reserve_) &&
                in_envelope(sc_.params, req_.wind, entry.trajectory, entry.joining_slots, reserve_);
    f.join_ok = entry.join_in_envelope;
    f.lap_J = energy_of(sc_.params, lap);
    f.entry_J = energy_of(sc_.params, entry.trajectory);
    f.lap_bits = bits_of(sc_.buoys, sc_.params, lap, plan_.schedule);
    f.entry_bits = bits_of(sc_.buoys, sc_.params, entry.trajectory, entry.schedule);
    return f;
  }

  RestOfLap rest_of(const Trajectory& retimed_lap, double s) const {
    return rest_of_lap(lap_, plan_.schedule, retimed_lap, req_.wind, sc_.params, req_.state,
                       join_, s, reserve_);
  }

  // The figures at the least scale that collects what is owed with `laps` laps: a few
  // fixed-point steps from the grid's estimate, since the joining slots' bits are not quite
  // linear in s. Nothing when it lies outside the scales tried.
  std::optional<ScaleFigures> least_collecting(const ScaleFigures& near, int laps) const {
    double s = near.scale_for(owed_, laps);
    for (int step = 0; step < 4 && s >= kLeastScale && s <= kMostScale; ++step) {
      ScaleFigures f = figures_at(s);
      if (f.collects(owed_, laps)) return f;
      s = f.scale_for(owed_, laps);
    }
    return std::nullopt;
  }

  // The (laps, scale) of least energy: for each number of laps, the scales of a geometric
  // grid (and 1) that collect enough and fly within the envelope, and the least scale that
  // collects enough, each costed exactly.
  Choice choose() const {
    // s = 1 itself: in the planned wind the plan's own timing, which sits on its envelope.
    std::vector<ScaleFigures> grid{figures_at(1.0)};
    for (int i = 0; i < kScalesTried; ++i)
      grid.push_back(figures_at(kLeastScale *
                                std::pow(kMostScale / kLeastScale, i / (kScalesTried - 1.0))));
    Choice best;
    for (int laps = 0; laps <= most_laps(); ++laps) {
      auto consider = [&](const ScaleFigures& f) {
        if (!f.flyable || !f.collects(owed_, laps)) return;
        const Choice c{laps, f.s, f.join_ok, f.entry_J + laps * f.lap_J};
        if (c.better_than(best)) best = c;
      };
      for (const ScaleFigures& f : grid) consider(f);
      if (const auto f = least_collecting(grid.front(), laps)) consider(*f);
    }
    return best;
  }

  // The choice with the whole reserve, or failing that with half of it, a quarter, none:
  // a wind too uncertain for any re-timing to leave room for still gets a plan.
  Choice choose_with_reserve() {
    Choice c;
    for (double share : {1.0, 0.5, 0.25, 0.0}) {
      reserve_ = {full_reserve_.wind_mps * share};
      c = choose();
      if (c.found() || full_reserve_.wind_mps == 0) break;
    }
    return c;
  }

  // Laps after the current one worth trying: up to twice what the plan had left, and two
  // more: a wind that doubles the ground speed halves each lap's bits.
  int most_laps() const { return 2 * std::max(plan_.laps, 1) + 2; }

  // The rest at scale s with `laps` laps after the current one, by the one evaluator. With
  // none left the rest is one flight, judged as a transit from the aircraft.
  Plan plan_of(Scenario& rest, double s, int laps, bool found) const {
    const Trajectory lap = retimed(lap_, sc_.wind, req_.wind, s);
    const RestOfLap entry = rest_of(lap, s);
    Plan p;
    p.params = rest.params;
    FlownPlan flown;
    if (laps == 0) {
      flown.trajectory = entry.trajectory;
      flown.schedule = entry.schedule;
      p.trajectory = entry.trajectory;
      p.schedule = entry.schedule;
      rest.mission = transit_of(entry.trajectory);
      p.evaluation = evaluate_mission(rest, flown).total;
    } else {
      flown.trajectory = lap;
      flown.schedule.tau = plan_.schedule.tau * s;
      flown.laps = laps;
      flown.entry = entry.trajectory;
      flown.entry_schedule = entry.schedule;
      const MissionEvaluation e = evaluate_mission(rest, flown);
      p.trajectory = lap;
      p.schedule = flown.schedule;
      p.evaluation = e.main;
      CyclicalResult c;
      c.laps = laps;
      c.mission = e.total;
      c.entry = Leg{"entry", entry.trajectory, entry.schedule, *e.entry,
                    owing_nothing(rest.buoys), 1, std::nullopt};
      p.cyclical = c;
    }
    const Evaluation& total = p.cyclical ? p.cyclical->mission : p.evaluation;
    p.energy_J = total.energy_J;
    p.benchmark.message = "not computed for a replan";
    p.summary.termination = Termination::kConverged;
    p.summary.message = describe_choice(s, laps);
    if (!found) {
      p.status = PlanStatus::kFailed;
      p.message = "no re-timing of the plan's lap (x0.25 to x4) collects the data left within "
                  "the envelope in the measured wind; a new lap would be needed, which the "
                  "online replan does not plan. Shown: the plan's laps left at its own timing";
    } else if (!total.feasible) {
      p.status = PlanStatus::kFailed;
      p.message = "the rest " + describe_violation(rest.buoys, total);
    } else {
      p.status = PlanStatus::kFeasible;
    }
    return p;
  }

  // The entry leg owes nothing of its own: the mission's totals count what it collects.
  static std::vector<Buoy> owing_nothing(std::vector<Buoy> buoys) {
    for (Buoy& b : buoys) b.data_bits = 0;
    return buoys;
  }

  // The rest as one flight from the aircraft to the lap's first point, when no lap is left.
  TransitMission transit_of(const Trajectory& t) const {
    TransitMission m;
    m.start = t.q.front();
    m.end = t.q.back();
    m.start_velocity = t.v.front();
    m.end_velocity = t.v.back();
    m.duration_s = t.duration_s();
    return m;
  }

  std::string describe_choice(double s, int laps) const {
    std::ostringstream out;
    out.precision(4);
    out << "the plan's lap re-timed x" << s << " for the measured wind; the rest of lap "
        << std::max(1, req_.state.lap) << ", then " << laps << " more";
    return out.str();
  }

  Plan nothing_left() const {
    Plan p;
    p.status = PlanStatus::kOptimal;
    p.message = "every buoy's data is in: the mission ends here";
    p.params = sc_.params;
    p.evaluation.collected_bits.assign(sc_.buoys.size(), 0.0);
    p.evaluation.feasible = true;
    p.summary.termination = Termination::kConverged;
    p.summary.message = p.message;
    p.benchmark.message = "not computed for a replan";
    return p;
  }

  Plan too_far(double distance) const {
    Plan p;
    p.status = PlanStatus::kFailed;
    std::ostringstream out;
    out.precision(4);
    out << "the aircraft is " << distance << " m from the plan's lap; the online replan joins "
        << "the lap from at most " << kMaxJoinDistanceM << " m (a new leg to it needs a solve)";
    p.message = out.str();
    p.params = sc_.params;
    p.evaluation.collected_bits.assign(sc_.buoys.size(), 0.0);
    p.summary.termination = Termination::kFailure;
    p.summary.message = p.message;
    p.benchmark.message = "not computed for a replan";
    return p;
  }

  // The rest's risk in the rest's uncertainty, from as many draws (up to most_risk_samples)
  // as the deadline leaves time for, timed by a pilot. False when it was cut short.
  bool attach_risk(Replan& out, Deadline deadline) const {
    const FlownPlan flown = flown_plan(out.plan);
    if (!carries_risk(out.rest, flown)) return true;
    RiskOptions opt = out.rest.solver.risk;
    const int wanted = std::min(opt.samples, req_.most_risk_samples);
    if (wanted == 0) return true;
    opt.samples = std::min(wanted, kPilotSamples);
    const auto pilot_start = Clock::now();
    if (pilot_start >= deadline) return false;
    std::optional<Risk> risk = measure_risk(out.rest, flown, opt, true);
    const auto now = Clock::now();
    const double per_draw =
        std::chrono::duration<double>(now - pilot_start).count() / opt.samples;
    const double left = std::chrono::duration<double>(deadline - now).count();
    const int affordable = static_cast<int>(kRiskShareOfTimeLeft * left / std::max(per_draw, 1e-6));
    if (affordable > opt.samples) {
      opt.samples = std::min(wanted, affordable);
      risk = measure_risk(out.rest, flown, opt, true);
    }
    out.plan.risk = risk;
    return risk && risk->samples >= wanted;
  }

  const Scenario& sc_;
  const FlownPlan& plan_;
  const ReplanRequest& req_;
  const Trajectory& lap_;
  std::vector<double> owed_;
  const WindReserve full_reserve_;
  WindReserve reserve_;  // the one choose() keeps
  Join join_;
};

}  // namespace

BadFields replan_problems(const Scenario& sc, const ReplanRequest& req) {
  BadFields errors;
  if (!std::holds_alternative<CyclicalMission>(sc.mission))
    errors.push_back({{"mission", "type"}, "the online replan re-times a cyclical plan's lap: "
                                           "this mission is not cyclical"});
  const AircraftState& s = req.state;
  if (!is_position(s.position)) errors.push_back({{"state", "position"}, kPositionRule});
  if (!s.velocity.allFinite()) errors.push_back({{"state", "velocity"}, "must be finite"});
  if (!(std::isfinite(s.time_s) && s.time_s >= 0))
    errors.push_back({{"state", "time_s"}, "must be a finite number >= 0"});
  if (s.lap < 0) errors.push_back({{"state", "lap"}, "must be an integer >= 0"});
  if (s.collected_bits.size() != sc.buoys.size())
    errors.push_back({{"state", "collected_bits"},
                      "must hold one number per buoy (" + std::to_string(sc.buoys.size()) + ")"});
  for (std::size_t k = 0; k < s.collected_bits.size(); ++k)
    if (!(std::isfinite(s.collected_bits[k]) && s.collected_bits[k] >= 0))
      errors.push_back({{"state", "collected_bits", std::to_string(k)},
                        "must be a finite number >= 0"});
  if (!req.wind.allFinite() || !(req.wind.norm() < sc.params.v_max))
    errors.push_back({{"wind"}, "must be finite and slower than params.v_max"});
  if (req.wind_uncertainty) {
    BadFields u = within({"wind", "uncertainty"}, wind_uncertainty_problems(*req.wind_uncertainty));
    errors.insert(errors.end(), u.begin(), u.end());
  }
  return errors;
}

Replan replan(const Scenario& sc, const FlownPlan& plan, const ReplanRequest& req,
              Deadline deadline) {
  const BadFields errors = replan_problems(sc, req);
  if (!errors.empty()) throw InvalidScenario(errors);
  if (plan.trajectory.q.size() < 3 || !plan.trajectory.uniform())
    throw InvalidScenario({{{"plan", "trajectory"}, "must be a cyclical plan's lap"}});
  return Replanner(sc, plan, req).run(deadline);
}

}  // namespace buoyplan
