"""Issue 26: fleets. Every examples/fleet_*.json as a job of the service, each aircraft's tour
re-checked by the one evaluator; the 40-buoy, 5-aircraft fleet against its 120 s; the same
fleet job with one and two `buoyplan worker` processes on Redis; the 12-buoy field in calm
and in 10 m/s wind, assigned by flight time; and a picture of a fleet plan."""

from .. import verdicts
from ..config import (FLEET_LARGE, FLEET_NO_SINGLE_BATTERY, FLEET_SCALE_REPEATS,
                      FLEET_SINGLE_TOUR, FLEET_WIND)
from ..files import dump_json, load_json, write_csv
from ..fleet_measure import (centroid, cluster_owners, clusters, measure_fleets,
                             range_airspeed, ranked_assignments, round_trip_s)
from ..scenarios import EXAMPLES, ROOT, example
from ..text import MISSING, fnum, kj, md_table, pct, secs
from .base import Section

FIGURE = "fig_fleet_twelve.svg"
FLEET_MOST_CLUSTERS = 2  # clusters per aircraft in the flight-time ranking of assignments
WIND_RANKS_SHOWN = 4
LARGE_SCENARIO = ROOT / "bench" / "scenarios" / (FLEET_LARGE + ".json")


def example_names():
    return sorted(p.stem for p in EXAMPLES.glob("fleet_*.json"))


def _yes(flag):
    return {True: "yes", False: "**no**", None: MISSING}[flag]


def _gbit(bits):
    return MISSING if bits is None else fnum(bits / 1e9, 4)


