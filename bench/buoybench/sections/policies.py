"""Issue 25: four policies in a wind known only roughly. Two scenarios, each at three forecast
errors; in every cell the same seeded episodes flown by (a) the nominal plan open loop, (b) the
risk-bounded plan open loop, (c) the risk-bounded plan re-planned online, and compared with
(d) the clairvoyant plan, solved for the episode's true mean wind; the issue's goals for (c)."""

import concurrent.futures

from .. import svgplot, verdicts
from ..config import (POLICIES_BATTERY_FACTOR, POLICIES_CLAIRVOYANT_K, POLICIES_EPISODES,
                      POLICIES_SEED, POLICIES_STD_MPS)
from ..files import log, write_csv
from ..policies_measure import (breach_counts, cell_scenario, clairvoyant_scenario,
                                episode_rows, floor_energy, fly, gusts_only, paired_figures,
                                plan_lap_timing, write_scenario)
from ..risk_measure import solve
from ..scenarios import ISSUE24_GUSTS
from ..stats import median
from ..text import MISSING, fnum, kj, md_table, pct
from ..verdicts import RISK_EPS
from .base import Section


# key, the page's name (the nominal plans are section 11's: the same forecasts, and a plan
# for the forecast does not depend on its uncertainty)
SCENARIOS = [("eight", "a. 6 Gbit 8-shape, M = 15, wind (0, 10) m/s"),
             ("cluster", "b. three-buoy cluster, 5 laps, 5 m/s from the south")]
# key, label, the plan flown, the policy of `simulate`
FLOWN = [("nominal", "(a) nominal, open loop", "nominal", "open"),
         ("bounded", "(b) risk-bounded, open loop", "bounded", "open"),
         ("online", "(c) risk-bounded, online", "bounded", "online")]
CLAIRVOYANT_LABEL = "(d) clairvoyant"
GOALS = ["all data in ≥ %s" % pct(verdicts.POLICY_DATA_IN_GOAL, 0),
         "no envelope breach ≥ %s" % pct(verdicts.POLICY_NO_ENVELOPE_GOAL, 0),
         "median ≤ %s above (d)" % pct(verdicts.POLICY_CLAIRVOYANT_GAP_MAX, 0),
         "median below (a)'s and (b)'s"]


def _cell_key(key, std):
    return "%s_s%g" % (key, std)


def _share(summary, name):
    """(value, ci95) of a share of episodes: data_in, or the complement of a breach's."""
    if not summary:
        return None, None
    if name == "data_in":
        p = summary["data_in"]
        return p["value"], p["ci95"]
    p = summary["probability"].get(name)
    return (None, None) if p is None else (p["value"], p["ci95"])


def _share_text(value, ci):
    if value is None:
        return MISSING
    return "%s [%s, %s]" % (pct(value, 1), pct(ci[0], 1), pct(ci[1], 1))


def cell_row(key, std, policy, label, flown):
    """The page's figures of one policy in one cell, from `simulate`'s summary."""
    summary = (flown or {}).get("summary")
    energy = (summary or {}).get("energy_J") or {}
    data_in, data_ci = _share(summary, "data_in")
    envelope, envelope_ci = _share(summary, "envelope")
    battery, battery_ci = _share(summary, "battery")
    return dict(scenario=key, std_mps=std, policy=policy, label=label,
                episodes=(summary or {}).get("samples"),
                data_in=data_in, data_in_lo=(data_ci or [None])[0],
                data_in_hi=(data_ci or [None, None])[1],
                envelope=envelope, envelope_lo=(envelope_ci or [None])[0],
                envelope_hi=(envelope_ci or [None, None])[1],
                battery=battery, battery_lo=(battery_ci or [None])[0],
                battery_hi=(battery_ci or [None, None])[1],
                energy_mean_J=energy.get("mean"), energy_p95_J=energy.get("p95"),
                energy_median_J=energy.get("p50"))


def online_verdicts(online, nominal, bounded):
    """The issue's four goals for (c) in one cell, from the cell's rows of (c), (a) and (b):
    [(measured, met)]."""
    data_in, envelope = online.get("data_in"), online.get("envelope")
    no_envelope = None if envelope is None else 1.0 - envelope
    ratio = online.get("paired_median_ratio")
    return [(data_in, verdicts.share_at_least(data_in, verdicts.POLICY_DATA_IN_GOAL)),
            (no_envelope, verdicts.share_at_least(no_envelope,
                                                  verdicts.POLICY_NO_ENVELOPE_GOAL)),
            (None if ratio is None else ratio - 1.0, verdicts.clairvoyant_gap_within(ratio)),
            (online.get("energy_median_J"),
             verdicts.below_every(online.get("energy_median_J"),
                                  [nominal.get("energy_median_J"),
                                   bounded.get("energy_median_J")]))]


