"""Issue 25's closed loop, measured: a cell's scenario (the forecast with its uncertainty and a
battery), its episodes flown by `buoyplan simulate --episodes N --policy open|online`, the
clairvoyant plans of the first K episodes, and the pure logic the page reads from them
(breaches by kind and lap, the pairing of the online policy with the clairvoyant one)."""

import collections
import json
import math
import subprocess

from .files import dump_json
from .stats import median

SIMULATE_TIMEOUT_S = 1800


def cell_scenario(forecast, std_mps, gusts, battery_J):
    """The forecast scenario known to STD_MPS (1 sigma per axis) with GUSTS on top, and a
    battery of BATTERY_J (the scenarios have none; the battery breach is one of the figures)."""
    s = json.loads(json.dumps(forecast))
    s["wind"] = {**s["wind"], "uncertainty": {"std_mps": std_mps, **gusts}}
    s["params"] = {**s.get("params", {}), "battery_J": battery_J}
    return s


def clairvoyant_scenario(forecast, mean_wind):
    """The forecast scenario with the episode's true mean wind in its place, known exactly."""
    s = json.loads(json.dumps(forecast))
    s["wind"] = {"velocity": list(mean_wind)}
    return s


def gusts_only(scenario, gusts):
    """SCENARIO with its wind known exactly but for GUSTS: what a clairvoyant plan still meets."""
    s = json.loads(json.dumps(scenario))
    s["wind"] = {**s["wind"], "uncertainty": {"std_mps": 0, **gusts}}
    return s


def floor_energy(clairvoyant):
    """A clairvoyant plan's energy as the floor: flown in gusts when it was, else planned."""
    flown = clairvoyant.get("flown_energy_J")
    return flown if flown is not None else clairvoyant.get("energy_J")


def lap_of(time_s, entry_s, lap_s):
    """The lap (1, 2, ...; 0 on the entry leg) a flight is in at TIME_S, by the nominal plan's
    lap period: re-timed online laps make this approximate."""
    if time_s < entry_s or not lap_s:
        return 0
    return int(math.floor((time_s - entry_s) / lap_s)) + 1


def episode_rows(episodes, first_k):
    """What the page keeps of each episode: its energy and flags, and the true mean wind of
    the first FIRST_K (the clairvoyant plans are made for those)."""
    return [dict(draw=e["draw"], energy_J=e["energy_J"], data_in=e["data_in"],
                 envelope=e["envelope"], battery=e["battery"], replans=e["replans"],
                 **({"mean_wind": e["mean_wind"]} if i < first_k else {}))
            for i, e in enumerate(episodes)]


def breach_counts(episodes, entry_s, lap_s):
    """In how many episodes each kind of breach occurs, and in how many episodes each lap had
    a breach: {"kinds": {kind: episodes}, "laps": {lap: episodes}}."""
    kinds, laps = collections.Counter(), collections.Counter()
    for e in episodes:
        breaches = e.get("breaches") or []
        kinds.update({b["kind"] for b in breaches})
        laps.update({lap_of(b["time_s"], entry_s, lap_s) for b in breaches})
    return dict(kinds=dict(sorted(kinds.items())),
                laps={str(k): v for k, v in sorted(laps.items())})


def plan_lap_timing(plan):
    """(entry seconds, lap seconds) of a cyclical plan: the entry is the duration its laps
    leave over."""
    lap_s = (plan.get("lap") or {}).get("duration_s")
    if not lap_s:
        return 0.0, None
    return max(0.0, plan["duration_s"] - plan["laps"] * lap_s), lap_s


def paired(online_rows, clairvoyant):
    """The episodes the online policy and the clairvoyant plan share (by draw; a clairvoyant
    solve that gave no usable plan is left out): (online energies, clairvoyant energies)."""
    by_draw = {c["draw"]: floor_energy(c) for c in clairvoyant
               if floor_energy(c) and c.get("status") in ("optimal", "feasible")}
    pairs = [(r["energy_J"], by_draw[r["draw"]]) for r in online_rows
             if r["draw"] in by_draw and r.get("energy_J")]
    return [p[0] for p in pairs], [p[1] for p in pairs]


def paired_figures(online_rows, clairvoyant):
    """The online policy against the clairvoyant on the paired episodes: the median of the
    per-episode ratios (online / clairvoyant), the two medians, how many pairs."""
    online, floor = paired(online_rows, clairvoyant)
    return dict(pairs=len(online),
                median_ratio=median([o / f for o, f in zip(online, floor)]),
                online_median_J=median(online), clairvoyant_median_J=median(floor))


# ---- processes -----------------------------------------------------------------------------

def fly(exe, scenario_path, plan_path, episodes, policy, seed):
    """`buoyplan simulate --episodes`: its JSON (episodes and summary), or {"error": ...}."""
    args = [str(exe), "simulate", str(scenario_path), str(plan_path), "--episodes",
            str(episodes), "--policy", policy, "--seed", str(seed)]
    try:
        out = subprocess.run(args, capture_output=True, text=True, timeout=SIMULATE_TIMEOUT_S)
        return json.loads(out.stdout)
    except (subprocess.SubprocessError, OSError, ValueError) as e:
        return {"error": "%s: %s" % (type(e).__name__, e)}


def write_scenario(path, scenario):
    dump_json(path, scenario)
    return path
