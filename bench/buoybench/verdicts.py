"""The page's verdicts: each claim of the paper (or of docs/model.md), the tolerance it is
read with, and the function that decides it from the numbers it compares. Pure functions of
numbers, tested in bench/tests/test_verdicts.py; the sections only print what they return."""

# ---- the evaluator's re-check -------------------------------------------------------------

# `buoyplan check` recomputes the plan's energy from its trajectory: the same number, up to
# the rounding of a JSON round trip.
CHECK_ENERGY_REL_TOL = 1e-6


def energies_agree(checked_J, reported_J, rel_tol=CHECK_ENERGY_REL_TOL):
    if checked_J is None or reported_J is None:
        return False
    return abs(checked_J - reported_J) <= rel_tol * max(1.0, abs(reported_J))


# ---- Fig. QVE: the straight benchmark line in wind ----------------------------------------

# Paper: the tailwind line is the cheapest for small Q, the dearest from about 400 Mbit, and
# infeasible past about 1 Gbit. Read at one Q on each side of the crossover, and "about 1 Gbit"
# as within 25 % of it.
QVE_SMALL_Q_MBIT = 200
QVE_LARGE_Q_MBIT = 600
QVE_TAILWIND_CAPACITY_BITS = 1e9
QVE_TAILWIND_CAPACITY_REL_TOL = 0.25


def cheapest_and_dearest(energy_by_wind):
    """(cheapest wind, dearest wind) of {wind: energy}; ties keep the dict's order."""
    order = sorted(energy_by_wind, key=lambda w: energy_by_wind[w])
    return order[0], order[-1]


def benchmark_wind_order_agrees(small_q_J, large_q_J, capacity_bits):
    """The paper's three claims on the benchmark line: {wind: energy} at the small and the
    large Q, {wind: the most data its slowest allowed line collects}."""
    if not all(small_q_J.values()) or not all(large_q_J.values()):
        return False
    cheapest_small, _ = cheapest_and_dearest(small_q_J)
    cheapest_large, dearest_large = cheapest_and_dearest(large_q_J)
    tail = capacity_bits.get("tailwind")
    others = [capacity_bits.get("calm"), capacity_bits.get("headwind")]
    if not tail or not all(others):
        return False
    near_1_gbit = (abs(tail / QVE_TAILWIND_CAPACITY_BITS - 1) <= QVE_TAILWIND_CAPACITY_REL_TOL)
    return (cheapest_small == "tailwind" and cheapest_large == "headwind"
            and dearest_large == "tailwind" and tail < min(others) and near_1_gbit)


# An optimised plan saving less than this against the benchmark line is the line itself.
SAME_AS_BENCHMARK_SAVING = 1e-3


def same_as_benchmark(saving):
    return saving < SAME_AS_BENCHMARK_SAVING


# ---- Fig. CurveTrajectory -----------------------------------------------------------------

def turning_grows(revolutions_small_q, revolutions_large_q):
    """Paper: the trajectory grows more complex with Q (its heading turns more)."""
    if revolutions_small_q is None or revolutions_large_q is None:
        return False
    return revolutions_large_q > revolutions_small_q


# ---- Fig. MVE: laps M for 6 Gbit ----------------------------------------------------------

# Paper: the calm-air optimum is a circle at M = 20; "near" is read as within 5 laps.
MVE_CALM_BEST_M = 20
MVE_CALM_BEST_M_TOL = 5
# Paper: in wind the 8-shape is best, at Q0 = 400 Mbit per lap; "near" is within 100 Mbit.
MVE_WIND_BEST_Q0_MBIT = 400
MVE_WIND_BEST_Q0_TOL_MBIT = 100
# Paper: in calm air the circle beats the 8-shape from M = 15 on.
MVE_CIRCLE_FROM_M = 15


def calm_optimum_agrees(best_pattern, best_laps):
    return (best_pattern == "circle"
            and abs(best_laps - MVE_CALM_BEST_M) <= MVE_CALM_BEST_M_TOL)


def circle_beats_eight_from(laps, circle_J, eight_J, from_laps=MVE_CIRCLE_FROM_M):
    """Paper: the circle is cheaper at every M >= from_laps, the 8-shape at some M below.
    `circle_J`, `eight_J`: {M: energy} of the plans that passed."""
    both = [m for m in laps if m in circle_J and m in eight_J]
    circle_better = [m for m in both if circle_J[m] < eight_J[m]]
    eight_better = [m for m in both if eight_J[m] < circle_J[m]]
    return (all(m in circle_better for m in laps if m >= from_laps)
            and bool(eight_better) and max(eight_better) < from_laps)


