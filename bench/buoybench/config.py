"""What `make bench` runs. Sizes chosen so that the whole run fits in 20 minutes on 2 cores."""

WINDS = {  # chain-like flight: along the line (+x) is a tailwind
    "calm": [0.0, 0.0],
    "tailwind": [5.0, 0.0],
    "headwind": [-5.0, 0.0],
}
QVE_Q_MBIT = [100, 200, 400, 600, 1000, 1400, 1800, 2200, 2600, 3000]
# sca is slow (tens of seconds per point from 600 Mbit): a subset of Q and a wall-clock cap.
QVE_SCA_Q_MBIT = {"calm": [100, 200, 600, 1000, 1400, 2200],
                  "tailwind": [100, 200, 600, 1000],
                  "headwind": [100, 200, 600, 1000]}
SCA_TIME_LIMIT_S = 40.0
CURVE_Q_MBIT = [1400, 2200]

MVE_M = [6, 8, 10, 12, 15, 20, 25, 30]
MVE_Q_BITS = 6e9
MVE_WINDS = {"calm": None, "wind10": {"speed": 10, "from_deg": 180}}
MVE_SCA_M = [6, 15, 30]  # sca cross-check of the cyclical refinement
LAP_FIG_M = 15  # Figs. Circular / 8-shape: Q0 = 400 Mbit, the paper's wind example
MULTISTART_M = 15

SCALING_FLIGHT_N = [100, 200, 400, 800, 1600, 3200, 6400, 8000]  # slot = 80 s / N >= 0.01 s, the least slot_s
SCALING_FLIGHT_SCA_N = [100, 200, 400, 800]
# Measured seconds per nlp solve (for scheduling the longest first, and for the repeat rule).
NLP_FLIGHT_EST_S = {100: 0.5, 200: 1, 400: 3, 800: 7, 1600: 14, 3200: 30, 6400: 40, 8000: 120}
SCALING_DATA_N = [100, 200, 400, 800]  # T = N x 0.5 s, Q = 6 Mbit/s x T
SCALING_DATA_SCA_N = [100, 200, 400]
SCALING_LAP_Q0_MBIT = [100, 200, 400, 800, 1600, 3200]
SCALING_LAP_SCA_Q0_MBIT = [100, 200, 400, 800]
SCALING_SCA_TIME_LIMIT_S = 60.0
TIMING_REPEATS = 3
# Issue 21, item 2 (sections/transits.py): fixed-duration transits of the chain-like flight,
# calm, slot 0.5 s (N = 2 T), data in proportion to the duration as in the issue's cases
# (4.5 Gbit in 1500 s, 2.4 Gbit in 800 s).
LONG_TRANSIT_T_S = [100, 200, 400, 800, 1600]
LONG_TRANSIT_BITS_PER_S = 3e6
REPEAT_IF_FASTER_THAN_S = 20.0  # slower runs are timed once (stated on the page)

PAPER = {  # the paper's own figures (Zhang, Lyu & Fu), quoted, never computed
    "multi_calm_kJ": 11.17,
    "multi_headwind_kJ": 10.44,
    "best_circle_kbit_per_J": 68.5,  # docs/model.md, "Reference figures" (from Zeng & Zhang)
    "complexity_exponent": 3.5,
}

# Issue 15's goals (sections/goals.py). The "before" column: the figures recorded on
# 2026-12-14 (the issue's text and docs/results.md of that day, commit 01e6fcf), quoted, never
# computed: there is no binary of that day to run again.
ISSUE15_RECORDED_DATE = "2026-12-14"
# Per QVE case (wind, Q in Mbit): (sca / nlp wall time, sca / nlp energy - 1), from that day's
# docs/results/runs.json (sca: 4 duration evaluations, 40 s time limit).
ISSUE15_RECORDED_SCA = {
    ("calm", 100): (5.6, 0.0012), ("calm", 200): (6.2, 0.0012), ("calm", 600): (85.6, 0.0168),
    ("calm", 1000): (30.6, 0.0483), ("calm", 1400): (31.2, 0.0490),
    ("calm", 2200): (11.4, 0.0129), ("tailwind", 100): (7.3, 0.0013),
    ("tailwind", 200): (25.6, 0.0573), ("tailwind", 600): (47.8, 0.0952),
    ("tailwind", 1000): (34.5, 0.0051), ("headwind", 100): (3.7, 0.0010),
    ("headwind", 200): (4.2, 0.0010), ("headwind", 600): (37.2, 0.0176),
    ("headwind", 1000): (46.6, 0.0261)}