class Policies(Section):
    title = "13. Issue 25: four policies in a wind known only roughly"

    def add_jobs(self):
        risk = self.section("risk")
        self.nominal = {key: self.reuse(risk.nominal[key]) for key, _ in SCENARIOS}

    # -- measuring (after the nominal solves; a re-render reads plans/policies.json) -----------
    def _measure(self, runner):
        work = runner.work / "policies"
        work.mkdir(exist_ok=True)
        cells = [(key, std) for key, _ in SCENARIOS if self.nominal[key].plan
                 for std in POLICIES_STD_MPS]
        with concurrent.futures.ThreadPoolExecutor(max_workers=runner.workers) as pool:
            # The bounded solves and the online flights are the long work: they go first.
            bounded = {cell: pool.submit(self._bounded, runner, work, *cell) for cell in cells}
            nominal_open = {cell: pool.submit(self._fly, runner, work, cell, "nominal", "open",
                                              runner.plan_path(self.nominal[cell[0]]))
                            for cell in cells}
            flown = {}
            for cell in cells:
                plan_path = bounded[cell].result()["plan_path"]
                flown[cell] = {policy: pool.submit(self._fly, runner, work, cell, policy, mode,
                                                   plan_path)
                               for policy, _, plan, mode in FLOWN if plan == "bounded"}
            clairvoyant = {cell: [pool.submit(self._clairvoyant, runner, work, cell, row)
                                  for row in nominal_open[cell].result()["rows"]
                                  if "mean_wind" in row]
                           for cell in cells}
            return dict(
                episodes=POLICIES_EPISODES, seed=POLICIES_SEED, eps=RISK_EPS,
                battery_factor=POLICIES_BATTERY_FACTOR, gusts=ISSUE24_GUSTS,
                clairvoyant_k=POLICIES_CLAIRVOYANT_K,
                nominal={key: self._plan_figures(job.plan) for key, job in self.nominal.items()},
                cells={_cell_key(*cell): dict(
                    scenario=cell[0], std_mps=cell[1],
                    bounded_plan={k: v for k, v in bounded[cell].result().items()
                                  if k != "plan_path"},
                    nominal=nominal_open[cell].result(),
                    **{policy: f.result() for policy, f in flown[cell].items()},
                    clairvoyant=[f.result() for f in clairvoyant[cell]])
                    for cell in cells})

    def _scenario(self, key, std):
        nominal = self.nominal[key]
        return cell_scenario(nominal.scenario, std, ISSUE24_GUSTS,
                             POLICIES_BATTERY_FACTOR * nominal.plan["energy_J"])

    def _bounded(self, runner, work, key, std):
        """The risk-bounded plan of the cell, at eps; its best plan even when it failed."""
        scenario = self._scenario(key, std)
        scenario["solver"] = {**scenario.get("solver", {}),
                              "risk": {"max_probability": RISK_EPS}}
        name = _cell_key(key, std) + "_bounded"
        plan_path = work / (name + ".plan.json")
        plan, wall = solve(runner.exe, scenario, work / (name + ".json"), plan_path)
        log("policies %s bounded: %s in %.0f s" % (name, (plan or {}).get("status"), wall))
        return dict(plan_path=plan_path, solve_s=wall, **self._plan_figures(plan))

    @staticmethod
    def _plan_figures(plan):
        plan = plan or {}
        risk = (plan.get("risk") or {}).get("probability") or {}
        entry_s, lap_s = plan_lap_timing(plan) if plan.get("laps") else (0.0, None)
        return dict(status=plan.get("status", "no plan"), energy_J=plan.get("energy_J"),
                    laps=plan.get("laps"), entry_s=entry_s, lap_s=lap_s,
                    reported_p_any=(risk.get("any") or {}).get("value"))

    def _fly(self, runner, work, cell, policy, mode, plan_path):
        key, std = cell
        name = "%s_%s" % (_cell_key(key, std), policy)
        scenario_path = write_scenario(work / (name + ".scenario.json"), self._scenario(key, std))
        out = fly(runner.exe, scenario_path, plan_path, POLICIES_EPISODES, mode, POLICIES_SEED)
        log("policies %s: %s" % (name, out.get("error") or "%d episodes"
                                 % len(out.get("episodes", []))))
        if "episodes" not in out:
            return dict(error=out.get("error"), rows=[])
        entry_s, lap_s = plan_lap_timing(self.nominal[key].plan)
        return dict(summary=out["summary"],
                    rows=episode_rows(out["episodes"], POLICIES_CLAIRVOYANT_K[key]),
                    breaches=breach_counts(out["episodes"], entry_s, lap_s))

    def _clairvoyant(self, runner, work, cell, row):
        """The plan for the episode's true mean wind, planned, and flown once in gusts of the
        cell's kind (a draw of its own: the episode's gusts come with its drawn error)."""
        key, std = cell
        name = "%s_clairvoyant_d%d" % (_cell_key(key, std), row["draw"])
        scenario = clairvoyant_scenario(self.nominal[key].scenario, row["mean_wind"])
        plan_path = work / (name + ".plan.json")
        plan, wall = solve(runner.exe, scenario, work / (name + ".json"), plan_path)
        out = dict(draw=row["draw"], mean_wind=row["mean_wind"], solve_s=wall,
                   status=(plan or {}).get("status", "no plan"),
                   energy_J=(plan or {}).get("energy_J"), flown_energy_J=None)
        if out["status"] in ("optimal", "feasible"):
            gusty = write_scenario(work / (name + "_gusts.json"),
                                   gusts_only(scenario, ISSUE24_GUSTS))
            flown = fly(runner.exe, gusty, plan_path, 1, "open",
                        POLICIES_SEED + 1000 + row["draw"])
            episodes = flown.get("episodes") or [{}]
            out["flown_energy_J"] = episodes[0].get("energy_J")
        return out

    # -- the page ---------------------------------------------------------------------------
    def report(self):
        for job in self.nominal.values():
            self.plan(job, job.key)  # kept by section 11 too, under the same name
        m = self.bench.results.measured("policies", self._measure)
        out = self.heading()
        if not m:
            return "\n".join(out + ["**Not measured** (no plans/policies.json).\n"])
        rows = self._rows(m)
        write_csv(self.data_path("policies.csv"), rows)
        write_csv(self.data_path("policies_paired.csv"), self._paired_rows(m))
        self._figures(rows)
        out.append(self._intro(m))
        for key, name in SCENARIOS:
            out.append("**%s**\n" % name)
            out.append(self._plans_text(key, m))
            out.append(self._table([r for r in rows if r["scenario"] == key]))
        out.append(self._verdict_table(m, rows))
        out.append("![median energy against std_mps](%s)\n"
                   % self.link("fig_policies_energy.svg"))
        out.append("![shares of episodes against std_mps](%s)\n"
                   % self.link("fig_policies_shares.svg"))
        return "\n".join(out)

    def _rows(self, m):
        rows = []
        for cell in m["cells"].values():
            key, std = cell["scenario"], cell["std_mps"]
            pairing = paired_figures(cell["online"].get("rows", []), cell["clairvoyant"])
            for policy, label, _, _ in FLOWN:
                row = cell_row(key, std, policy, label, cell.get(policy))
                if policy == "online":
                    row.update(paired=pairing["pairs"],
                               paired_median_ratio=pairing["median_ratio"],
                               paired_online_median_J=pairing["online_median_J"],
                               paired_clairvoyant_median_J=pairing["clairvoyant_median_J"])
                rows.append(row)
            floor = [floor_energy(c) for c in cell["clairvoyant"]
                     if c.get("status") in ("optimal", "feasible")]
            rows.append(dict(scenario=key, std_mps=std, policy="clairvoyant",
                             label=CLAIRVOYANT_LABEL, episodes=len(floor),
                             energy_mean_J=sum(floor) / len(floor) if floor else None,
                             energy_median_J=median(floor)))
        return rows

    @staticmethod
    def _paired_rows(m):
        rows = []
        for cell in m["cells"].values():
            online = {r["draw"]: r for r in cell["online"].get("rows", [])}
            for c in cell["clairvoyant"]:
                o = online.get(c["draw"], {})
                rows.append(dict(scenario=cell["scenario"], std_mps=cell["std_mps"],
                                 draw=c["draw"], mean_wind_e=c["mean_wind"][0],
                                 mean_wind_n=c["mean_wind"][1], clairvoyant_status=c["status"],
                                 clairvoyant_J=c["energy_J"],
                                 clairvoyant_flown_J=c.get("flown_energy_J"),
                                 online_J=o.get("energy_J"),
                                 online_data_in=o.get("data_in"),
                                 online_envelope=o.get("envelope"),
                                 clairvoyant_solve_s=c["solve_s"]))
        return rows

    def _intro(self, m):
        return (
            "Every cell (scenario, `std_mps`) flies the same %d episodes (`buoyplan simulate "
            "--episodes %d --seed %d`, one seed for every policy and cell: episode e meets draw "
            "e of the forecast error, N(0, std_mps) per axis, and gusts of %s m/s, %s s, on "
            "top). The scenarios have no battery: each cell's has `params.battery_J` = %s × "
            "the nominal plan's energy. Policies: **(a)** the nominal plan (section 11's: "
            "`solve` for the forecast, the same in every cell of a scenario), flown open "
            "loop; **(b)** the risk-bounded plan (`solver.risk.max_probability` = %s, "
            "solved for the cell's scenario; its best plan when its status is `failed`), "
            "open loop; **(c)** (b) flown online (re-planned at the start, at every lap's "
            "end and when the measured wind moves by more than 1 m/s, lapping until the data "
            "is in); **(d)** "
            "clairvoyant: a plan solved for the episode's true mean wind (the `mean_wind` of "
            "its episode), known exactly, for the first K episodes of each cell (K = %s). "
            "(d)'s energy is its plan **flown once in gusts** of the cell's kind (std_mps 0, "
            "the same gust process, a draw of its own): a plan for the true mean wind still "
            "meets the gusts; its planned energy is in the paired CSV. The gap to (d): the median "
            "over the paired episodes of (c)'s energy / (d)'s − 1. Shares with Wilson 95 %% "
            "intervals; medians and p95 by nearest rank. Data: [policies.csv](%s), the "
            "paired episodes: [policies_paired.csv](%s).\n"
            % (m["episodes"], m["episodes"], m["seed"], fnum(m["gusts"]["gust_std_mps"]),
               fnum(m["gusts"]["gust_time_s"]), fnum(m["battery_factor"]), pct(m["eps"], 0),
               ", ".join("%d (%s)" % (k, key) for key, k in m["clairvoyant_k"].items()),
               self.link("policies.csv"), self.link("policies_paired.csv")))

    @staticmethod
    def _plans_text(key, m):
        nominal = m["nominal"][key]
        text = ["Nominal plan: %s, %s kJ, %s laps; battery %s kJ." % (
            nominal["status"], kj(nominal["energy_J"]), nominal["laps"],
            kj(m["battery_factor"] * nominal["energy_J"]))]
        for cell in m["cells"].values():
            if cell["scenario"] != key:
                continue
            b = cell["bounded_plan"]
            text.append("σ = %s: risk-bounded plan %s%s, %s kJ (its reported P(any) %s)." % (
                fnum(cell["std_mps"]), b["status"],
                " (no plan met ε: its best plan is flown)" if b["status"] == "failed" else "",
                kj(b["energy_J"]), pct(b["reported_p_any"], 1)))
        return " ".join(text) + "\n"

    @staticmethod
    def _table(rows):
        table = []
        for r in rows:
            if r["policy"] == "clairvoyant":
                table.append([fnum(r["std_mps"]), r["label"], "", "", "", "",
                              kj(r["energy_mean_J"]) + " / –", kj(r["energy_median_J"]),
                              "%d planned" % r["episodes"]])
                continue
            gap = MISSING
            if r.get("paired_median_ratio") is not None:
                gap = "%s (%d pairs: %s vs %s kJ)" % (
                    pct(r["paired_median_ratio"] - 1, 1), r["paired"],
                    kj(r["paired_online_median_J"]), kj(r["paired_clairvoyant_median_J"]))
            table.append([fnum(r["std_mps"]), r["label"], fnum(r["episodes"]),
                          _share_text(r["data_in"], (r["data_in_lo"], r["data_in_hi"])),
                          _share_text(r["envelope"], (r["envelope_lo"], r["envelope_hi"])),
                          _share_text(r["battery"], (r["battery_lo"], r["battery_hi"])),
                          "%s / %s" % (kj(r["energy_mean_J"]), kj(r["energy_p95_J"])),
                          kj(r["energy_median_J"]), gap])
        return md_table(["σ (m/s)", "policy", "episodes", "all data in", "envelope breach",
                         "battery breach", "energy mean / p95 (kJ)", "median (kJ)",
                         "gap to (d), paired"], table)

    def _verdict_table(self, m, rows):
        table = []
        for key, name in SCENARIOS:
            cells = [c for c in m["cells"].values() if c["scenario"] == key]
            per_goal = [[] for _ in GOALS]
            for cell in cells:
                of = {r["policy"]: r for r in rows
                      if r["scenario"] == key and r["std_mps"] == cell["std_mps"]}
                for i, v in enumerate(online_verdicts(of["online"], of["nominal"],
                                                      of["bounded"])):
                    per_goal[i].append((cell, of, v))
            planned_J = m["nominal"][key]["energy_J"]
            for i, goal in enumerate(GOALS):
                measured = ", ".join("σ %s: %s" % (fnum(c["std_mps"]), self._measured(i, v[0]))
                                     for c, _, v in per_goal[i])
                met = verdicts.every_cell(v[1] for _, _, v in per_goal[i])
                why = "; ".join("σ %s: %s" % (fnum(c["std_mps"]), _why(i, c, of, planned_J))
                                for c, of, v in per_goal[i] if v[1] is False)
                table.append([name.split(",")[0], goal, measured, verdicts.goal_verdict(met),
                              why])
        return ("The issue's goals for (c), in every cell:\n\n"
                + md_table(["scenario", "goal", "measured", "verdict",
                            "why, from the numbers"], table))

    @staticmethod
    def _measured(goal, value):
        if goal == 3:
            return kj(value) + " kJ" if value is not None else MISSING
        return pct(value, 1)

    def _figures(self, rows):
        energy, shares = [], []
        for key, name in SCENARIOS:
            mine = [r for r in rows if r["scenario"] == key]
            chart = svgplot.Chart(name, "std_mps (m/s)", "median energy (kJ)")
            for i, label in enumerate([f[1] for f in FLOWN] + [CLAIRVOYANT_LABEL]):
                points = [r for r in mine if r["label"] == label]
                chart.series(label, [r["std_mps"] for r in points],
                             [None if r["energy_median_J"] is None else r["energy_median_J"] / 1e3
                              for r in points], color=i, marker="osd^"[i],
                             dash=label == CLAIRVOYANT_LABEL)
            energy.append(chart)
            for field, title in (("data_in", "all data in"), ("envelope", "envelope breach"),
                                 ("battery", "battery breach")):
                chart = svgplot.Chart("%s: %s" % (name.split(",")[0], title), "std_mps (m/s)",
                                      "share of episodes", ylim=(0, 1), width=560)
                for i, (_, label, _, _) in enumerate(FLOWN):
                    points = [r for r in mine if r["label"] == label]
                    chart.series(label, [r["std_mps"] for r in points],
                                 [r[field] for r in points], color=i, marker="osd"[i])
                shares.append(chart)
        svgplot.write_svg(self.data_path("fig_policies_energy.svg"), energy, cols=2,
                          title="Median energy per policy against the forecast error")
        svgplot.write_svg(self.data_path("fig_policies_shares.svg"), shares, cols=3,
                          title="Shares of episodes per policy (the table has their intervals)")