class Fleets(Section):
    title = "14. Issue 26: fleets"

    def add_jobs(self):
        # The fleets are jobs of the service (fleet_measure); one tour of the whole field is
        # a run of the bench: the energy no single battery holds.
        self.single_tour = self.add_job("fleet_single_tour_" + FLEET_SINGLE_TOUR,
                                        example(FLEET_SINGLE_TOUR), 30.0)

    def _measure(self, runner):
        examples = {name: example(name) for name in example_names()}
        large = {FLEET_LARGE: load_json(LARGE_SCENARIO)}
        return measure_fleets(runner.exe, examples, large, examples[FLEET_NO_SINGLE_BATTERY],
                              FLEET_NO_SINGLE_BATTERY, self.data_path(FIGURE), self._keep,
                              FLEET_SCALE_REPEATS)

    def _keep(self, name, plan, scenario):
        """A fleet plan whole, with its scenario, as plans/NAME.json (what render takes)."""
        plans = self.bench.out / "plans"
        plans.mkdir(exist_ok=True)
        dump_json(plans / (name + ".json"), plan)
        dump_json(plans / (name + ".scenario.json"), scenario)

    def report(self):
        m = self.bench.results.measured("fleets", self._measure)
        out = self.heading()
        if not m:
            return "\n".join(out + ["**Not measured** (no plans/fleets.json).\n"])
        self.show_on_page(self.single_tour)
        self.goals = []  # (the goal, measured, verdict), as the subsections judge them
        write_csv(self.data_path("fleets.csv"), self._csv_rows(m))
        out.append(self._intro(m))
        out += [self._example_text(name, run) for name, run in m["examples"].items()]
        out.append(self._examples_table(m["examples"]))
        out.append(self._single_battery_text(m["examples"].get(FLEET_NO_SINGLE_BATTERY)))
        out.append(self._large_text(m["large"]))
        out.append(self._scale_text(m))
        out.append(self._wind_text(m["examples"]))
        out.append(self._goals_table())
        out.append(self._figure_text(m))
        return "\n".join(out)

    # ---- 1. the examples ----------------------------------------------------------------

    def _intro(self, m):
        return (
            "Every `examples/fleet_*.json` was a job of `buoyplan %s` (127.0.0.1, one job "
            "after another): the fleet job fans its loiters and tours out as child jobs to "
            "the two workers, and its plan is the search's best priced assignment. Each "
            "aircraft's tour plan was then re-checked by `buoyplan check` against the tour "
            "scenario it echoes (its buoys, wind, mission and parameters), so a fleet's "
            "figures here are its aircraft's re-checked ones: each buoy's bits from "
            "the aircraft serving it (to %s of its data), each aircraft's energy against its "
            "battery, their sum against the plan's `energy_J` (to %s). Per aircraft: "
            "[fleets.csv](%s); the plans: `plans/fleet_*.json`.\n"
            % (m["args"], fnum(verdicts.FLEET_DATA_REL_TOL),
               fnum(verdicts.CHECK_ENERGY_REL_TOL), self.link("fleets.csv")))

    @staticmethod
    def _example_text(name, run):
        plan = run.get("plan")
        if not plan:
            return "**`%s`**: no plan (job %s, %s).\n" % (name, run.get("state"),
                                                          run.get("error"))
        search = plan.get("search") or {}
        rows = [[p["uav"], len(p["buoys"]), " ".join(p["buoys"]) or "(does not fly)",
                 kj(p["energy_J"]), kj(p["battery_J"]), pct(p["battery_used"]),
                 secs(p["duration_s"]), _yes(p["checked"]), _yes(p["within_battery"])]
                for p in run["parts"]]
        head = ("**`%s`**: %d aircraft, %d buoys, %s Gbit; %s, %s kJ, makespan %s s; "
                "the job %s s from submit to its end (client), %s child jobs; the search: "
                "%s assignments priced, %s tour and %s loiter solves.\n"
                % (name, len(run["parts"]), len(plan["collected_bits"]),
                   _gbit(run["data_bits"]), plan["status"], kj(plan["energy_J"]),
                   secs(plan["makespan_s"]), secs(run["client_s"]), run.get("children"),
                   search.get("assignments_priced"), search.get("tours_solved"),
                   search.get("loiters_solved")))
        return head + "\n" + md_table(
            ["aircraft", "buoys", "visiting order", "energy (kJ)", "battery (kJ)",
             "battery used", "duration (s)", "re-checked (feasible, energy agrees)",
             "within battery"], rows)

    def _examples_table(self, examples):
        rows = []
        verdict_rows = []
        for name, run in examples.items():
            plan, f = run.get("plan"), run.get("figures") or {}
            if not plan:
                rows.append([name] + [MISSING] * 12)
                continue
            base = plan.get("baseline") or {}
            rows.append([name, len(run["parts"]), len(plan["collected_bits"]),
                         _gbit(run["data_bits"]), kj(plan["energy_J"]),
                         secs(plan["makespan_s"]), kj(base.get("energy_J")),
                         secs(base.get("makespan_s")), pct(base.get("energy_gain")),
                         _yes(f.get("all_data_in") and f.get("each_buoy_once")),
                         _yes(f.get("all_within_battery") and f.get("all_checked")),
                         _yes(f.get("energy_agrees")), _yes(f.get("never_worse"))])
            verdict_rows.append(_example_met(run))
        met = verdicts.example_fleets_met(verdict_rows)
        self.goals.append(("at least %d example fleets, each: all data collected, every "
                           "aircraft within its battery by the one evaluator, never worse "
                           "than the baseline" % verdicts.FLEET_EXAMPLES_GOAL,
                           "%d of %d fleets" % (sum(verdict_rows), len(verdict_rows)), met))
        return ("Every fleet against the issue's goal (all data collected, every aircraft "
                "within its battery by the one evaluator, never worse than the baseline, the "
                "gain over it reported): %s.\n\n" % verdicts.goal_verdict(met)
                + md_table(["scenario", "aircraft", "buoys", "data (Gbit)", "energy (kJ)",
                            "makespan (s)", "baseline (kJ)", "baseline makespan (s)",
                            "gain over the baseline (energy)", "all data in",
                            "every aircraft within its battery",
                            "re-checked energies sum to the plan's",
                            "never worse than the baseline"], rows))

    def _single_tour_J(self):
        """The energy of one tour of the whole 12-buoy field, if its plan passed the check."""
        s = self.single_tour.summary or {}
        return s.get("energy_J") if s.get("passed") else None

    def _single_battery_text(self, run):
        s = self.single_tour.summary or {}
        batteries = [p["battery_J"] for p in (run or {}).get("parts") or []]
        tour_J = self._single_tour_J()
        beyond = verdicts.beyond_every_battery(tour_J, batteries)
        self.goals.append(("one of them 12 buoys, 3 aircraft, no single battery covering all",
                           "one tour: %s kJ, batteries %s kJ" % (
                               kj(tour_J), " / ".join(kj(b, 0) for b in batteries) or MISSING),
                           beyond))
        return ("Why `%s` needs more than one aircraft: one tour of all its 12 buoys "
                "(`examples/%s.json`, the same buoys and wind, launched and recovered at "
                "(0, 0), solved by `buoyplan solve`: %s, %s s) needs **%s kJ**, against "
                "batteries of %s kJ each: more than any one battery holds: %s.\n"
                % (FLEET_NO_SINGLE_BATTERY, FLEET_SINGLE_TOUR, s.get("status"),
                   secs(s.get("wall_s")), kj(tour_J),
                   " / ".join(kj(b, 0) for b in batteries) or MISSING, _yes(beyond)))

    # ---- 2. the 40-buoy fleet -------------------------------------------------------------

    def _large_text(self, run):
        plan, f = run.get("plan"), run.get("figures") or {}
        within = verdicts.under(run.get("client_s"), verdicts.FLEET_LARGE_GOAL_S)
        if run.get("state") != "succeeded":
            within = False
        self.goals.append(("the 5-aircraft, 40-buoy fleet within %s s with 2 workers"
                           % fnum(verdicts.FLEET_LARGE_GOAL_S),
                           "%s s" % secs(run.get("client_s")), within))
        rows = [["client: submit to its end", secs(run.get("client_s"))],
                ["job record: created to finished", secs(run.get("record_s"))],
                ["job record: started to finished", secs(run.get("record_running_s"))],
                ["CPU of the server and its solver processes (user + system)",
                 secs(run.get("cpu_s"))],
                ["CPU / client wall time (2 at most with 2 workers)",
                 fnum(_parallelism(run), 3)],
                ["CPU of the machine's other work meanwhile", secs(_others_cpu_s(run))]]
        text = ("### The 5-aircraft, 40-buoy fleet with 2 workers\n\n"
                "`bench/scenarios/%s.json` as a job of a fresh `buoyplan %s`: %s (%s), "
                "%s kJ, makespan %s s, %s child jobs; all data in: %s; every aircraft within "
                "its battery: %s; never worse than the baseline: %s (gain %s). Load average "
                "(1 / 5 / 15 min) at submit %s, at the end %s.\n\n"
                % (run.get("name"), "serve --store memory --workers 2", run.get("state"),
                   (plan or {}).get("status"), kj((plan or {}).get("energy_J")),
                   secs((plan or {}).get("makespan_s")), run.get("children"),
                   _yes(f.get("all_data_in")), _yes(f.get("all_within_battery")),
                   _yes(f.get("never_worse")),
                   pct(((plan or {}).get("baseline") or {}).get("energy_gain")),
                   " / ".join(run.get("loadavg_start") or []),
                   " / ".join(run.get("loadavg_end") or [])))
        return (text + md_table(["time", "s"], rows)
                + "\nGoal: ends within %s s with 2 workers: %s%s.\n"
                % (fnum(verdicts.FLEET_LARGE_GOAL_S), verdicts.goal_verdict(within),
                   _large_why(run, within)))

    # ---- 3. scale -------------------------------------------------------------------------

    def _scale_text(self, m):
        runs = m["scale"]
        rows = [[r["worker_processes"], r.get("repeat", 0) + 1, r.get("state"),
                 secs(r.get("client_s")), secs(r.get("record_s")), r.get("children"),
                 secs(r.get("cpu_s")), fnum(_parallelism(r), 3), secs(_others_cpu_s(r)),
                 kj((r.get("plan") or {}).get("energy_J"), 6), _yes(r.get("same_as_memory")),
                 "%s → %s" % (" / ".join(r["loadavg_start"]), " / ".join(r["loadavg_end"]))]
                for r in runs]
        fastest = [_fastest(runs, n) for n in (1, 2)]
        factor = verdicts.speedup(*(r and r["client_s"] for r in fastest))
        met = verdicts.speedup_met(factor)
        self.goals.append(("two worker processes at least %s× faster than one"
                           % fnum(verdicts.FLEET_SPEEDUP_GOAL), "%s×" % fnum(factor, 3), met))
        self.goals.append(("the same plan both ways", "%d runs compared" % len(runs),
                           m["scale_same_plan"]))
        return ("### Scale: one worker process against two\n\n"
                "`examples/%s.json` as a job of an API replica (`serve --workers 0`) over a "
                "fresh `redis-server` on 127.0.0.1 for each job (nothing answered from a "
                "cache of an earlier one), solved by one and by two `buoyplan worker "
                "--workers 1` processes, in turn, %d times each, in this one run. The machine "
                "has %d CPUs and other work: beside each job's own CPU (the API's and the "
                "workers' processes, their solver processes included), the CPU the machine "
                "spent on everything else meanwhile (/proc/stat's busy time less ours).\n\n"
                % (FLEET_NO_SINGLE_BATTERY, max(r.get("repeat", 0) for r in runs) + 1,
                   m["cpus"])
                + md_table(["worker processes", "run", "job", "client: submit to end (s)",
                            "job record (s)", "child jobs", "CPU of its processes (s)",
                            "CPU / wall", "others' CPU meanwhile (s)", "energy (kJ)",
                            "the memory store's plan", "load average before → after"], rows)
                + "\nSpeed-up with two (the fastest run of each: other work only slows a run "
                  "down): **%s×** against the goal of %s×: %s%s. The same plan every run "
                  "(each aircraft's buoys, its energy to %s): %s.\n"
                % (fnum(factor, 3), fnum(verdicts.FLEET_SPEEDUP_GOAL),
                   verdicts.goal_verdict(met), _scale_why(fastest, met),
                   fnum(verdicts.FLEET_SAME_PLAN_REL_TOL), _yes(m["scale_same_plan"])))

    # ---- 4. wind --------------------------------------------------------------------------

    def _wind_text(self, examples):
        calm, windy = (examples.get(name) or {} for name in FLEET_WIND)
        if not (calm.get("plan") and windy.get("plan")):
            return "### In wind\n\n**Not measured** (a plan is missing).\n"
        scenario = calm["scenario"]
        groups = clusters(scenario["buoys"], scenario["mission"].get("cluster_radius_m", 300))
        launches = {u["id"]: u["start"] for u in scenario["mission"]["uavs"]}
        winds = [run["scenario"]["wind"]["velocity"] for run in (calm, windy)]
        speeds = [range_airspeed(calm["plan"]["params"], w) for w in winds]
        owners = [cluster_owners(run["plan"], groups) for run in (calm, windy)]
        rows = []
        for i, group in enumerate(groups):
            point = centroid(scenario["buoys"], group)
            trips = ["%s / %s" % tuple(secs(round_trip_s(launch, point, w, v))
                                       for w, v in zip(winds, speeds))
                     for launch in launches.values()]
            rows.append([" ".join(group), owners[0][i] or "split", owners[1][i] or "split"]
                        + trips)
        differ = verdicts.assigns_differently(*(_assignment(run) for run in (calm, windy)))
        self.goals.append(("the field in 10 m/s wind assigned differently", "the same "
                           "buoys per aircraft" if differ is False else "", differ))
        return ("### In wind: the same field in 10 m/s\n\n"
                "`%s` (wind %s m/s) against `%s` (wind %s m/s): the clusters (single linkage "
                "within %s m), which aircraft serves each, and each cluster's round trip "
                "from each launch point to its centre and back at the range airspeed (%s / "
                "%s m/s: solver/tour.h's `range_airspeed` and `flight_time`, computed here), "
                "in the first wind / the second.\n\n"
                % (FLEET_WIND[0], _vector(winds[0]), FLEET_WIND[1], _vector(winds[1]),
                   fnum(scenario["mission"].get("cluster_radius_m", 300)), fnum(speeds[0]),
                   fnum(speeds[1]))
                + md_table(["cluster", "aircraft, %s m/s" % _vector(winds[0]),
                            "aircraft, %s m/s" % _vector(winds[1])]
                           + ["round trip from %s (s)" % uav for uav in launches], rows)
                + "\n" + self._wind_why(groups, launches, scenario["buoys"], winds, speeds,
                                        {name: examples[name] for name in FLEET_WIND})
                + "\nGoal: the field in 10 m/s wind assigned differently from the calm one: "
                  "%s%s.\n" % (verdicts.goal_verdict(differ),
                               "" if differ is not False else
                               " (the same buoys per aircraft; only the visiting orders differ)"
                               if _orders(calm) != _orders(windy) else
                               " (the same buoys per aircraft)"))

    def _wind_why(self, groups, launches, buoys, winds, speeds, runs):
        """The assignments least in transit flight time in each wind, and which the plans
        took: why the wind did or did not change the assignment."""
        ranked = [ranked_assignments(groups, buoys, launches, w, v, FLEET_MOST_CLUSTERS)
                  for w, v in zip(winds, speeds)]
        chosen = [(tuple(cluster_owners(run["plan"], groups)), name)
                  for name, run in runs.items()]
        shown = []
        for ranking in ranked:
            shown += [owners for _, owners in ranking[:WIND_RANKS_SHOWN] if owners not in shown]
        rows = []
        for owners in shown:
            cells = []
            for ranking in ranked:
                rank = next(i for i, (_, o) in enumerate(ranking) if o == owners)
                cells += [secs(ranking[rank][0]), rank + 1]
            rows.append([_owners_label(groups, owners, launches)] + cells
                        + [" ".join("`%s`" % n for o, n in chosen if o == owners)])
        best = [ranking[0] for ranking in ranked]
        same_best = best[0][1] == best[1][1]
        return ("Why, in flight time: every assignment of the four clusters (each named by "
                "its first buoy) with at most %d per aircraft (a plan's two-cluster tours use "
                "up to %s of a battery; one tour of all four needs the %s kJ above), by its "
                "transit time: each aircraft's cluster centres in their best order from its "
                "launch point and back at the range airspeed, summed (the loiters' time at the "
                "clusters is the same whoever flies them: one airframe). The %d least in each "
                "wind:\n\n" % (FLEET_MOST_CLUSTERS, pct(_most_battery_used(runs)),
                                 kj(self._single_tour_J()), WIND_RANKS_SHOWN)
                + md_table(["assignment", "flight time, %s m/s (s)" % _vector(winds[0]), "rank",
                            "flight time, %s m/s (s)" % _vector(winds[1]), "rank",
                            "the plan of"], rows)
                + "\nThe least in flight time is %s in both winds (%s s and %s s)%s. A wind w "
                  "at airspeed V stretches a round trip along it by 1/(1 − (w/V)²) and across "
                  "it by 1/√(1 − (w/V)²): %s× and %s× in the second wind, so every "
                  "assignment's time grows by about as much, and their order hardly moves.%s\n"
                % ("the same" if same_best else "not the same", secs(best[0][0]),
                   secs(best[1][0]), _runner_up_text(ranked) if same_best else "",
                   fnum(_stretch(winds[1], speeds[1], 1.0), 3),
                   fnum(_stretch(winds[1], speeds[1], 0.5), 3),
                   " The plans still differ: flight time at one airspeed is the search's "
                   "estimate, which only ranks the moves it prices; the plan is the least exact "
                   "energy of the tours it priced (the objective), and in the second wind that "
                   "is the assignment this estimate ranks second." if same_best and
                   len({o for o, _ in chosen}) > 1 else ""))

    def _goals_table(self):
        return ("### The issue's goals\n\n"
                + md_table(["goal", "measured", "verdict"],
                           [[goal, measured, verdicts.goal_verdict(met)]
                            for goal, measured, met in self.goals]))

    # ---- 5. the picture, the CSV ------------------------------------------------------------

    def _figure_text(self, m):
        svg = self.data_path(FIGURE)
        if m.get("svg_drawn") and not svg.exists():
            self.bench.results.draw(None, svg)  # a re-render: the recorded drawing
        if not svg.exists():
            return "The plan of `%s` could not be drawn.\n" % FLEET_NO_SINGLE_BATTERY
        return ("The plan of `%s` (`buoyplan render --format svg`, one colour per aircraft):"
                "\n\n![fleet plan](%s)\n" % (FLEET_NO_SINGLE_BATTERY, self.link(FIGURE)))

    @staticmethod
    def _csv_rows(m):
        runs = dict(m["examples"], **{m["large"]["name"]: m["large"]})
        return [dict(scenario=name, uav=p["uav"], buoys=" ".join(p["buoys"]),
                     energy_J=p["energy_J"], checked_energy_J=p["checked_energy_J"],
                     battery_J=p["battery_J"], battery_used=p["battery_used"],
                     duration_s=p["duration_s"], checked=p["checked"],
                     within_battery=p["within_battery"])
                for name, run in runs.items() for p in run.get("parts") or []]


