"""Issue 24: plans flown in a wind known only roughly. Three scenarios, three policies each
(the nominal plan, a naive baseline found by search, the risk-bounded plan), every plan's risk
measured on fresh draws by `buoyplan check`; the issue's verdicts; energy against risk; the
nominal 8-shape's risk as the forecast error grows; the 1000-draw timing."""

import concurrent.futures
import shutil

from .. import svgplot, verdicts
from ..config import (NAIVE_AMAX_SCALES, NAIVE_BISECTION_STEPS, NAIVE_MARGINS_MPS,
                      NAIVE_MAX_SOLVES, NAIVE_MAX_WALL_S, NAIVE_SCALE_RANGE, RISK_BREACH_DRAWS,
                      RISK_FRESH_DRAWS, RISK_IN_SAMPLE_DRAWS, RISK_SCREEN_DRAWS,
                      RISK_STD_SWEEP_DRAWS, RISK_STD_SWEEP_MPS)
from ..files import write_csv
from ..risk_measure import (NaiveSearch, breach_kinds, cheapest_meeting, risk_bench_timing,
                            risk_on_draws, risk_row)
from ..scenarios import risk_cluster, risk_eight, risk_transit
from ..text import MISSING, fnum, kj, md_table, pct, secs
from ..verdicts import RISK_EPS
from .base import Section

# key, the page's name, the scenario, its expected nominal solve seconds
SCENARIOS = [("eight", "a. 6 Gbit 8-shape, M = 15, 10 m/s", risk_eight, 1.0),
             ("cluster", "b. three-buoy cluster, 5 laps, 5 m/s", risk_cluster, 7.0),
             ("transit", "c. 1 Gbit transit, 5 m/s headwind", risk_transit, 0.6)]
POLICIES = [("nominal", "nominal"), ("naive", "naive baseline"), ("bounded", "risk-bounded")]
NAIVE_CONFIG = dict(margins_mps=NAIVE_MARGINS_MPS, amax_scales=NAIVE_AMAX_SCALES,
                    scale_range=NAIVE_SCALE_RANGE, steps=NAIVE_BISECTION_STEPS,
                    max_solves=NAIVE_MAX_SOLVES, max_wall_s=NAIVE_MAX_WALL_S,
                    draws=RISK_IN_SAMPLE_DRAWS, screen_draws=RISK_SCREEN_DRAWS,
                    eps=RISK_EPS)


def _bounded(scenario):
    s = dict(scenario)
    s["solver"] = {**s.get("solver", {}), "risk": {"max_probability": RISK_EPS}}
    return s


def _interval(row):
    if row.get("p_any") is None:
        return MISSING
    return "%s [%s, %s]" % (pct(row["p_any"], 2), pct(row["p_any_lo"], 2),
                            pct(row["p_any_hi"], 2))


def _why(goal, bounded, naive):
    """What the numbers say about a goal the risk-bounded plan missed (GOAL: its index in
    the verdict table: risk, against the baseline, premium, solve time)."""
    if bounded.get("p_any") is None:
        return "no risk-bounded plan measured"
    if goal == 0:
        return "envelope breaches in %s of flights, data shortfalls in %s" % (
            pct(bounded["p_envelope"], 1), pct(bounded["p_shortfall"], 1))
    if goal == 1 and naive.get("energy_mean_J") is None:
        return "no naive candidate met ε within the search's grid and budget"
    if goal == 1:
        return "the naive baseline's plan is %s cheaper, at P(any) %s" % (
            pct(-verdicts.premium(naive["energy_mean_J"], bounded["energy_mean_J"]), 1),
            pct(naive["p_any"], 2))
    if goal == 2 and naive.get("premium") is not None:
        return "the naive baseline's premium: %s" % pct(naive["premium"], 1)
    return ""


