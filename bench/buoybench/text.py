"""Numbers as the page prints them, and its Markdown tables."""

import math

MISSING = "–"


def fnum(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return MISSING
    if x == 0:
        return "0"
    return "%.*g" % (digits, x)


def kj(joules, decimals=2):
    return MISSING if joules is None else "%.*f" % (decimals, joules / 1e3)


def pct(fraction, decimals=1):
    return MISSING if fraction is None else "%.*f %%" % (decimals, 100 * fraction)


def secs(seconds):
    if seconds is None:
        return MISSING
    return "%.3g" % seconds if seconds < 100 else "%.0f" % seconds


def pattern_label(pattern, loops):
    """`eight`, or `circle×2` for a pattern flown in several loops."""
    return "%s%s" % (pattern, "×%d" % loops if (loops or 1) > 1 else "")


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for row in rows:
        out.append("| " + " | ".join(str(cell) for cell in row) + " |")
    return "\n".join(out) + "\n"
