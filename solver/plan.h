// Plain data shared by every layer: what a user asks (Scenario) and what buoyplan answers
// (Plan). No behaviour lives here but a trajectory's clock.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "solver/model.h"
#include "solver/options.h"

namespace buoyplan {

struct Buoy {
  std::string id;
  Vec2 position = Vec2::Zero();
  double data_bits = 0.0;  // Q_k, bits to collect
};

// Points n = 0..N+1 at t = n * slot_s. q is the ground position, v the airspeed vector;
// a[n] (n = 0..N) is the constant acceleration over slot n.
// A flight of several legs, each with its own slot (a tour), holds its points' times in t
// instead: slot n lasts t[n+1] - t[n], and slot_s is not used. t is empty otherwise.
struct Trajectory {
  double slot_s = 0.0;
  std::vector<Vec2> q, v;
  std::vector<Vec2> a;
  std::vector<double> t;  // s, one per point, when the slots vary

  int num_slots() const { return static_cast<int>(a.size()); }  // N + 1
  bool uniform() const { return t.empty(); }
  double slot_length(int n) const { return uniform() ? slot_s : t[n + 1] - t[n]; }
  double time_at(std::size_t n) const { return uniform() ? static_cast<double>(n) * slot_s : t[n]; }
  double duration_s() const { return uniform() ? slot_s * num_slots() : t.back() - t.front(); }
};

// tau(n, k): seconds of slot n given to buoy k (TDMA), n = 0..N.
struct Schedule {
  Eigen::MatrixXd tau;
};

// One flight from start to end: problem (P) of the paper.
struct TransitMission {
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();
  std::optional<double> duration_s;    // searched when absent
  std::optional<Vec2> start_velocity;  // airspeed vectors; free when absent
  std::optional<Vec2> end_velocity;
};

// Initial lap patterns (Algorithm 2). kLoops is ours: a circle flown k >= 2 times per lap,
// better than both of the paper's patterns for large data per lap (docs/model.md,
// "Reference figures").
enum class Pattern { kCircle, kEight, kLoops, kAuto };
const char* to_string(Pattern pattern);

// A pattern shape (Algorithm 2): circle(s) of radius r about the center, or an 8-shape of
// two tangent circles whose axis makes orientation_deg with the x axis (east).
struct LapShape {
  Pattern pattern = Pattern::kCircle;
  int loops = 1;
  double radius_m = 0;
  double orientation_deg = 0;
  Vec2 center = Vec2::Zero();
};

// M laps of one closed loop (the paper's cyclical framework, Algorithm 1).
struct CyclicalMission {
  std::optional<int> laps;           // M; searched when absent
  Pattern pattern = Pattern::kAuto;  // auto tries circle, eight and loops
  std::optional<Vec2> center;        // of the patterns; default: the buoys' centroid
  std::optional<Vec2> start;         // when given, the entry leg start -> lap is planned too
};

// A loiter's lap planned beforehand: a fleet solves each cluster's once, for every tour
// that loiters there. One closed lap (its schedule one column per buoy, in `buoys`' order),
// flown `laps` times, refined from `shape`.
struct KnownLoiter {
  std::vector<std::string> buoys;  // ids: the cluster it serves, exactly
  Trajectory lap;
  Schedule schedule;
  int laps = 1;
  LapShape shape;
};

// Far-apart buoys: visit them in a good order from start to end, loitering (a cyclical
// plan) where the data is large and collecting the rest on the way.
struct TourMission {
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();
  double loiter_bits = 1e9;       // a cluster whose buoys hold this much together is loitered
  double cluster_radius_m = 300;  // buoys this close form one cluster (one loiter)
  std::vector<KnownLoiter> loiters;  // laps to fly at these clusters rather than solve
};

// One aircraft of a fleet: where it launches and is recovered, its airframe and battery.
struct FleetAircraft {
  std::string id;
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();  // the scenario document's default: its start
  Parameters params;        // the scenario's, with the aircraft's overrides; battery_J is set
};

enum class FleetObjective { kEnergy, kMakespan };
const char* to_string(FleetObjective objective);

// Several aircraft share the buoys (issue 26): each buoy's data is collected by exactly one
// of them, each flies a tour (loiter_bits and cluster_radius_m as a tour's) within its
// battery, and the fleet's total energy, or the time until the last one is home, is least.
struct FleetMission {
  std::vector<FleetAircraft> uavs;
  FleetObjective objective = FleetObjective::kEnergy;
  double loiter_bits = 1e9;
  double cluster_radius_m = 300;
};

// What the flight is for: one of the mission types, each planned by its module
// (solver/mission.h). Its type is which alternative it holds.
using MissionOptions = std::variant<TransitMission, CyclicalMission, TourMission, FleetMission>;

// The position of mission type M in MissionOptions: what a module names its type by.
template <class M, std::size_t I = 0>
constexpr std::size_t mission_index() {
  static_assert(I < std::variant_size_v<MissionOptions>, "not an alternative of MissionOptions");
  if constexpr (std::is_same_v<M, std::variant_alternative_t<I, MissionOptions>>)
    return I;
  else
    return mission_index<M, I + 1>();
}

// The wind as users know it (issue 24): Scenario::wind is the forecast mean; the wind
// flown in is that plus an error drawn once per flight (from std_mps, or one of an
// ensemble's members), plus gusts: a first-order Gauss-Markov process per axis.
struct WindUncertainty {
  Vec2 std_mps = Vec2::Zero();  // 1 sigma of the mean's error, east and north
  std::vector<Vec2> samples;    // ensemble members (wind vectors), instead of std_mps
  double gust_std_mps = 0;      // per axis
  double gust_time_s = 5;       // correlation time of the gusts