ISSUE15_RECORDED = {
    "refused_T1000": "infeasible (\"no constant airspeed in [3, 100] m/s flies this line in the "
                     "given duration\")",
    "loiter": "infeasible (the same straight-line message)",
    "data_volume": "infeasible (the straight-line message, no bound)",
    "reach": "infeasible (the straight-line message, no bound)",
    "sca": "600 Mbit calm: nlp 0.4–0.9 s, sca 38–60 s",
    "calm_auto_time": "5.5–7.6 s",
    "calm_auto_energy": "87.6 kJ (M = 18 circle)",
    "wind_auto_time": "5.2 s (one run)",
    "wind_auto_energy": "85.4 kJ (M = 6) against 84.9 kJ (8-shape, M = 15)",
    "multistart_calm": "circle 89.82, 8-shape 96.81, loops 109.38 kJ (22 % apart); auto "
                       "89.82 kJ",
    "multistart_wind10": "circle 86.33, 8-shape 84.90, loops 129.64 kJ (53 % apart; sca: 65 %); "
                         "auto 84.90 kJ",
    "flight_1400M": "1.4–1.7 s (71 iterations)",
    "flight_6G_time": "13.5 s",
    "flight_6G_energy": "90.00 kJ against the cyclical 87.57 kJ plus the legs",
    "data_family": "297 iterations (1.9 s) at N = 100, 39 at N = 200",
}

# Issue 21, item 2: the family as it ran at commit 45f184e (2026-12-23, this machine, one run
# each, default 60 s time limit), quoted, never computed. Per T in s: (status, CPU s, wall s,
# Ipopt iterations, longest Ipopt iteration in s; for a time-limited run, the one the limit
# ended, which its records leave out).
ISSUE21_RECORDED_COMMIT = "45f184e"
ISSUE21_RECORDED = {100: ("optimal", 0.78, 1.49, 66, 0.051),
                    200: ("optimal", 1.06, 1.70, 82, 0.235),
                    400: ("optimal", 2.23, 3.69, 170, 0.115),
                    800: ("time_limit", 33.4, 62.1, 19, 16.4),
                    1600: ("time_limit", 87.5, 136.9, 24, 130.0)}

# Issue 24 (sections/risk.py): the risk of plans flown in a wind known only roughly.
RISK_FRESH_DRAWS = (10000, 1000003)  # (samples, seed): the page's measurement, a seed no
                                  # planning uses (solver default 1, the naive search's 7)
RISK_IN_SAMPLE_DRAWS = (1000, 7)  # the naive search judges its candidates on these,
RISK_SCREEN_DRAWS = 200           # after these first: a candidate clearly beyond eps stops there
RISK_STD_SWEEP_MPS = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
RISK_STD_SWEEP_DRAWS = 1000
RISK_BREACH_DRAWS = 40            # single flights of each nominal plan, to name its breaches
# The naive baseline: data scale s bisected in NAIVE_SCALE_RANGE for every airspeed margin m
# (m/s above max(|wind|, v_stall)) and a_max scale c; bounded by solves and wall time.
NAIVE_MARGINS_MPS = [0.0, 2.0]
NAIVE_AMAX_SCALES = [1.0, 0.8, 0.6, 0.4]
NAIVE_SCALE_RANGE = (1.0, 1.5)
NAIVE_BISECTION_STEPS = 3
NAIVE_MAX_SOLVES = 18             # per scenario
NAIVE_MAX_WALL_S = 100.0          # per scenario, from its first candidate

# Issue 25 (sections/replan.py): the replan's latency through HTTP, one caller.
REPLAN_CALLS = 200
REPLAN_SEED = 25
REPLAN_WIND_STD_MPS = 2.0         # the measured wind around the planned one, per axis
                                  # (issue 24's std_mps)

# Issue 25 (sections/policies.py): four policies in closed loop, every cell (scenario,
# std_mps) flown in the same seeded episodes by every policy.
POLICIES_STD_MPS = [1.0, 2.0, 3.0]
POLICIES_EPISODES = 500
POLICIES_SEED = 2025              # one seed for every policy and cell
POLICIES_BATTERY_FACTOR = 1.3     # params.battery_J = this x the nominal plan's energy
POLICIES_CLAIRVOYANT_K = {"eight": 40, "cluster": 20}  # clairvoyant solves per cell (the
                                  # first K episodes), as the section's ~15 min allow

# Issue 26 (sections/fleets.py): every examples/fleet_*.json as a job of the service, and:
FLEET_NO_SINGLE_BATTERY = "fleet_twelve_buoys_three_aircraft"  # also drawn, and the scale job
FLEET_WIND = ("fleet_twelve_buoys_three_aircraft", "fleet_twelve_buoys_wind10")  # calm, wind
FLEET_SINGLE_TOUR = "tour_four_clusters_round_trip"  # the same 12 buoys, one aircraft
FLEET_LARGE = "fleet_40_buoys_5_aircraft"  # bench/scenarios/: the 120 s goal, 2 workers
FLEET_SCALE_REPEATS = 2  # the Redis job with 1 and 2 worker processes, in turn; the fastest
                         # of each: a shared machine's other work only slows a run down