def wind_beats_calm(best_wind_J, best_calm_J):
    return best_wind_J < best_calm_J


def wind_optimum_agrees(best_pattern, q0_mbit):
    return (best_pattern == "eight"
            and abs(q0_mbit - MVE_WIND_BEST_Q0_MBIT) <= MVE_WIND_BEST_Q0_TOL_MBIT)


# ---- Figs. Circular / 8-shape -------------------------------------------------------------

# Paper: the refined 8-shape lies across the wind (about 90°, read as within 20°) and turns
# into the wind at both ends of its long axis.
ACROSS_WIND_DEG = 90
ACROSS_WIND_TOL_DEG = 20
# Below this angle to the wind a lap lies along it.
ALONG_WIND_BELOW_DEG = 45


def eight_across_wind(axis_vs_wind_deg, cos_airspeed_wind_at_ends):
    """`cos_airspeed_wind_at_ends` < 0: the UAV flies into the wind at that end."""
    return (axis_vs_wind_deg >= ACROSS_WIND_DEG - ACROSS_WIND_TOL_DEG
            and all(c < 0 for c in cos_airspeed_wind_at_ends))


def lies_along_wind(axis_vs_wind_deg):
    return round(axis_vs_wind_deg) % 180 < ALONG_WIND_BELOW_DEG


# ---- Fig. Multi: three buoys, calm against a headwind -------------------------------------

# Paper: the headwind plan is cheaper (11.17 -> 10.44 kJ, 6.5 % less). Its buoys sat
# elsewhere, so the size is read loosely: within 2 percentage points of the paper's saving.
MULTI_SAVING_TOL = 0.02


def saving(base_J, other_J):
    """How much cheaper `other` is than `base`, as a fraction of `base`."""
    return 1 - other_J / base_J


def headwind_saving_verdict(calm_J, headwind_J, paper_calm_J, paper_headwind_J):
    ours, papers = saving(calm_J, headwind_J), saving(paper_calm_J, paper_headwind_J)
    if (ours > 0) != (papers > 0):
        return "Differs."
    if abs(ours - papers) <= MULTI_SAVING_TOL:
        return "Agrees."
    return "Agrees in direction, differs in size."


# ---- Fig. MB: five buoys ------------------------------------------------------------------

# Paper: with more data per lap the lap gets closer to each buoy; "closer" is read as the
# TDMA-weighted distance to the buoy served shrinking by more than 5 %.
MB_CLOSER_BY = 0.05


def lap_gets_closer(served_m_small_q, served_m_large_q):
    return served_m_large_q < (1 - MB_CLOSER_BY) * served_m_small_q


def line_lap_flatter(line_aspect, spread_aspect):
    """Paper: buoys in a line flatten the lap (a larger length/width than for spread buoys)."""
    return bool(line_aspect and spread_aspect and line_aspect > spread_aspect)


# ---- computational cost -------------------------------------------------------------------

# Paper: one SCA subproblem costs O(N^3.5), and a cyclical plan of M laps 1/M^3.5 of the one
# flight. A measured power of N within 0.5 of 3.5 agrees.
COMPLEXITY_EXPONENT_TOL = 0.5


def complexity_verdict(measured_exponents, paper_exponent):
    """The paper's bound against the measured exponents of time per subproblem."""
    if not measured_exponents:
        return "Not measured."
    if max(measured_exponents) < paper_exponent - COMPLEXITY_EXPONENT_TOL:
        return "Differs, favourably."
    if min(measured_exponents) > paper_exponent + COMPLEXITY_EXPONENT_TOL:
        return "Differs, unfavourably."
    if all(abs(x - paper_exponent) <= COMPLEXITY_EXPONENT_TOL for x in measured_exponents):
        return "Agrees."
    return "Differs."


def speedup_verdict(implied_exponent, paper_exponent):
    """time(one flight) / time(one lap) = M^implied_exponent, against the paper's M^3.5."""
    if abs(implied_exponent - paper_exponent) <= COMPLEXITY_EXPONENT_TOL:
        return "Agrees."
    return "Differs."


# ---- solution quality ---------------------------------------------------------------------

# The best circle of docs/model.md (68.5 kbit/J) is the reference: within 2 % agrees; above
# it would mean a bug; below it states how far.
BITS_PER_JOULE_TOL = 0.02