def _example_met(run):
    f = run.get("figures")
    if not f:
        return False
    return bool(f["all_data_in"] and f["each_buoy_once"] and f["all_within_battery"]
                and f["all_checked"] and f["energy_agrees"] and f["never_worse"])


def _orders(run):
    return {p["uav"]: p["buoys"] for p in run["plan"]["fleet"]}


def _assignment(run):
    return {p["uav"]: sorted(p["buoys"]) for p in run["plan"]["fleet"]}


def _owners_label(groups, owners, launches):
    """An assignment as `south: a1 b1; north: c1 d1` (a cluster by its first buoy)."""
    return "; ".join("%s: %s" % (uav, " ".join(g[0] for g, o in zip(groups, owners) if o == uav))
                     for uav in launches if uav in owners)


def _most_battery_used(runs):
    return max((p.get("battery_used") or 0.0 for run in runs.values() for p in run["plan"]["fleet"]),
               default=None)


def _runner_up_text(ranked):
    """How far behind the least the next assignment is, in each wind."""
    return (", the next %s s and %s s behind it"
            % tuple(secs(r[1][0] - r[0][0]) if len(r) > 1 else MISSING for r in ranked))


def _stretch(wind, airspeed, power):
    """A round trip's time in WIND over its calm time: along the wind (POWER 1) or across."""
    return (1.0 - (wind[0] ** 2 + wind[1] ** 2) / airspeed ** 2) ** -power


