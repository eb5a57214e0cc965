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

SCALING_FLIGHT_N = [100, 200, 400, 800, 1600, 3200, 6400, 10000]  # slot = 80 s / N
SCALING_FLIGHT_SCA_N = [100, 200, 400, 800]
# Measured seconds per nlp solve (for scheduling the longest first, and for the repeat rule).
NLP_FLIGHT_EST_S = {100: 0.5, 200: 1, 400: 3, 800: 7, 1600: 14, 3200: 30, 6400: 40, 10000: 250}
SCALING_DATA_N = [100, 200, 400, 800]  # T = N x 0.5 s, Q = 6 Mbit/s x T
SCALING_DATA_SCA_N = [100, 200, 400]
SCALING_LAP_Q0_MBIT = [100, 200, 400, 800, 1600, 3200]
SCALING_LAP_SCA_Q0_MBIT = [100, 200, 400, 800]
SCALING_SCA_TIME_LIMIT_S = 60.0
TIMING_REPEATS = 3
REPEAT_IF_FASTER_THAN_S = 20.0  # slower runs are timed once (stated on the page)

PAPER = {  # the paper's own figures (Zhang, Lyu & Fu), quoted, never computed
    "multi_calm_kJ": 11.17,
    "multi_headwind_kJ": 10.44,
    "best_circle_kbit_per_J": 68.5,  # docs/model.md, "Reference figures" (from Zeng & Zhang)
    "complexity_exponent": 3.5,
}