def bits_per_joule_verdict(best_kbit_per_J, reference_kbit_per_J):
    rel = best_kbit_per_J / reference_kbit_per_J - 1
    if abs(rel) < BITS_PER_JOULE_TOL:
        return "Agrees."
    if rel > 0:
        return "Differs."
    return "Agrees within %.0f %%." % (100 * -rel)


# Two starts reach different optima when their refined energies differ by more than 1 %;
# `auto` matches the best start when within 0.1 % of it.
START_MATTERS_SPREAD = 0.01
AUTO_MATCHES_REL_TOL = 1e-3


def relative_spread(energies):
    return max(energies) / min(energies) - 1


def start_matters(spreads):
    """Does the initial pattern change the refined optimum? `spreads`: best to worst start,
    per wind and method."""
    return any(s > START_MATTERS_SPREAD for s in spreads)


def auto_matches_best(auto_J, best_start_J):
    return auto_J <= best_start_J * (1 + AUTO_MATCHES_REL_TOL)


# ---- issue 15's goals (sections/goals.py) -------------------------------------------------

# Item 1: a feasible mission gets a plan that passes the evaluator; `infeasible` comes only with
# the bound that proves it.
def outcome_goal_met(status, passed, bound, expected_bound):
    """`expected_bound` None: the goal is a plan that passed `buoyplan check`; otherwise the
    status `infeasible` proven by that bound (`data_volume` or `reach`)."""
    if expected_bound is None:
        return bool(passed)
    return status == "infeasible" and bound == expected_bound


# Item 2: sca within 5x nlp's time, at an energy at most 1 % above nlp's (one-sided: a
# cheaper sca plan meets the goal). A run stopped by its time limit did not finish: its time is
# a cap (set in wall-clock seconds, so the load decides it), not a cost, and meets no goal.
SCA_TIME_RATIO_GOAL = 5.0
SCA_ENERGY_GAP_GOAL = 0.01


def relative_excess(value, reference):
    """How much `value` is above `reference`, as a fraction of it (negative: below)."""
    return value / reference - 1


def sca_goal_met(sca_s, nlp_s, sca_J, nlp_J, sca_capped=False):
    """None (not measured) unless both times and energies are known."""
    if sca_capped:
        return False
    if None in (sca_s, nlp_s, sca_J, nlp_J) or nlp_s <= 0:
        return None
    return (sca_s / nlp_s <= SCA_TIME_RATIO_GOAL
            and relative_excess(sca_J, nlp_J) <= SCA_ENERGY_GAP_GOAL)


# Items 3 and 4: solve times under a limit (CPU seconds of the solve process).
CALM_AUTO_GOAL_S = 2.0
WIND_AUTO_GOAL_S = 5.0
FLIGHT_1400M_GOAL_S = 0.7
FLIGHT_6G_GOAL_S = 5.0
# Item 3: the calm automatic search's energy, recorded as 87.6 kJ; "the same" is read with
# AUTO_MATCHES_REL_TOL, as is "at or below the best fixed-M lap" (auto_matches_best).
CALM_AUTO_GOAL_J = 87.6e3


def under(seconds, limit_s):
    """None (not measured) when there is no time."""
    return None if seconds is None else seconds < limit_s


def at_or_below(energy_J, reference_J):
    """auto_matches_best, None (not measured) when either energy is missing."""
    if energy_J is None or reference_J is None:
        return None
    return auto_matches_best(energy_J, reference_J)


# Item 4: the one 6 Gbit flight costs at most 1 % more than the cyclical plan plus the legs.
ONE_FLIGHT_ENERGY_GAP_GOAL = 0.01


def one_flight_energy_met(one_flight_J, cyclical_J, legs_J):
    if None in (one_flight_J, cyclical_J, legs_J):
        return None
    return relative_excess(one_flight_J, cyclical_J + legs_J) <= ONE_FLIGHT_ENERGY_GAP_GOAL


# Item 4: the data family's iterations do not jump at the smallest N (recorded: 297 at N = 100
# against 39 at N = 200); "in line" is read as at most twice those of the next N.
ITERATIONS_JUMP_FACTOR = 2.0


def iterations_in_line(iterations_small_n, iterations_next_n):
    if iterations_small_n is None or not iterations_next_n:
        return None
    return iterations_small_n <= ITERATIONS_JUMP_FACTOR * iterations_next_n


# ---- issue 21, item 2: long fixed-duration transits (sections/transits.py) ----------------

