"""The statistics the page uses: medians of repeats, percentiles, power-law fits."""

import math
import statistics


def median(xs):
    """The median of the values that are not None, or None."""
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def percentile(xs, p):
    """The nearest-rank P-th percentile of the values that are not None (the least value with
    at least P % of them at or below it), or None: always one of the values measured."""
    xs = sorted(x for x in xs if x is not None)
    if not xs:
        return None
    return xs[max(0, math.ceil(p / 100.0 * len(xs)) - 1)]


def loglog_fit(ns, ts):
    """Least squares of log t = a + b log N: returns (b, exp(a)) or (None, None)."""
    pts = [(math.log(n), math.log(t)) for n, t in zip(ns, ts) if n and t and t > 0]
    if len(pts) < 2:
        return None, None
    mean_x = sum(p[0] for p in pts) / len(pts)
    mean_y = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mean_x) ** 2 for p in pts)
    slope = sum((p[0] - mean_x) * (p[1] - mean_y) for p in pts) / sxx
    return slope, math.exp(mean_y - slope * mean_x)