class WindRisk(Section):
    title = "11. Issue 24: the risk of plans flown in a wind known only roughly"

    def add_jobs(self):
        self.nominal, self.bounded = {}, {}
        for key, _, make, est_s in SCENARIOS:
            self.nominal[key] = self.add_job("risk_%s_nominal" % key, make(), est_s)
            self.bounded[key] = self.add_job("risk_%s_bounded" % key, _bounded(make()),
                                             10 * est_s)

    # -- measuring (after the solves; a re-render reads plans/risk.json) ------------------
    def _measure(self, runner):
        work = runner.work / "risk"
        work.mkdir(exist_ok=True)
        timing = risk_bench_timing(runner.exe.parent)  # alone: the machine as quiet as it gets
        searches = {key: NaiveSearch(runner.exe, work, key, job.scenario,
                                     job.plan["params"], NAIVE_CONFIG)
                    for key, job in self.nominal.items() if job.plan}
        with concurrent.futures.ThreadPoolExecutor(max_workers=runner.workers) as pool:
            # The searches first: each is a chain of solves, the longest work.
            tasks = [pool.submit(search.search, m, c)
                     for search in searches.values() for m, c in search.combos()]
            fresh = {(key, policy): pool.submit(self._fresh, runner, job, work)
                     for policy, jobs in (("nominal", self.nominal), ("bounded", self.bounded))
                     for key, job in jobs.items()}
            sweep = [pool.submit(self._sweep_point, runner, std, work)
                     for std in RISK_STD_SWEEP_MPS]
            breaches = {key: pool.submit(self._breaches, runner, job, work)
                        for key, job in self.nominal.items()}
            for task in tasks:
                task.result()
            naive = {key: pool.submit(self._naive_fresh, runner, search, work)
                     for key, search in searches.items()}
            return dict(
                fresh_draws=RISK_FRESH_DRAWS, in_sample_draws=RISK_IN_SAMPLE_DRAWS,
                eps=RISK_EPS, naive_config=NAIVE_CONFIG, timing=timing,
                sweep=[f.result() for f in sweep],
                scenarios={key: dict(
                    nominal=fresh[(key, "nominal")].result(),
                    bounded=fresh[(key, "bounded")].result(),
                    bounded_reported=risk_row((self.bounded[key].plan or {}).get("risk")),
                    breaches=breaches[key].result(), flights=RISK_BREACH_DRAWS,
                    **(naive[key].result() if key in naive else {}))
                    for key, _, _, _ in SCENARIOS})

    @staticmethod
    def _fresh(runner, job, work):
        if not job.plan:
            return {}
        return risk_row(risk_on_draws(runner.exe, job.scenario, runner.plan_path(job),
                                      RISK_FRESH_DRAWS, work / (job.key + ".fresh.json")))

    def _sweep_point(self, runner, std_mps, work):
        job = self.nominal["eight"]
        if not job.plan:
            return dict(std_mps=std_mps)
        scenario = dict(job.scenario, wind=dict(job.scenario["wind"]))
        scenario["wind"]["uncertainty"] = dict(scenario["wind"]["uncertainty"], std_mps=std_mps)
        draws = (RISK_STD_SWEEP_DRAWS, RISK_FRESH_DRAWS[1])
        risk = risk_on_draws(runner.exe, scenario, runner.plan_path(job), draws,
                             work / ("sweep_std%g.json" % std_mps))
        return dict(std_mps=std_mps, **risk_row(risk))

    @staticmethod
    def _breaches(runner, job, work):
        if not job.plan:
            return {}
        return breach_kinds(runner.exe, runner.scenario_path(job), runner.plan_path(job),
                            RISK_BREACH_DRAWS)

    def _naive_fresh(self, runner, search, work):
        """The naive choice on fresh draws; its plan kept as plans/risk_KEY_naive.json."""
        choice = cheapest_meeting(search.tried, RISK_EPS)
        result = dict(naive_tried=search.tried, naive_stopped=search.budget.stopped,
                      naive_choice=choice, naive={})
        if choice:
            plans = self.data_path("plans")
            plans.mkdir(exist_ok=True)
            shutil.copy(choice["plan"], plans / ("risk_%s_naive.json" % search.key))
            result["naive"] = risk_row(risk_on_draws(
                runner.exe, search.scenario, choice["plan"], RISK_FRESH_DRAWS,
                work / (search.key + "_naive.fresh.json")))
        return result

    # -- the page ---------------------------------------------------------------------------
    def report(self):
        for job in list(self.nominal.values()) + list(self.bounded.values()):
            self.plan(job, job.key)
        jobs = list(self.nominal.values()) + list(self.bounded.values())
        self.show_on_page(*[j for j in jobs if (j.summary or {}).get("passed")])
        m = self.bench.results.measured("risk", self._measure)
        out = self.heading()
        if not m:
            return "\n".join(out + ["**Not measured** (no plans/risk.json).\n"])
        rows = self._policy_rows(m)
        write_csv(self.data_path("risk.csv"), rows)
        write_csv(self.data_path("risk_naive.csv"), self._candidate_rows(m))
        write_csv(self.data_path("risk_std.csv"), m["sweep"])
        self._energy_figure(m, rows)
        self._sweep_figure(m)
        out.append(self._intro(m))
        for key, name, _, _ in SCENARIOS:
            out.append("**%s**\n" % name)
            out.append(self._policy_table([r for r in rows if r["scenario"] == key]))
            out.append(self._naive_text(key, m["scenarios"][key]))
        out.append(self._verdict_table(rows))
        out.append("![energy against risk](%s)\n" % self.link("fig_risk_energy.svg"))
        out.append(self._sweep_text(m))
        out.append(self._timing_text(m.get("timing")))
        return "\n".join(out)

    def _policy_rows(self, m):
        rows = []
        for key, _, _, _ in SCENARIOS:
            data = m["scenarios"][key]
            nominal_mean = data["nominal"].get("energy_mean_J")
            for policy, label in POLICIES:
                r = data.get(policy) or {}
                rows.append(dict(
                    scenario=key, policy=label, **{k: r.get(k) for k in (
                        "p_any", "p_shortfall", "p_envelope", "energy_mean_J", "energy_p95_J",
                        "worst_fraction_p5", "samples", "seed")},
                    p_any_lo=(r.get("p_any_ci95") or [None])[0],
                    p_any_hi=(r.get("p_any_ci95") or [None, None])[1],
                    premium=verdicts.premium(r.get("energy_mean_J"), nominal_mean),
                    **self._solve_figures(key, policy, data)))
        return rows

    def _solve_figures(self, key, policy, data):
        if policy == "naive":
            tried = data.get("naive_tried") or []
            choice = data.get("naive_choice")
            return dict(solve_s=sum(t["solve_s"] + t.get("check_s", 0) for t in tried),
                        cpu_s=None, solves=len(tried),
                        status="s = %s, m = %s, c = %s" % (
                            fnum(choice["scale"], 4), fnum(choice["margin_mps"]),
                            fnum(choice["amax_scale"])) if choice else "none met ε")
        job = (self.nominal if policy == "nominal" else self.bounded)[key]
        s = job.summary or {}
        return dict(solve_s=s.get("wall_s"), cpu_s=s.get("cpu_s"), solves=1,
                    status=s.get("status"))

    @staticmethod
    def _policy_table(rows):
        table = [[r["policy"], r["status"], _interval(r), pct(r["p_shortfall"], 2),
                  pct(r["p_envelope"], 2),
                  "%s / %s" % (kj(r["energy_mean_J"]), kj(r["energy_p95_J"])),
                  pct(r["premium"], 1),
                  ("%s (%d solves)" % (secs(r["solve_s"]), r["solves"]) if r["solves"] > 1
                   else secs(r["solve_s"]))]
                 for r in rows]
        return md_table(["policy", "plan", "P(any) [ci95]", "data shortfall", "envelope",
                         "energy mean / p95 (kJ)", "premium over nominal", "solve time (s)"],
                        table)

    def _intro(self, m):
        fresh, ins, naive = m["fresh_draws"], m["in_sample_draws"], m["naive_config"]
        return (
            "Each plan flown by the simulator in %d fresh draws (`buoyplan check` against its "
            "scenario with solver.risk {samples: %d, seed: %d}, a seed no planning used) of "
            "the forecast error (`std_mps`, 1 σ per axis) and gusts (Gauss-Markov). Policies: "
            "the **nominal** plan (`solve`, no bound); the **naive baseline**, the cheapest "
            "plan of a search over a uniform data scale s (bisected in [%s, %s], %d steps), an "
            "airspeed margin m (v_stall raised to max(|wind|, v_stall) + m, m ∈ {%s} m/s) and "
            "an a_max scale c ∈ {%s}, each candidate solved and judged by `check` against the "
            "original scenario on %d in-sample draws (seed %d; a candidate whose 95 %% interval "
            "on the first %d lies above ε stops there), the cheapest by in-sample "
            "mean energy with P(any) ≤ %s; the **risk-bounded** plan (solver.risk."
            "max_probability = %s). Premium: mean energy over the nominal plan's mean energy "
            "(both on the fresh draws) − 1. Solve time: the solver's wall seconds (the naive "
            "baseline: its whole search, solves and checks). Data: [risk.csv](%s), every naive "
            "candidate: [risk_naive.csv](%s).\n"
            % (fresh[0], fresh[0], fresh[1], fnum(naive["scale_range"][0]),
               fnum(naive["scale_range"][1]), naive["steps"],
               ", ".join(fnum(x) for x in naive["margins_mps"]),
               ", ".join(fnum(x) for x in naive["amax_scales"]), ins[0], ins[1],
               naive["screen_draws"], pct(m["eps"], 0), pct(m["eps"], 0),
               self.link("risk.csv"), self.link("risk_naive.csv")))

    @staticmethod
    def _naive_text(key, data):
        tried = data.get("naive_tried") or []
        choice = data.get("naive_choice")
        met = sum(1 for t in tried if t.get("p_any") is not None and t["p_any"] <= RISK_EPS)
        best = min((t for t in tried if t.get("p_any") is not None),
                   key=lambda t: t["p_any"], default=None)
        text = ["Naive search: %d candidates tried, %d met P(any) ≤ %s in sample%s." % (
            len(tried), met, pct(RISK_EPS, 0),
            "; the budget stopped it at %s" % data["naive_stopped"]
            if data.get("naive_stopped") else "")]
        if choice:
            text.append("Chosen: s = %s, m = %s m/s, c = %s (in sample: P(any) %s, %s kJ)." % (
                fnum(choice["scale"], 4), fnum(choice["margin_mps"]),
                fnum(choice["amax_scale"]), pct(choice["p_any"], 2),
                kj(choice["energy_mean_J"])))
        elif best:
            text.append("None met it; the least in-sample P(any) was %s (s = %s, m = %s, "
                        "c = %s)." % (pct(best["p_any"], 1), fnum(best["scale"], 4),
                                      fnum(best["margin_mps"]), fnum(best["amax_scale"])))
        reported = data.get("bounded_reported") or {}
        if reported.get("p_any") is not None:
            text.append("The risk-bounded plan reports P(any) %s on %d draws (seed %s, out of "
                        "sample: %s)." % (pct(reported["p_any"], 2), reported["samples"],
                                          reported["seed"],
                                          "yes" if reported.get("out_of_sample") else "no"))
        breaches = data.get("breaches") or {}
        if breaches:
            text.append("The nominal plan's failures, in %d single drawn flights: %s." % (
                data["flights"], ", ".join("%s %d" % kv for kv in breaches.items())))
        return " ".join(text) + "\n"

    @staticmethod
    def _candidate_rows(m):
        return [dict(scenario=key, **{k: v for k, v in t.items()
                                      if k not in ("plan", "p_any_ci95")})
                for key, data in m["scenarios"].items() for t in data.get("naive_tried") or []]

    def _verdict_table(self, rows):
        table = []
        for key, name, _, _ in SCENARIOS:
            by = {r["policy"]: r for r in rows if r["scenario"] == key}
            bounded, naive, nominal = by["risk-bounded"], by["naive baseline"], by["nominal"]
            ratio = verdicts.ratio(bounded["cpu_s"], nominal["cpu_s"])
            goals = [
                ("P(any) ≤ %s, upper 95 %% bound ≤ %s" % (
                    pct(verdicts.RISK_EPS, 0), pct(verdicts.RISK_UPPER_BOUND_MAX, 1)),
                 "%s, upper %s" % (pct(bounded["p_any"], 2), pct(bounded["p_any_hi"], 2)),
                 verdicts.risk_within_bound(bounded["p_any"], bounded["p_any_hi"])),
                ("expected energy below the naive baseline's",
                 "%s against %s kJ" % (kj(bounded["energy_mean_J"]), kj(naive["energy_mean_J"])),
                 verdicts.cheaper_than_baseline(bounded["energy_mean_J"],
                                                naive["energy_mean_J"])),
                ("premium over nominal ≤ %s" % pct(verdicts.RISK_PREMIUM_MAX, 0),
                 pct(bounded["premium"], 1), verdicts.premium_within(bounded["premium"])),
                ("solve time ≤ %s× the nominal's (CPU s)"
                 % fnum(verdicts.RISK_SOLVE_TIME_FACTOR),
                 "%s against %s s (%s×)" % (secs(bounded["cpu_s"]), secs(nominal["cpu_s"]),
                                            fnum(ratio, 2)),
                 verdicts.solve_time_within(ratio))]
            table += [[name.split(".")[0], g, measured, verdicts.goal_verdict(met),
                       _why(i, bounded, naive) if met is not True else ""]
                      for i, (g, measured, met) in enumerate(goals)]
        return ("The issue's goals for the risk-bounded plan (the premium goal is stated for "
                "scenario a, at std_mps 2; all three scenarios have std_mps 2):\n\n"
                + md_table(["scenario", "goal", "measured", "verdict", "why, from the numbers"],
                           table))

    def _energy_figure(self, m, rows):
        charts = []
        for key, name, _, _ in SCENARIOS:
            chart = svgplot.Chart(name, "P(any)", "mean energy (kJ)", width=440, height=330)
            tried = [t for t in m["scenarios"][key].get("naive_tried") or []
                     if t.get("p_any") is not None]
            chart.series("naive candidates (in sample)", [t["p_any"] for t in tried],
                         [t["energy_mean_J"] / 1e3 for t in tried], color="#bbbbbb",
                         line=False, hollow=True)
            for i, (policy, label) in enumerate(POLICIES):
                r = next(r for r in rows if r["scenario"] == key and r["policy"] == label)
                if r["p_any"] is not None and r["energy_mean_J"]:
                    chart.series(label, [r["p_any"]], [r["energy_mean_J"] / 1e3], color=i,
                                 line=False, marker="osd"[i])
            chart.vline(RISK_EPS, "ε")
            charts.append(chart)
        svgplot.write_svg(self.data_path("fig_risk_energy.svg"), charts, cols=3,
                          title="Mean energy against P(any), %d fresh draws"
                          % m["fresh_draws"][0])

    def _sweep_figure(self, m):
        points = [p for p in m["sweep"] if p.get("p_any") is not None]
        chart = svgplot.Chart("nominal 8-shape (scenario a) as std_mps grows", "std_mps (m/s)",
                              "probability")
        for i, (field, label) in enumerate((("p_any", "any"), ("p_shortfall", "data shortfall"),
                                            ("p_envelope", "envelope"))):
            chart.series(label, [p["std_mps"] for p in points], [p[field] for p in points],
                         color=i, marker="osd"[i])
        svgplot.write_svg(self.data_path("fig_risk_std.svg"), [chart])

    def _sweep_text(self, m):
        table = [[fnum(p["std_mps"]), pct(p.get("p_any"), 1), pct(p.get("p_shortfall"), 1),
                  pct(p.get("p_envelope"), 1), kj(p.get("energy_mean_J"))] for p in m["sweep"]]
        return ("The nominal plan of scenario a checked against its scenario with each std_mps "
                "(gusts as in a), %d draws each ([risk_std.csv](%s)):\n\n"
                % (next((p["samples"] for p in m["sweep"] if p.get("samples")), 0),
                   self.link("risk_std.csv"))
                + md_table(["std_mps", "P(any)", "data shortfall", "envelope",
                            "mean energy (kJ)"], table)
                + "\n![risk against std_mps](%s)\n" % self.link("fig_risk_std.svg"))

    @staticmethod
    def _timing_text(timing):
        if not timing:
            return "The 1000-draw timing: **not measured** (no build/risk_bench).\n"
        return ("The risk's cost (`build/risk_bench`, one thread): %d draws of the 6 Gbit "
                "8-shape plan in %s s wall, %s s CPU; the issue's budget is 1 s on one core: "
                "%s.\n" % (timing["draws"], secs(timing["seconds"]),
                           secs(timing["cpu_seconds"]),
                           verdicts.goal_verdict(verdicts.risk_timing_within(
                               timing["cpu_seconds"], timing["draws"]))))
