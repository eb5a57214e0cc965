"""Issue 15's goals, a row each: the figure recorded before the solver work, the figure measured
in this run, and whether the goal is met (decided by verdicts.py from the numbers). Reads the
runs of the other sections wherever they solve the same scenario; adds only the four missing."""

from .. import verdicts
from ..config import (ISSUE15_RECORDED, ISSUE15_RECORDED_DATE, ISSUE15_RECORDED_SCA,
                      MULTISTART_M, MVE_WINDS)
from ..files import write_csv
from ..scenarios import chain
from ..text import fnum, kj, md_table, pct, secs
from .base import Section

PATTERNS = ("circle", "eight")
STARTS = PATTERNS + ("loops",)  # the initial patterns of the multi-start (sections/quality.py)
CALM = [0.0, 0.0]


def _times(ratio):
    return "–" if ratio is None else "%s×" % fnum(ratio, 3)


def _pattern_name(pattern):
    return "8-shape" if pattern == "eight" else pattern


def _passed(job):
    return bool(job and job.summary and job.summary.get("passed"))


def _energy(job):
    """The energy of a plan that passed the evaluator, else None."""
    return job.summary["energy_J"] if _passed(job) else None


def _cpu(job):
    """CPU seconds (median of the repeats) of a solve whose plan passed, else None."""
    return job.summary.get("cpu_s") if _passed(job) else None


def _time_text(job):
    if not (job and job.summary):
        return "not run"
    s = job.summary
    if not s.get("passed"):
        return "no plan that passed (%s)" % s.get("status")
    runs = s.get("repeats") or 1
    median = ", median of %d" % runs if runs > 1 else ""
    if s.get("cpu_s") is None:  # a run recorded before CPU times were
        return "wall %s s%s" % (secs(s.get("wall_s")), median)
    return "%s s CPU (wall %s s%s)" % (secs(s.get("cpu_s")), secs(s.get("wall_s")), median)


def _met_under(job, limit_s):
    """A time goal: not met if the plan did not pass; not measured if there was no run."""
    if not (job and job.summary):
        return None
    return verdicts.under(_cpu(job), limit_s) if _passed(job) else False


