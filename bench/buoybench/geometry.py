"""Measurements of a plan the page reports: how much it turns, the axis and flatness of a
lap, its airspeed into and with the wind, and how close it flies to the buoy it serves."""

import math
import statistics


def heading_revolutions(plan):
    """Total turning of the ground track: the summed |heading change| in revolutions."""
    if not plan or not plan.get("trajectory"):
        return None
    w = (plan.get("wind") or {}).get("velocity") or [0, 0]
    turned, prev = 0.0, None
    for p in plan["trajectory"]:
        heading = math.atan2(p["vy"] + w[1], p["vx"] + w[0])
        if prev is not None:
            turned += abs((heading - prev + math.pi) % (2 * math.pi) - math.pi)
        prev = heading
    return round(turned / (2 * math.pi), 1)


def median_airspeed(plan):
    """The median airspeed over the trajectory's points (the upper one of an even count)."""
    speeds = sorted(math.hypot(p["vx"], p["vy"]) for p in plan["trajectory"])
    return speeds[len(speeds) // 2]


def principal_axis_deg(points):
    """(axis angle from east in [0, 180), length/width ratio, centroid) of 2-D points."""
    n = len(points)
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points) / n
    syy = sum((p[1] - my) ** 2 for p in points) / n
    sxy = sum((p[0] - mx) * (p[1] - my) for p in points) / n
    ang = 0.5 * math.degrees(math.atan2(2 * sxy, sxx - syy))
    ev1 = (sxx + syy) / 2 + math.sqrt(((sxx - syy) / 2) ** 2 + sxy ** 2)
    ev2 = (sxx + syy) / 2 - math.sqrt(((sxx - syy) / 2) ** 2 + sxy ** 2)
    return ang % 180.0, math.sqrt(ev1 / max(ev2, 1e-12)), (mx, my)


def lap_geometry(plan):
    """Axis, flatness, turn headings and half-lap airspeeds of a lap in wind."""
    tr = plan["trajectory"][:-1]
    w = plan["wind"]["velocity"]
    wn = math.hypot(*w) or 1.0
    pts = [(p["x"], p["y"]) for p in tr]
    axis, aspect, c = principal_axis_deg(pts)
    ux, uy = math.cos(math.radians(axis)), math.sin(math.radians(axis))
    proj = [(p[0] - c[0]) * ux + (p[1] - c[1]) * uy for p in pts]
    ends = [proj.index(max(proj)), proj.index(min(proj))]
    # Heading of the airspeed at the ends of the long axis, relative to the wind: cos < 0
    # is flying into the wind.
    cos_end = [(tr[i]["vx"] * w[0] + tr[i]["vy"] * w[1])
               / (math.hypot(tr[i]["vx"], tr[i]["vy"]) * wn) for i in ends]
    speed = [math.hypot(p["vx"], p["vy"]) for p in tr]
    ground = [math.hypot(p["vx"] + w[0], p["vy"] + w[1]) for p in tr]
    into = [s for s, p in zip(speed, tr) if p["vx"] * w[0] + p["vy"] * w[1] < 0]
    along = [s for s, p in zip(speed, tr) if p["vx"] * w[0] + p["vy"] * w[1] >= 0]
    wind_dir = math.degrees(math.atan2(w[1], w[0])) % 180.0
    rel = abs(axis - wind_dir) % 180.0
    return dict(axis_deg=axis, axis_vs_wind_deg=min(rel, 180 - rel), aspect=aspect,
                cos_at_ends=cos_end, airspeed_min=min(speed), airspeed_max=max(speed),
                ground_min=min(ground), ground_max=max(ground),
                airspeed_into_wind=statistics.mean(into) if into else None,
                airspeed_with_wind=statistics.mean(along) if along else None)


def nearest_share(plan):
    """Fraction of the slots with data whose largest TDMA share goes to the nearest buoy."""
    bs = [b["position"] for b in plan["buoys"]]
    hit = total = 0
    for q, row in zip(plan["trajectory"], plan["schedule"]):
        if sum(row) <= 1e-9:
            continue
        total += 1
        near = min(range(len(bs)), key=lambda k: math.hypot(q["x"] - bs[k][0], q["y"] - bs[k][1]))
        hit += max(range(len(bs)), key=lambda k: row[k]) == near
    return hit / total if total else 0.0


def served_distance_geometry(plan):
    """TDMA-weighted distance to the buoy served, closest approach per buoy, lap length/width."""
    tr = plan["trajectory"][:-1]
    bs = [b["position"] for b in plan["buoys"]]
    tau = plan["schedule"]
    num = den = 0.0
    for n, q in enumerate(tr):
        for k, b in enumerate(bs):
            num += tau[n][k] * math.hypot(q["x"] - b[0], q["y"] - b[1])
            den += tau[n][k]
    closest = [min(math.hypot(q["x"] - b[0], q["y"] - b[1]) for q in tr) for b in bs]
    return dict(served_m=num / den if den else None, closest_m=closest,
                aspect=principal_axis_deg([(q["x"], q["y"]) for q in tr])[1])