  bool ensemble() const { return !samples.empty(); }
};

struct Scenario {
  std::vector<Buoy> buoys;
  Vec2 wind = Vec2::Zero();  // velocity of the air over the sea, m/s
  std::optional<WindUncertainty> wind_uncertainty;
  MissionOptions mission;    // a transit unless set
  Parameters params;
  SolverOptions solver;
};

// What the trajectory must meet at its ends: fixed points and velocities, or a closed lap.
struct Boundary {
  std::optional<Vec2> start, end;
  std::optional<Vec2> start_velocity, end_velocity;
  bool closed = false;  // q[N+1] = q[0] and v[N+1] = v[0]
  // v[N+1] = v[0]: set when a transit leaves an end velocity free, so that no plan is paid
  // for by kinetic energy it was handed at the start (see transit.h).
  bool same_end_velocity = false;

  bool ties_velocities() const { return closed || same_end_velocity; }
};

// The worst violation of each constraint of (P), in the constraint's own unit. 0 = met.
struct Violations {
  double position_dynamics_m = 0;    // |q[n+1] - q[n] - (v[n] + v_w) T - a T^2 / 2|
  double velocity_dynamics_mps = 0;  // |v[n+1] - v[n] - a[n] T|
  double min_airspeed_mps = 0;       // V* - |v[n]|
  double max_airspeed_mps = 0;       // |v[n]| - V_max
  double max_acceleration_mps2 = 0;  // |a[n]| - a_max
  double tdma_s = 0;                 // sum_k tau_k[n] - T
  double negative_tau_s = 0;         // -tau_k[n]
  double throughput_bits = 0;        // Q_k - collected_k
  double throughput_relative = 0;    // (Q_k - collected_k) / Q_k
  double boundary_m = 0;             // start/end position, or closure of q
  double boundary_mps = 0;           // start/end velocity, or closure of v
};

// The one evaluator's verdict on a trajectory and schedule.
struct Evaluation {
  double energy_J = 0;  // exact: sum_n |P(v[n], a[n])| T_n (slot n's length)
  std::vector<double> collected_bits;
  std::vector<double> power_W;  // |P(v[n], a[n])| per slot: what renderers plot
  Violations violations;
  double lower_bound_J = 0;  // P_min * duration + kinetic-energy change
  double duration_s = 0;
  bool feasible = false;  // every violation within Tolerances
};

// kInfeasible only with an InfeasibilityBound that proves it; kFailed: the solver found no
// feasible plan, but nothing proves there is none.
enum class PlanStatus { kOptimal, kFeasible, kInfeasible, kTimeLimit, kCancelled, kFailed };
const char* to_string(PlanStatus status);

// The paper's baseline: a straight line at the best constant airspeed.
struct BenchmarkResult {
  bool feasible = false;
  double energy_J = 0;
  double airspeed_mps = 0;
  double ground_speed_mps = 0;
  double duration_s = 0;
  double capacity_bits = 0;  // the most the straight line can collect (least data ratio
                             // over buoys times their data, at its slowest allowed speed)
  std::string message;
};

// One row of the laps sweep (the paper's Fig. MVE): total energies for M laps.
struct SweepEntry {
  int laps = 0;
  LapShape shape;
  double initial_energy_J = 0;  // M x the pattern lap's exact energy
  double energy_J = 0;          // M x the refined lap's exact energy; NaN if not refined
                                // at the nominal slot (a search ranks on a coarser grid)
};

// A flight that belongs to a plan beside or instead of its main trajectory: the entry leg
// to a loop, or the legs of a tour. A loiter leg is one lap flown `laps` times.
struct Leg {
  std::string name;  // "entry", "transit", "loiter"
  Trajectory trajectory;
  Schedule schedule;        // one column per buoy of `buoys`
  Evaluation evaluation;    // of one pass (one lap for a loiter)
  std::vector<Buoy> buoys;  // what the leg collects, per pass
  int laps = 1;
  std::optional<LapShape> shape;  // a loiter's initial pattern
  // A tour's leg: its first point in the plan's trajectory, which holds all its laps
  // (laps x its slots) from there.
  int first_point = 0;
};

struct CyclicalResult {
  int laps = 0;
  // The whole mission by the one evaluator (evaluate_mission): the entry, then laps x the
  // lap. Its totals are the plan's; its violations the worst of either.
  Evaluation mission;
  LapShape shape;  // of the initial pattern the returned lap was refined from
  double initial_lap_energy_J = 0;
  double initial_period_s = 0;
  std::vector<SweepEntry> sweep;  // when M or the pattern was searched
  std::optional<Leg> entry;       // start -> the lap's first point, when a start was given
};

// What a plan flies, as a check reads it back: its trajectory (one lap, flown `laps` times,
// for a cyclical plan) and, before it, the entry leg from the mission's start, if any.
struct FlownPlan {
  Trajectory trajectory;
  Schedule schedule;
  int laps = 1;
  std::optional<Trajectory> entry;
  Schedule entry_schedule;  // one column per buoy of the scenario
};

// The one evaluator's verdict on a whole mission (solve.h, evaluate_mission).
struct MissionEvaluation {
  Evaluation total;                 // entry + laps x main: what the plan reports
  Evaluation main;                  // the trajectory: the flight, or one lap
  std::optional<Evaluation> entry;  // the entry leg, when the plan flies or needs one
};

// A bound every flight of the mission obeys, which the mission exceeds: the proof behind
// an infeasible plan. needed > limit, both in unit.
struct InfeasibilityBound {
  std::string bound;  // "data_volume" (bits vs T x the rate over a buoy), "reach" (metres)
  std::string unit;   // "bit" or "m"
  double needed = 0;  // the buoys' data, or |end - start - wind T|
  double limit = 0;   // T x the rate directly over a buoy, or V_max T
};

// A probability measured by n independent draws, with its 95 % Wilson score interval.
struct Probability {
  double value = 0;
  double ci95_low = 0, ci95_high = 1;
};

// A number's distribution over the draws.
struct Spread {
  double mean = 0, p50 = 0, p95 = 0, max = 0;
};

// The risk that a plan fails as flown (issue 24), from `samples` seeded draws of the wind,
// each flown by the flown simulator. "Any" is a data shortfall (some buoy short by more
// than 1e-4 of its data), an envelope breach, or a flat battery.
struct Risk {
  int samples = 0;
  std::uint64_t seed = 0;
  bool out_of_sample = false;  // drawn with a seed the solver did not plan with
  Probability any, data_shortfall, envelope;
  std::optional<Probability> battery;  // only with params.battery_J
  Spread energy_J, duration_s;
  double worst_fraction_p5 = 0, worst_fraction_min = 0;  // the worst buoy's collected share
};

struct Plan;

// One aircraft's part of a fleet plan: its buoys and its tour, judged by the one evaluator
// against its own tour scenario.
struct FleetPart {
  std::string uav;
  std::vector<std::string> buoys;    // in visiting order; empty: it stays at its launch point
  Scenario tour;                     // its tour mission: its buoys, airframe, start and end
  std::shared_ptr<const Plan> plan;  // its tour plan; null when it has nothing to do
  double battery_J = 0;
  bool within_battery() const;       // its plan's energy is at most its battery
};

struct FleetResult {
  FleetObjective objective = FleetObjective::kEnergy;
  std::vector<FleetPart> aircraft;  // in the mission's order of uavs
  double makespan_s = 0;            // the longest tour's duration
  // The baseline (clustered by position, nearest launch point), priced by the same exact
  // tour solves: the plan is never worse. NaN when it was not priced (a stopped search).
  double baseline_energy_J = 0, baseline_makespan_s = 0;
  bool baseline_fits = false;  // every tour of it feasible and within its battery
  int assignments_priced = 0;  // candidate assignments whose every tour was solved
  int tours_solved = 0;        // distinct tours (aircraft and buoys) solved
  int loiters_solved = 0;      // clusters' laps, once per airframe, given to every tour
};

struct Plan {
  PlanStatus status = PlanStatus::kInfeasible;
  std::string message;  // why, for anything but optimal
  double energy_J = 0;  // the whole mission: the flight, or laps x the lap's energy
  Trajectory trajectory;
  Schedule schedule;
  Evaluation evaluation;
  BenchmarkResult benchmark;
  Summary summary;
  std::optional<CyclicalResult> cyclical;  // cyclical missions: trajectory/schedule hold one lap
  std::vector<Leg> legs;  // tours: the flights in order; trajectory and schedule are all of them
  std::optional<InfeasibilityBound> infeasibility;  // status kInfeasible: why, proven
  Parameters params;                                // effective, after defaults
  std::optional<Risk> risk;  // scenarios with wind uncertainty
  // Fleets: every aircraft's tour. Evaluation holds the fleet's totals (energies summed,
  // each buoy's bits from its aircraft, the worst violation, the duration the makespan);
  // the plan has no trajectory of its own.
  std::optional<FleetResult> fleet;
  std::string version = BUOYPLAN_VERSION;
};

}  // namespace buoyplan
