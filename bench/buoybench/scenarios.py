"""The scenarios the bench solves, each derived from a file in examples/, and the expected
solve time of each kind (for scheduling the longest first)."""

import json
from pathlib import Path

from .config import SCA_TIME_LIMIT_S
from .files import load_json

ROOT = Path(__file__).resolve().parent.parent.parent
EXAMPLES = ROOT / "examples"


def chain(q_bits, wind, method="nlp", solver=None, **mission):
    """The chain-like flight (-600, 0) -> (600, 0) with one buoy of `q_bits` at the origin."""
    s = load_json(EXAMPLES / "chain_calm_600M.json")
    s["buoys"][0]["data_bits"] = float(q_bits)
    if any(wind):
        s["wind"] = {"velocity": list(wind)}
    s["mission"].update(mission)
    s["solver"] = {"method": method, **(solver or {})}
    return s


def cyclical(q_bits, wind=None, laps=None, pattern=None, method="nlp", solver=None):
    """Laps around one buoy holding `q_bits`; laps and pattern searched unless given."""
    s = load_json(EXAMPLES / "cyclical_6G_calm_M20_circle.json")
    s["buoys"][0]["data_bits"] = float(q_bits)
    if wind:
        s["wind"] = dict(wind)
    s["mission"] = {"type": "cyclical"}
    if laps:
        s["mission"]["laps"] = laps
    if pattern:
        s["mission"]["pattern"] = pattern
    if method != "nlp" or solver:
        s["solver"] = {"method": method, **(solver or {})}
    return s


def example(name, method="nlp", solver=None):
    """An example file as it is, with only its solver changed."""
    s = load_json(EXAMPLES / (name + ".json"))
    if method != "nlp" or solver:
        s["solver"] = {**s.get("solver", {}), "method": method, **(solver or {})}
    return s


def sca_opts(limit=SCA_TIME_LIMIT_S):
    return {"time_limit_s": limit}


def chain_estimate_s(q_mbit, method):
    if method == "nlp":
        return 0.3 + q_mbit / 500.0
    return min(SCA_TIME_LIMIT_S + 2, 1.0 + q_mbit / 25.0)


def cyclical_estimate_s(laps, wind, method="nlp"):
    base = 1.0 if wind is None else 2.0
    if method == "sca":
        base *= 6
    return base * (1.0 + 20.0 / laps)


# ---- issue 24: wind known only roughly ----------------------------------------------------

ISSUE24_GUSTS = {"gust_std_mps": 1.0, "gust_time_s": 5.0}


def risk_eight():
    """The M = 15 8-shape, 10 m/s from the south known to 2 m/s, 1 m/s gusts (5 s)."""
    return load_json(EXAMPLES / "cyclical_6G_wind10_M15_eight_risk.json")


def risk_cluster():
    """Three of the five spread buoys, their positions scaled by 0.75 (at most 293 m apart),
    500 Mbit each in 5 laps, 5 m/s from the south known to 2 m/s, gusts as the 8-shape's."""
    s = load_json(EXAMPLES / "five_buoys_spread_Q0_100M.json")
    s["buoys"] = s["buoys"][:3]
    for buoy in s["buoys"]:
        buoy["position"] = [0.75 * x for x in buoy["position"]]
    s["wind"] = {"speed": 5, "from_deg": 180,
                 "uncertainty": {"std_mps": 2.0, **ISSUE24_GUSTS}}
    return s


def risk_transit():
    """The chain-like flight in the 5 m/s headwind, its one buoy holding 1 Gbit, the wind
    known to 2 m/s (no gusts)."""
    s = load_json(EXAMPLES / "chain_headwind_600M.json")
    s["buoys"][0]["data_bits"] = 1e9
    s["wind"]["uncertainty"] = {"std_mps": 2.0}
    return s


def with_draws(scenario, samples, seed, **risk):
    """The scenario with solver.risk = {samples, seed, **risk}: how many seeded flights its
    plans' risk is measured on (by `solve` and `check`), and any other risk option."""
    s = json.loads(json.dumps(scenario))
    s["solver"] = {**s.get("solver", {}), "risk": {"samples": samples, "seed": seed, **risk}}
    return s
