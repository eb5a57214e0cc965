// `buoyplan simulate SCENARIO.json PLAN.json [--wind E,N] [--seed S] [--format json|svg]`:
// one flight of the plan's track by the flown simulator (solver/flight_sim.h), in the
// planned wind, a given constant wind, or one draw of the scenario's wind uncertainty.
// With `--episodes N [--policy open|online]`: the closed loop (solver/closed_loop.h), N
// drawn episodes flown open loop or re-planned once per lap.
#include <optional>

#include "api/flight_json.h"
#include "api/plan_json.h"
#include "api/svg.h"
#include "solver/closed_loop.h"
#include "service/cli/command.h"
#include "solver/number_text.h"
#include "solver/risk.h"

namespace buoyplan::service {
namespace {

struct SimulateArgs {
  std::string scenario, plan;
  std::optional<Vec2> wind;
  std::optional<std::uint64_t> seed;
  std::string format = "json";
  std::optional<int> episodes;  // the closed loop, when given
  Policy policy = Policy::kOpen;
};

// The most episodes one command flies: each is a whole mission (an online one re-plans
// every lap), about 0.1 s for the 6 Gbit 8-shape.
constexpr long long kMostEpisodes = 100000;

int episodes_argument(const std::string& text) {
  const std::optional<long long> n = integer_from_text(text);
  if (!n || *n < 1 || *n > kMostEpisodes)
    throw UsageError("--episodes must be an integer in [1, " + std::to_string(kMostEpisodes) +
                     "]");
  return static_cast<int>(*n);
}

Policy policy_argument(const std::string& text) {
  if (text == "open") return Policy::kOpen;
  if (text == "online") return Policy::kOnline;
  throw UsageError("--policy must be open or online");
}

Vec2 wind_argument(const std::string& text) {
  const std::size_t comma = text.find(',');
  const std::optional<double> east =
      comma == std::string::npos ? std::nullopt : number_from_text(text.substr(0, comma));
  const std::optional<double> north =
      comma == std::string::npos ? std::nullopt : number_from_text(text.substr(comma + 1));
  if (!east || !north || !std::isfinite(*east) || !std::isfinite(*north))
    throw UsageError("--wind must be E,N: two finite numbers (m/s east and north)");
  return Vec2(*east, *north);
}

std::uint64_t seed_argument(const std::string& text) {
  const std::optional<long long> seed = integer_from_text(text);
  if (!seed || *seed < 0) throw UsageError("--seed must be an integer >= 0");
  return static_cast<std::uint64_t>(*seed);
}

SimulateArgs parse_args(const std::vector<std::string>& args) {
  SimulateArgs out;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--wind" && has_value) {
      out.wind = wind_argument(args[++i]);
    } else if (a == "--seed" && has_value) {
      out.seed = seed_argument(args[++i]);
    } else if (a == "--episodes" && has_value) {
      out.episodes = episodes_argument(args[++i]);
    } else if (a == "--policy" && has_value) {
      out.policy = policy_argument(args[++i]);
      if (!out.episodes) out.episodes = 1;
    } else if (a == "--format" && has_value) {
      out.format = args[++i];
      if (out.format != "json" && out.format != "svg")
        throw UsageError("--format must be json or svg");
    } else if (is_option(a)) {
      throw UsageError("unknown option " + a + " for simulate (or it lacks its value)");
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 2) throw UsageError("simulate needs SCENARIO and PLAN files");
  if (out.wind && out.seed) throw UsageError("--wind and --seed: give one wind, not both");
  if (out.wind && out.episodes)
    throw UsageError("--wind and --episodes: episodes draw their winds from wind.uncertainty");
  if (files[0] == kStandardInput && files[1] == kStandardInput)
    throw UsageError("only one file can be read from stdin");
  out.scenario = files[0], out.plan = files[1];
  return out;
}

// The wind the flight meets and where it came from: --wind, one draw (draw 0) of --seed,
// or the scenario's forecast, as planned.
struct ChosenWind {
  WindField field;
  Vec2 mean;
  std::string source;
};

ChosenWind chosen_wind(const SimulateArgs& args, const Scenario& sc) {
  if (args.wind) return {constant_wind(*args.wind), *args.wind, "given"};
  if (!args.seed) return {constant_wind(sc.wind), sc.wind, "planned"};
  if (!sc.wind_uncertainty)
    throw UsageError("--seed draws from the scenario's wind.uncertainty, which it lacks");
  return {draw_wind(sc.wind, *sc.wind_uncertainty, *args.seed, 0),
          draw_mean_wind(sc.wind, *sc.wind_uncertainty, *args.seed, 0), "drawn"};
}

// The closed loop: the episodes' JSON, or their distributions drawn.
int simulate_episodes(const SimulateArgs& args, const Scenario& sc, const FlownPlan& flown,
                      const Io& io) {
  ClosedLoopOptions opt;
  opt.policy = args.policy;
  opt.episodes = *args.episodes;
  opt.seed = args.seed.value_or(sc.solver.risk.seed);
  if (opt.policy == Policy::kOnline && !std::holds_alternative<CyclicalMission>(sc.mission))
    throw UsageError("--policy online re-plans a cyclical plan's laps: this mission is not cyclical");
  const std::vector<Episode> episodes = fly_episodes(sc, flown, opt);
  const api::Json out =
      api::episodes_to_json(opt.policy, opt.seed, episodes, summarise_episodes(sc, episodes, opt.seed));
  if (args.format == "svg")
    io.out << api::render_episodes_svg(out);
  else
    Output(std::string(), io.out).write(out);
  return kExitOk;
}

}  // namespace

int simulate_command(const std::vector<std::string>& arg_list, const Io& io) {
  const SimulateArgs args = parse_args(arg_list);
  const auto scenario = load(args.scenario, args.scenario, io, api::parse_scenario);
  if (!scenario) return kExitBadInput;
  const auto plan = load(args.plan, args.plan, io, [&](const api::Json& j) {
    return std::make_pair(j, api::parse_plan(j, scenario->buoys.size()));
  });
  if (!plan) return kExitBadInput;
  const FlownPlan& flown = plan->second;
  if (flown.trajectory.q.empty()) {
    io.err << "error: " << args.plan << ": the plan has no trajectory to fly\n";
    return kExitInfeasible;
  }
  if (args.episodes) return simulate_episodes(args, *scenario, flown, io);
  const ChosenWind wind = chosen_wind(args, *scenario);
  const FlightResult flight =
      fly(track_path(flown, scenario->wind), scenario->buoys, wind.field, scenario->params);
  const FlightOutcome outcome = judge_flight(flight, scenario->buoys, scenario->params);
  const api::Json out =
      api::flight_to_json(flight, outcome, scenario->buoys, wind.mean, wind.source);
  if (args.format == "svg")
    io.out << api::render_flight_svg(plan->first, out);
  else
    Output(std::string(), io.out).write(out);
  return outcome.any() ? kExitInfeasible : kExitOk;
}

}  // namespace buoyplan::service