def _vector(v):
    return "(%s, %s)" % (fnum(v[0]), fnum(v[1]))


def _parallelism(run):
    """CPU seconds per wall second: how many solves ran at once, on average."""
    if not run.get("cpu_s") or not run.get("client_s"):
        return None
    return run["cpu_s"] / run["client_s"]


def _large_why(run, within):
    if within is not False:
        return ""
    if run.get("state") != "succeeded":
        return " (the job ended %s)" % run.get("state")
    return (": %s s, %s child jobs on 2 workers, %s CPU seconds, %s"
            % (secs(run.get("client_s")), run.get("children"), secs(run.get("cpu_s")),
               _contention(run)))


def _fastest(runs, processes):
    done = [r for r in runs if r["worker_processes"] == processes and r.get("state") ==
            "succeeded" and r.get("client_s")]
    return min(done, key=lambda r: r["client_s"], default=None)


def _others_cpu_s(run):
    """The CPU the machine spent on other work while the job ran (None before it was
    recorded)."""
    if run.get("machine_busy_s") is None or run.get("cpu_s") is None:
        return None
    return max(0.0, run["machine_busy_s"] - run["cpu_s"])


def _contention(run):
    """Why a run was slow, from its CPU figures: how many solves it kept busy at once, and
    how many cores other work took meanwhile."""
    others = _others_cpu_s(run)
    return ("%s CPU per wall second of its own, while other work took %s CPU seconds (%s "
            "per wall second)" % (fnum(_parallelism(run), 3), secs(others),
                                  fnum(others / run["client_s"], 3) if others is not None
                                  else MISSING))


def _scale_why(fastest, met):
    if met is not False or None in fastest:
        return ""
    return ("; with one worker %s; with two %s" % tuple(_contention(r) for r in fastest))