# Every run of the family ends optimal, no Ipopt iteration of any takes longer than 1 s (wall),
# and the solve's CPU time grows at most as N^1.3 over the family. The free 6 Gbit flight
# stays optimal and takes no more Ipopt iterations than it did before the change (an
# iteration count, unlike a time, does not depend on the load).
LONG_TRANSIT_ITERATION_GOAL_S = 1.0
LONG_TRANSIT_EXPONENT_GOAL = 1.3


def all_optimal(statuses):
    """None (not measured) without runs."""
    return None if not statuses else all(s == "optimal" for s in statuses)


def iterations_short(longest_s):
    """The longest iteration of every run under the goal; None if a run has no records."""
    if not longest_s or None in longest_s:
        return None
    return max(longest_s) <= LONG_TRANSIT_ITERATION_GOAL_S


def exponent_within(exponent):
    return None if exponent is None else exponent <= LONG_TRANSIT_EXPONENT_GOAL


def still_optimal_not_slower(status, iterations, recorded_iterations):
    if status is None or iterations is None:
        return None
    return status == "optimal" and iterations <= recorded_iterations


def goal_verdict(met):
    """The page's word for a goal: True, False or None (not measured)."""
    return {True: "met", False: "**not met**", None: "not measured"}[met]


# ---- Issue 24: plans that bound the risk --------------------------------------------------

# The goals for the risk-bounded plan at eps = 1 %, on fresh draws: P(any) at most eps
# and its Wilson upper 95 % bound at most 1.5 %; its mean energy below the naive baseline's
# and at most 5 % above the nominal plan's; its solve at most 10x the nominal solve's time.
# The 1000-draw risk of the 6 Gbit 8-shape within 1 s on one core.
RISK_EPS = 0.01
RISK_UPPER_BOUND_MAX = 0.015
RISK_PREMIUM_MAX = 0.05
RISK_SOLVE_TIME_FACTOR = 10.0
RISK_TIMING_DRAWS, RISK_TIMING_BUDGET_S = 1000, 1.0


def ratio(value, reference):
    """value / reference, None when either is missing or the reference is 0."""
    if value is None or not reference:
        return None
    return value / reference


def premium(energy_J, nominal_J):
    """The expected energy over the nominal plan's, minus 1."""
    r = ratio(energy_J, nominal_J)
    return None if r is None else r - 1.0


def risk_within_bound(p_any, upper95, eps=RISK_EPS, upper_max=RISK_UPPER_BOUND_MAX):
    if p_any is None or upper95 is None:
        return None
    return p_any <= eps and upper95 <= upper_max


def cheaper_than_baseline(energy_J, baseline_J):
    """None when there is no baseline to compare with (the search found none)."""
    if energy_J is None or baseline_J is None:
        return None
    return energy_J < baseline_J


def premium_within(prem, limit=RISK_PREMIUM_MAX):
    return None if prem is None else prem <= limit


def solve_time_within(time_ratio, factor=RISK_SOLVE_TIME_FACTOR):
    return None if time_ratio is None else time_ratio <= factor


def risk_timing_within(cpu_s, draws):
    """The measured CPU time, scaled to the budget's draw count, within the budget."""
    if cpu_s is None or not draws:
        return None
    return cpu_s * RISK_TIMING_DRAWS / draws <= RISK_TIMING_BUDGET_S


# ---- Issue 25: the replan's latency through HTTP --------------------------------------------

# The goals, client-side round trips of one caller: p95 at most 100 ms, p99 at most
# 250 ms. An answer passes the one evaluator when /v1/evaluate gives its energy to 1e-9
# (relative: the same computation, one JSON round trip) and its feasibility, and (a flown
# answer) what was collected + the rest's bits reach every buoy's data to 1e-4 of it (the
# evaluator's own data tolerance).
REPLAN_P95_GOAL_MS = 100.0
REPLAN_P99_GOAL_MS = 250.0
REPLAN_ENERGY_REL_TOL = 1e-9
REPLAN_DATA_REL_TOL = 1e-4


def latency_within(latency_ms, goal_ms):
    return None if latency_ms is None else latency_ms <= goal_ms


def replan_energy_agrees(evaluated_J, answered_J):
    return energies_agree(evaluated_J, answered_J, REPLAN_ENERGY_REL_TOL)


def replan_data_in(collected_before, rest_bits, data_bits):
    """Every buoy's data in: what it sent before the state + what the rest collects."""
    if not rest_bits or len(rest_bits) != len(data_bits):
        return False
    return all(before + rest >= (1 - REPLAN_DATA_REL_TOL) * data
               for before, rest, data in zip(collected_before, rest_bits, data_bits))