class Issue15Goals(Section):
    title = "9. Issue 15 goals: before and after"

    def add_jobs(self):
        qve, mve, scaling, quality = (self.section(k)
                                      for k in ("qve", "mve", "scaling", "quality"))
        # Item 1: (record key, case, run, the bound that must prove it infeasible or None).
        self.outcomes = [
            ("refused_T1000", "6 Gbit in T = 1000 s (`%s`)" % scaling.refused.key,
             self.reuse(scaling.refused), None),
            ("loiter", "no data, 1200 m in T = 1200 s",
             self.add_job("goal_loiter_1200m_T1200_nlp", chain(0, CALM, duration_s=1200.0),
                          12.0), None),
            ("data_volume", "11 Gbit in T = 1000 s",
             self.add_job("goal_11G_T1000_nlp", chain(11e9, CALM, duration_s=1000.0), 0.1),
             "data_volume"),
            ("reach", "no data, 1200 m in T = 10 s",
             self.add_job("goal_1200m_T10_nlp", chain(0, CALM, duration_s=10.0), 0.1), "reach")]
        # Item 2: every QVE case that both methods solve (--quick samples them apart).
        self.sca_cases = [(wind, q, self.reuse(job), self.reuse(qve.jobs[wind, q, "nlp"]))
                          for (wind, q, method), job in qve.jobs.items()
                          if method == "sca" and (wind, q, "nlp") in qve.jobs]
        # Item 3: the two automatic searches, the fixed-M laps in wind, the starts at M = 15.
        self.calm_auto = self.reuse(scaling.cyclical_auto)
        self.wind_auto = self.reuse(quality.wind_search)
        self.wind_fixed = {(p, m): self.reuse(job)
                           for (w, p, m, method), job in mve.jobs.items()
                           if w == "wind10" and method == "nlp"}
        self.starts = {(w, p): self.reuse(mve.jobs.get((w, p, MULTISTART_M, "nlp"))
                                          or quality.jobs.get((w, p, "nlp")))
                       for w in MVE_WINDS for p in STARTS}
        self.auto_at_m = {w: self.reuse(quality.jobs.get((w, "auto", "nlp"))) for w in MVE_WINDS}
        # Item 4: one-flight speed, the legs the one 6 Gbit flight flies beyond the laps, and
        # the data family's two smallest N.
        self.flight_1400 = self.reuse(qve.jobs.get(("calm", 1400, "nlp")))
        self.one_flight = self.reuse(scaling.one_flight)
        self.legs = self.add_job("goal_legs_1200m_nlp", chain(0, CALM), 1.0)
        self.data_family = {n: self.reuse(scaling.jobs.get(("data", "nlp", n))) for n in (100, 200)}

    def report(self):
        self.show_on_page(*[job for _, _, job, _ in self.outcomes if _passed(job)],
                          self.legs if _passed(self.legs) else None)
        self.plan(self.legs, kept_as=self.legs.key)  # a term of item 4's energy goal
        rows = (self._outcome_rows() + [self._sca_row()] + self._auto_rows()
                + self._multistart_rows() + self._one_flight_rows())
        write_csv(self.data_path("goals.csv"),
                  [dict(item=r[0], goal=r[1], before=r[2], after=r[3],
                        verdict=verdicts.goal_verdict(r[4]).strip("*")) for r in rows])
        sca_rows = self._sca_case_rows()
        write_csv(self.data_path("goals_sca.csv"), [r[1] for r in sca_rows])
        out = self.heading()
        out.append(self._intro())
        out.append(md_table(["item", "goal", "before (recorded %s)" % ISSUE15_RECORDED_DATE,
                             "after (this run)", "verdict"],
                            [[r[0], r[1], r[2], r[3], verdicts.goal_verdict(r[4])]
                             for r in rows]))
        counted = [r[4] for r in rows if r[4] is not None]
        out.append("%d of %d goals met (%d not measured in this run).\n"
                   % (sum(counted), len(counted), len(rows) - len(counted)))
        out.append("Item 2 per case: the QVE section's runs (sca with its options there), both "
                   "methods solved in this run. The verdict reads the ratio of CPU times; the "
                   "ratio of the solver's wall times is shown beside it. A run stopped by its "
                   "time limit (wall clock) returned its best plan so far, but did not finish, "
                   "so it meets no goal:\n")
        out.append(md_table(["case", "before: wall time ratio, energy gap", "nlp CPU (s)",
                             "sca CPU (s)", "sca termination", "CPU time ratio sca/nlp",
                             "wall time ratio", "energy gap sca/nlp − 1", "verdict"],
                            [r[0] for r in sca_rows]))
        return "\n".join(out)

    def _intro(self):
        return ("Issue 15's goals. **Before**: the figures recorded on %s (the issue's text and "
                "docs/results.md of that day: wall times at a load average near 1–2); there is "
                "no binary of that day to run again. **After**: this run. Times are CPU seconds "
                "(user + system) of the solve process, the median of its repeats; the solver's "
                "own wall time is in brackets. The load of a shared machine (Set-up) inflates "
                "CPU times far less than wall times, but it does inflate them (two solves share "
                "a core's caches): judge the time goals on a run at a load average near 2 or "
                "below, and the iteration counts at any load. Energies are of plans that passed "
                "`buoyplan check`. \"≤\" allows %s (the rounding of a recorded figure or the "
                "noise of two refinements of one lap).\n"
                % (ISSUE15_RECORDED_DATE, pct(verdicts.AUTO_MATCHES_REL_TOL)))

    # ---- item 1 ----------------------------------------------------------------------------

    def _outcome_rows(self):
        rows = []
        for record, case, job, bound in self.outcomes:
            goal = (("%s: a plan that passes `buoyplan check`" % case) if bound is None
                    else "%s: `infeasible`, bound `%s`" % (case, bound))
            s = job.summary or {}
            proof = s.get("infeasibility") or {}
            met = (verdicts.outcome_goal_met(s.get("status"), s.get("passed"),
                                             proof.get("bound"), bound) if s else None)
            rows.append(["1", goal, ISSUE15_RECORDED[record], self._outcome_text(s), met])
        return rows

    @staticmethod
    def _outcome_text(s):
        if not s:
            return "not run"
        proof = s.get("infeasibility")
        if proof:
            return ("%s, bound `%s`: needs %s %s, limit %s %s"
                    % (s.get("status"), proof.get("bound"), fnum(proof.get("needed"), 4),
                       proof.get("unit"), fnum(proof.get("limit"), 4), proof.get("unit")))
        if s.get("passed"):
            return "%s, %s kJ, passes `check`" % (s.get("status"), kj(s.get("energy_J")))
        return "%s, no bound%s" % (s.get("status"), "" if s.get("feasible")
                                   else " (plan not feasible)")

    # ---- item 2 ----------------------------------------------------------------------------

    @staticmethod
    def _sca_measures(sca, nlp):
        """(CPU time ratio, energy gap, met) of one QVE case in this run."""
        sca_s, nlp_s, sca_J, nlp_J = _cpu(sca), _cpu(nlp), _energy(sca), _energy(nlp)
        capped = (sca.summary or {}).get("termination") == "time_limit"
        met = verdicts.sca_goal_met(sca_s, nlp_s, sca_J, nlp_J, capped)
        if sca and sca.summary and not (_passed(sca) and _passed(nlp)):
            met = False  # it ran, but one of the two plans did not pass
        ratio = sca_s / nlp_s if sca_s is not None and nlp_s else None
        gap = verdicts.relative_excess(sca_J, nlp_J) if sca_J and nlp_J else None
        return ratio, gap, met

    def _sca_case_rows(self):
        """([page cells], csv dict) per QVE case."""
        rows = []
        for wind, q, sca, nlp in self.sca_cases:
            ratio, gap, met = self._sca_measures(sca, nlp)
            before = ISSUE15_RECORDED_SCA.get((wind, q))
            walls = [(job.summary or {}).get("wall_s") if _passed(job) else None
                     for job in (sca, nlp)]
            wall_ratio = walls[0] / walls[1] if None not in walls and walls[1] else None
            cells = ["%s %d Mbit" % (wind, q),
                     "%s, %s" % (_times(before[0]), pct(before[1], 2)) if before else "–",
                     secs(_cpu(nlp)), secs(_cpu(sca)), (sca.summary or {}).get("termination"),
                     _times(ratio), _times(wall_ratio), pct(gap, 2),
                     verdicts.goal_verdict(met)]
            rows.append((cells, dict(wind=wind, Q_Mbit=q, nlp_cpu_s=_cpu(nlp),
                                     sca_cpu_s=_cpu(sca), time_ratio=ratio,
                                     wall_time_ratio=wall_ratio, energy_gap=gap,
                                     before_time_ratio=before and before[0],
                                     before_energy_gap=before and before[1],
                                     verdict=verdicts.goal_verdict(met).strip("*"))))
        return rows

    def _sca_row(self):
        measured = [self._sca_measures(sca, nlp) for _, _, sca, nlp in self.sca_cases]
        verdicts_ = [m for _, _, m in measured]
        ratios = [r for r, _, _ in measured if r is not None]
        gaps = [g for _, g, _ in measured if g is not None]
        before = [verdicts.sca_goal_met(r, 1.0, 1.0 + g, 1.0)
                  for r, g in ISSUE15_RECORDED_SCA.values()]
        goal = ("sca within %g× nlp's time, energy at most %s above nlp's, on every QVE case"
                % (verdicts.SCA_TIME_RATIO_GOAL, pct(verdicts.SCA_ENERGY_GAP_GOAL, 0)))
        after = "%d of %d cases met" % (sum(1 for m in verdicts_ if m), len(measured))
        if ratios and gaps:
            after += "; CPU time ratio %s–%s×, energy gap %s … %s" % (
                fnum(min(ratios), 3), fnum(max(ratios), 3), pct(min(gaps), 2), pct(max(gaps), 2))
        met = (all(verdicts_) if verdicts_ and None not in verdicts_ else None)
        return ["2", goal, "%s; %d of %d QVE cases met both goals (wall times)"
                % (ISSUE15_RECORDED["sca"], sum(before), len(before)), after, met]

    # ---- item 3 ----------------------------------------------------------------------------

    def _auto_rows(self):
        calm, wind = self.calm_auto, self.wind_auto
        best = self._best_fixed_wind()
        best_text = ("%s kJ (%s, M = %d)" % (kj(best[0]), _pattern_name(best[1]), best[2])
                     if best else "none passed")
        return [
            ["3", "calm auto (`cyclical_6G_calm_auto`) under %g s"
             % verdicts.CALM_AUTO_GOAL_S, ISSUE15_RECORDED["calm_auto_time"], _time_text(calm),
             _met_under(calm, verdicts.CALM_AUTO_GOAL_S)],
            ["3", "calm auto at %s kJ" % kj(verdicts.CALM_AUTO_GOAL_J, 1),
             ISSUE15_RECORDED["calm_auto_energy"], self._auto_text(calm),
             verdicts.at_or_below(_energy(calm), verdicts.CALM_AUTO_GOAL_J)],
            ["3", "wind auto (`cyclical_6G_wind10_auto`) under %g s"
             % verdicts.WIND_AUTO_GOAL_S, ISSUE15_RECORDED["wind_auto_time"], _time_text(wind),
             _met_under(wind, verdicts.WIND_AUTO_GOAL_S)],
            ["3", "wind auto ≤ the best fixed-M refined lap of this run (Fig. MVE, %d runs)"
             % len(self.wind_fixed), ISSUE15_RECORDED["wind_auto_energy"],
             "%s against %s" % (self._auto_text(wind), best_text),
             verdicts.at_or_below(_energy(wind), best and best[0])]]

    @staticmethod
    def _auto_text(job):
        if not _passed(job):
            return "no plan that passed"
        s = job.summary
        return "%s kJ (M = %s %s)" % (kj(s["energy_J"]), s.get("laps"),
                                      _pattern_name(s.get("pattern")))

    def _best_fixed_wind(self):
        """(energy, pattern, M) of the cheapest fixed-M nlp lap in wind that passed, or None."""
        found = [(_energy(job), p, m) for (p, m), job in self.wind_fixed.items() if _passed(job)]
        return min(found) if found else None

    def _multistart_rows(self):
        rows = []
        for wind in MVE_WINDS:
            starts = {p: _energy(self.starts[wind, p]) for p in STARTS}
            passed = [e for e in starts.values() if e is not None]
            auto = self.auto_at_m.get(wind)
            text = ", ".join("%s %s kJ" % (_pattern_name(p), kj(e)) if e else
                             "%s: no plan" % _pattern_name(p) for p, e in starts.items())
            if len(passed) > 1:
                text += " (%s apart)" % pct(verdicts.relative_spread(passed), 0)
            text += "; auto %s" % self._auto_text(auto)
            rows.append(["3", "multi-start, %s, M = %d: auto ≤ the best refined start "
                         "(%s)" % (wind, MULTISTART_M, ", ".join(map(_pattern_name, STARTS))),
                         ISSUE15_RECORDED["multistart_" + wind], text,
                         verdicts.at_or_below(_energy(auto), min(passed) if passed else None)])
        return rows

    # ---- item 4 ----------------------------------------------------------------------------

    def _one_flight_rows(self):
        one, cyc, legs = _energy(self.one_flight), _energy(self.calm_auto), _energy(self.legs)
        reference = (cyc + legs) if cyc and legs else None
        energy_text = "%s kJ against %s + %s = %s kJ (%s)" % (
            kj(one), kj(cyc), kj(legs), kj(reference),
            pct(verdicts.relative_excess(one, reference), 2) if one and reference else "–")
        small, large = self.data_family[100], self.data_family[200]
        iterations = {n: (job.summary or {}).get("iterations") if _passed(job) else None
                      for n, job in self.data_family.items()}
        return [
            ["4", "nlp, 1.4 Gbit chain flight (%s slots) under %g s"
             % ((self.flight_1400.summary or {}).get("N") if self.flight_1400 else "–",
                verdicts.FLIGHT_1400M_GOAL_S),
             ISSUE15_RECORDED["flight_1400M"], self._with_iterations(self.flight_1400),
             _met_under(self.flight_1400, verdicts.FLIGHT_1400M_GOAL_S)],
            ["4", "one 6 Gbit flight (`%s`) under %g s" % (self.one_flight.key,
                                                          verdicts.FLIGHT_6G_GOAL_S),
             ISSUE15_RECORDED["flight_6G_time"], self._with_iterations(self.one_flight),
             _met_under(self.one_flight, verdicts.FLIGHT_6G_GOAL_S)],
            ["4", "its energy at most %s above the cyclical plan (`%s`) plus the legs (`%s`: "
             "the 1.2 km from start to end, no data, free time)"
             % (pct(verdicts.ONE_FLIGHT_ENERGY_GAP_GOAL, 0), self.calm_auto.key, self.legs.key),
             ISSUE15_RECORDED["flight_6G_energy"], energy_text,
             verdicts.one_flight_energy_met(one, cyc, legs)],
            ["4", "data family: Ipopt iterations at N = 100 at most %g× those at N = 200"
             % verdicts.ITERATIONS_JUMP_FACTOR, ISSUE15_RECORDED["data_family"],
             "N = 100: %s iterations, %s; N = 200: %s iterations"
             % (iterations[100], _time_text(small), iterations[200]),
             verdicts.iterations_in_line(iterations[100], iterations[200])
             if small and large else None]]

    @staticmethod
    def _with_iterations(job):
        text = _time_text(job)
        if _passed(job) and job.summary.get("iterations") is not None:
            text += ", %d iterations" % job.summary["iterations"]
        return text
