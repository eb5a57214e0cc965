"""Small SVG line charts for the bench: axes, ticks, legend, several series, markers,
linear or log axes, and several panels in one file. Python 3 standard library only.

    chart = Chart("Energy versus data", "Q (Mbit)", "energy (kJ)")
    chart.series("nlp", xs, ys, color=0, marker="o")
    chart.series("benchmark", xs, ys, color=0, dash=True, marker="s", hollow=True)
    chart.vline(1200, "benchmark infeasible")
    write_svg("fig.svg", [chart])             # or several charts side by side: cols=2

A y value of None leaves a gap in its line (and no marker).
"""

import math
from xml.sax.saxutils import escape

# Colour-blind-safe (Okabe-Ito), by index or by name.
PALETTE = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
           "#F0E442"]
FONT = "DejaVu Sans, Arial, Helvetica, sans-serif"


def _color(c):
    return PALETTE[c % len(PALETTE)] if isinstance(c, int) else c


def _fmt(v):
    if v == 0:
        return "0"
    a = abs(v)
    if a >= 1e5 or a < 1e-3:
        e = int(math.floor(math.log10(a)))
        m = v / 10 ** e
        return ("%g" % round(m, 3)) + "e" + str(e)
    return "%g" % round(v, 6)


def nice_ticks(lo, hi, target=6):
    """Round tick values (1, 2, 5 x 10^k steps) covering [lo, hi]."""
    if hi <= lo:
        hi = lo + (abs(lo) if lo else 1.0)
    raw = (hi - lo) / max(1, target)
    mag = 10 ** math.floor(math.log10(raw))
    step = next(s * mag for s in (1, 2, 2.5, 5, 10) if s * mag >= raw)
    start = math.floor(lo / step + 1e-9) * step
    ticks, t = [], start
    while t <= hi + step * 1e-9:
        ticks.append(round(t, 12))
        t += step
    return ticks


def log_ticks(lo, hi):
    """Decades, with 2 and 5 between them when the range is under three decades."""
    a, b = math.floor(math.log10(lo) + 1e-9), math.ceil(math.log10(hi) - 1e-9)
    span = math.log10(hi) - math.log10(lo)
    mults = (1, 1.5, 2, 3, 5, 7) if span <= 1.2 else (1, 2, 5) if span <= 3 else (1,)
    ticks = [m * 10 ** e for e in range(a, b + 1) for m in mults]
    return [t for t in ticks if lo * (1 - 1e-9) <= t <= hi * (1 + 1e-9)] or [lo, hi]


class Axis:
    def __init__(self, label, log=False, lo=None, hi=None, ticks=None):
        self.label, self.log, self.lo, self.hi, self.ticks = label, log, lo, hi, ticks

    def fit(self, values, pad=0.05):
        vals = [v for v in values if v is not None and (v > 0 or not self.log)]
        lo = self.lo if self.lo is not None else (min(vals) if vals else 0.0)
        hi = self.hi if self.hi is not None else (max(vals) if vals else 1.0)
        if self.log:
            lo, hi = max(lo, 1e-12), max(hi, lo * 1.0001)
            if self.lo is None:
                lo /= 1.0 + 4 * pad
            if self.hi is None:
                hi *= 1.0 + 4 * pad
            self.ticks = self.ticks or log_ticks(lo, hi)
        else:
            if hi == lo:
                lo, hi = lo - 1, hi + 1
            span = hi - lo
            if self.lo is None:
                lo -= pad * span
            if self.hi is None:
                hi += pad * span
            if self.ticks is None:
                self.ticks = [t for t in nice_ticks(lo, hi) if lo - 1e-9 <= t <= hi + 1e-9]
        self.lo, self.hi = lo, hi

    def frac(self, v):
        if self.log:
            lo, hi = math.log10(self.lo), math.log10(self.hi)
            return (math.log10(v) - lo) / (hi - lo)
        return (v - self.lo) / (self.hi - self.lo)