def _why(goal, cell, of, nominal_planned_J):
    """What the numbers say about a goal (c) missed in a cell: its breaches by kind and by lap
    (the laps by the nominal plan's period), what (a)'s flights cost over its plan (a
    clairvoyant plan flown would pay it too), or what the others' medians were."""
    online = cell.get("online") or {}
    breaches = online.get("breaches") or {}
    kinds = ", ".join("%s in %d" % kv for kv in breaches.get("kinds", {}).items())
    laps = sorted(breaches.get("laps", {}).items(), key=lambda kv: -kv[1])[:3]
    where = ", ".join("%s in %d" % ("the entry" if lap == "0" else "lap " + lap, n)
                      for lap, n in laps)
    if goal == 0:
        short = sum(1 for r in online.get("rows", []) if not r["data_in"])
        return "%d episodes short of data%s" % (short, "; breaches: " + kinds if kinds else "")
    if goal == 1:
        return "breaches: %s episodes; most at %s" % (kinds or "none", where or MISSING)
    if goal == 2:
        return ("(c)'s paired median %s kJ against (d)'s %s kJ (flown in gusts); "
                "(a)'s plan flown costs %s more than planned (median)" % (
                    kj(of["online"].get("paired_online_median_J")),
                    kj(of["online"].get("paired_clairvoyant_median_J")),
                    pct(verdicts.premium(of["nominal"].get("energy_median_J"),
                                         nominal_planned_J), 1)))
    return "(a) %s kJ with all data in %s; (b) %s kJ with %s" % (
        kj(of["nominal"].get("energy_median_J")), pct(of["nominal"].get("data_in"), 1),
        kj(of["bounded"].get("energy_median_J")), pct(of["bounded"].get("data_in"), 1))