def all_passed(passed, calls):
    return None if not calls else passed == calls


# ---- Issue 25: the four policies in closed loop ----------------------------------------------

# The goals for the risk-bounded plan re-planned online, in every cell (scenario,
# std_mps): every buoy's data in, in at least 99 % of the episodes, and no envelope breach in
# at least 99 %; its median energy at most 3 % above the clairvoyant plan's (the median of the
# per-episode ratios on the paired episodes); its median below those of the nominal and the
# risk-bounded plans flown open loop.
POLICY_DATA_IN_GOAL = 0.99
POLICY_NO_ENVELOPE_GOAL = 0.99
POLICY_CLAIRVOYANT_GAP_MAX = 0.03


def share_at_least(share, goal):
    return None if share is None else share >= goal


def clairvoyant_gap_within(median_ratio, gap_max=POLICY_CLAIRVOYANT_GAP_MAX):
    return None if median_ratio is None else median_ratio <= 1.0 + gap_max


def below_every(value, others):
    """VALUE strictly below each of OTHERS (None when any of them is missing)."""
    if value is None or not others or any(o is None for o in others):
        return None
    return all(value < o for o in others)


def every_cell(verdicts):
    """A goal over several cells: not met if one cell misses it, not measured if one was not
    (and none missed), met if every cell meets it."""
    verdicts = list(verdicts)
    if not verdicts:
        return None
    if any(v is False for v in verdicts):
        return False
    return None if any(v is None for v in verdicts) else True


# ---- Issue 26: fleets ---------------------------------------------------------------------

# Each fleet plan: every buoy's data in (by its aircraft's re-checked plan, to the evaluator's
# own data tolerance), every aircraft within its battery by its re-checked energy, never worse
# than the baseline (the search prices the baseline, so its figure at most the baseline's).
# The 5-aircraft, 40-buoy fleet within 120 s with 2 workers; the same fleet at least 1.6x
# faster with two worker processes than with one, with the same plan (each aircraft's buoys,
# its energy to 1e-9: the same solves, one JSON round trip); the 10 m/s field assigned
# otherwise than the calm one.
FLEET_DATA_REL_TOL = 1e-4
FLEET_SAME_PLAN_REL_TOL = 1e-9
FLEET_LARGE_GOAL_S = 120.0
FLEET_SPEEDUP_GOAL = 1.6
FLEET_EXAMPLES_GOAL = 3  # examples/fleet_*.json: at least three fleets


def example_fleets_met(fleet_verdicts, least=FLEET_EXAMPLES_GOAL):
    """At least LEAST example fleets, and every one meeting its goals (every_cell)."""
    fleet_verdicts = list(fleet_verdicts)
    if len(fleet_verdicts) < least:
        return False
    return every_cell(fleet_verdicts)


def fleet_data_in(bits_by_buoy, data_by_buoy):
    """Every buoy (id -> its data) got its data from the aircraft serving it."""
    return bool(data_by_buoy) and all(
        bits_by_buoy.get(b) is not None and bits_by_buoy[b] >= (1 - FLEET_DATA_REL_TOL) * data
        for b, data in data_by_buoy.items())


def within_battery(energy_J, battery_J):
    """An aircraft's energy within its battery (None: no energy to judge)."""
    if energy_J is None or battery_J is None:
        return None
    return energy_J <= battery_J


def never_worse_than_baseline(value, baseline_value, baseline_fits):
    """The plan's objective (energy or makespan) at most the baseline's; any fitting plan
    beats a baseline that does not fit (None: nothing to compare)."""
    if value is None:
        return None
    if baseline_fits is False:
        return True
    if baseline_value is None:
        return None
    return value <= baseline_value * (1 + FLEET_SAME_PLAN_REL_TOL)


def speedup(one_worker_s, two_workers_s):
    if not one_worker_s or not two_workers_s:
        return None
    return one_worker_s / two_workers_s


def speedup_met(factor, goal=FLEET_SPEEDUP_GOAL):
    return None if factor is None else factor >= goal


def beyond_every_battery(energy_J, batteries_J):
    """One tour of the whole field needs more than any one aircraft's battery."""
    if energy_J is None or not batteries_J:
        return None
    return energy_J > max(batteries_J)


def assigns_differently(assignment_a, assignment_b):
    """Two fleet plans' assignments (aircraft -> buoys) differ (None: one is missing)."""
    if not assignment_a or not assignment_b:
        return None
    return assignment_a != assignment_b