class Chart:
    """One panel: a plot area with its axes, series, reference lines and notes."""

    def __init__(self, title, xlabel, ylabel, xlog=False, ylog=False, width=620, height=400,
                 xlim=(None, None), ylim=(None, None), legend="right", subtitle=None):
        self.title, self.subtitle = title, subtitle
        self.x = Axis(xlabel, xlog, *xlim)
        self.y = Axis(ylabel, ylog, *ylim)
        self.width, self.height, self.legend_at = width, height, legend
        self.items, self.vlines, self.hlines, self.notes = [], [], [], []

    def series(self, name, xs, ys, color=0, dash=False, marker="o", hollow=False, width=2.0,
               line=True, labels=None):
        self.items.append(dict(name=name, xs=list(xs), ys=list(ys), color=_color(color),
                               dash=dash, marker=marker, hollow=hollow, width=width, line=line,
                               labels=labels))
        return self

    def vline(self, x, label="", color="#777777"):
        self.vlines.append((x, label, _color(color)))
        return self

    def hline(self, y, label="", color="#777777"):
        self.hlines.append((y, label, _color(color)))
        return self

    def note(self, text):
        self.notes.append(text)
        return self

    # -- drawing ---------------------------------------------------------------------------
    def _legend_width(self, inside=False):
        named = [it["name"] for it in self.items if it["name"]]
        if not named or (self.legend_at == "right") == inside:
            return 0
        return 44 + 6.6 * max(len(n) for n in named)

    def render(self, ox=0, oy=0):
        xs = [x for it in self.items for x, y in zip(it["xs"], it["ys"]) if y is not None]
        ys = [y for it in self.items for y in it["ys"] if y is not None]
        xs += [v[0] for v in self.vlines]
        ys += [h[0] for h in self.hlines]
        self.x.fit(xs, pad=0.03)
        self.y.fit(ys, pad=0.06)
        lw = self._legend_width()
        left, top = 74, 48 if not self.subtitle else 64
        bottom = 52 + 15 * len(self.notes)
        pw = self.width - left - 18 - lw
        ph = self.height - top - bottom
        X = lambda v: ox + left + pw * self.x.frac(v)
        Y = lambda v: oy + top + ph * (1 - self.y.frac(v))
        out = []
        a = out.append
        a('<text x="%.1f" y="%.1f" font-size="15" font-weight="bold" fill="#222">%s</text>'
          % (ox + left, oy + 22, escape(self.title)))
        if self.subtitle:
            a('<text x="%.1f" y="%.1f" font-size="11.5" fill="#555">%s</text>'
              % (ox + left, oy + 40, escape(self.subtitle)))
        a('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="#fff" stroke="#333"/>'
          % (ox + left, oy + top, pw, ph))
        clip = "clip%d_%d" % (ox, oy)
        a('<clipPath id="%s"><rect x="%.1f" y="%.1f" width="%.1f" height="%.1f"/></clipPath>'
          % (clip, ox + left, oy + top, pw, ph))
        for t in self.x.ticks:
            px = X(t)
            a('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#e6e6e6"/>'
              % (px, oy + top, px, oy + top + ph))
            a('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#333"/>'
              % (px, oy + top + ph, px, oy + top + ph + 5))
            a('<text x="%.1f" y="%.1f" font-size="11.5" text-anchor="middle" fill="#333">%s</text>'
              % (px, oy + top + ph + 18, _fmt(t)))
        for t in self.y.ticks:
            py = Y(t)
            a('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#e6e6e6"/>'
              % (ox + left, py, ox + left + pw, py))
            a('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#333"/>'
              % (ox + left - 5, py, ox + left, py))
            a('<text x="%.1f" y="%.1f" font-size="11.5" text-anchor="end" fill="#333">%s</text>'
              % (ox + left - 8, py + 4, _fmt(t)))
        a('<text x="%.1f" y="%.1f" font-size="12.5" text-anchor="middle" fill="#222">%s</text>'
          % (ox + left + pw / 2, oy + top + ph + 38, escape(self.x.label)))
        a('<text x="%.1f" y="%.1f" font-size="12.5" text-anchor="middle" fill="#222" '
          'transform="rotate(-90 %.1f %.1f)">%s</text>'
          % (ox + 18, oy + top + ph / 2, ox + 18, oy + top + ph / 2, escape(self.y.label)))
        a('<g clip-path="url(#%s)">' % clip)
        for i, (x, label, color) in enumerate(self.vlines):
            px = X(x)
            a('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="%s" stroke-width="1.3" '
              'stroke-dasharray="2 3"/>' % (px, oy + top, px, oy + top + ph, color))
            if label:
                right = self.x.frac(x) > 0.6  # near the right edge: label on the left
                a('<text x="%.1f" y="%.1f" font-size="10.5" fill="%s"%s>%s</text>'
                  % (px - 4 if right else px + 4, oy + top + ph - 8 - 13 * i, color,
                     ' text-anchor="end"' if right else "", escape(label)))
        for y, label, color in self.hlines:
            py = Y(y)
            a('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="%s" stroke-width="1.3" '
              'stroke-dasharray="2 3"/>' % (ox + left, py, ox + left + pw, py, color))
            if label:
                a('<text x="%.1f" y="%.1f" font-size="10.5" fill="%s" text-anchor="end">%s</text>'
                  % (ox + left + pw - 6, py + 13, color, escape(label)))
        for it in self.items:
            if it["line"]:
                segs, cur = [], []
                for x, y in zip(it["xs"], it["ys"]):
                    if y is None or (self.y.log and y <= 0):
                        if cur:
                            segs.append(cur)
                        cur = []
                    else:
                        cur.append((X(x), Y(y)))
                if cur:
                    segs.append(cur)
                for s in segs:
                    a('<polyline fill="none" stroke="%s" stroke-width="%.1f"%s points="%s"/>'
                      % (it["color"], it["width"], ' stroke-dasharray="6 4"' if it["dash"] else "",
                         " ".join("%.1f,%.1f" % p for p in s)))
            for i, (x, y) in enumerate(zip(it["xs"], it["ys"])):
                if y is None or (self.y.log and y <= 0):
                    continue
                out.append(marker(it["marker"], X(x), Y(y), it["color"], it["hollow"]))
                if it["labels"] and it["labels"][i]:
                    a('<text x="%.1f" y="%.1f" font-size="10" fill="%s">%s</text>'
                      % (X(x) + 6, Y(y) - 6, it["color"], escape(it["labels"][i])))
        a("</g>")
        named = [it for it in self.items if it["name"]]
        if lw or (named and self.legend_at in ("tl", "tr", "bl", "br")):
            if lw:
                lx, ly = ox + left + pw + 14, oy + top + 4
            else:
                bw, bh = self._legend_width(inside=True), 18 * len(named) + 10
                lx = ox + left + 8 if self.legend_at[1] == "l" else ox + left + pw - bw - 8
                ly = oy + top + 6 if self.legend_at[0] == "t" else oy + top + ph - bh - 6
                a('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="#fff" '
                  'fill-opacity="0.88" stroke="#bbb"/>' % (lx, ly, bw, bh))
                lx, ly = lx + 6, ly + 2
            for it in named:
                ly += 18
                a('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="%s" '
                  'stroke-width="%.1f"%s/>'
                  % (lx, ly - 4, lx + 26, ly - 4, it["color"], it["width"] if it["line"] else 0,
                     ' stroke-dasharray="6 4"' if it["dash"] else ""))
                out.append(marker(it["marker"], lx + 13, ly - 4, it["color"], it["hollow"]))
                a('<text x="%.1f" y="%.1f" font-size="11.5" fill="#222">%s</text>'
                  % (lx + 32, ly, escape(it["name"])))
        for i, text in enumerate(self.notes):
            a('<text x="%.1f" y="%.1f" font-size="11" fill="#555">%s</text>'
              % (ox + left, oy + top + ph + 54 + 15 * i, escape(text)))
        return "\n".join(out)


def marker(kind, x, y, color, hollow=False, r=4.2):
    fill = "#fff" if hollow else color
    st = 'fill="%s" stroke="%s" stroke-width="1.5"' % (fill, color)
    if not kind:
        return ""
    if kind == "o":
        return '<circle cx="%.1f" cy="%.1f" r="%.1f" %s/>' % (x, y, r, st)
    if kind == "s":
        return ('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" %s/>'
                % (x - r, y - r, 2 * r, 2 * r, st))
    if kind == "^":
        return '<polygon points="%.1f,%.1f %.1f,%.1f %.1f,%.1f" %s/>' % (
            x, y - 1.2 * r, x - 1.1 * r, y + 0.8 * r, x + 1.1 * r, y + 0.8 * r, st)
    if kind == "v":
        return '<polygon points="%.1f,%.1f %.1f,%.1f %.1f,%.1f" %s/>' % (
            x, y + 1.2 * r, x - 1.1 * r, y - 0.8 * r, x + 1.1 * r, y - 0.8 * r, st)
    if kind == "d":
        return '<polygon points="%.1f,%.1f %.1f,%.1f %.1f,%.1f %.1f,%.1f" %s/>' % (
            x, y - 1.3 * r, x + r, y, x, y + 1.3 * r, x - r, y, st)
    if kind == "x":
        return ('<path d="M%.1f %.1fL%.1f %.1fM%.1f %.1fL%.1f %.1f" stroke="%s" '
                'stroke-width="2.2"/>'
                % (x - r, y - r, x + r, y + r, x - r, y + r, x + r, y - r, color))
    raise ValueError("unknown marker " + kind)


def svg_document(charts, cols=1, title=None):
    cols = max(1, min(cols, len(charts)))
    rows = (len(charts) + cols - 1) // cols
    colw = [max(c.width for c in charts[i::cols]) for i in range(cols)]
    rowh = [max(c.height for c in charts[r * cols:(r + 1) * cols]) for r in range(rows)]
    head = 34 if title else 0
    W, H = sum(colw), sum(rowh) + head
    parts = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d" '
             'font-family="%s">' % (W, H, W, H, FONT),
             '<rect width="100%" height="100%" fill="#fff"/>']
    if title:
        parts.append('<text x="16" y="24" font-size="17" font-weight="bold" fill="#111">%s</text>'
                     % escape(title))
    for i, c in enumerate(charts):
        r, k = divmod(i, cols)
        parts.append(c.render(sum(colw[:k]), head + sum(rowh[:r])))
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def write_svg(path, charts, cols=1, title=None):
    with open(path, "w") as f:
        f.write(svg_document(charts, cols, title))
