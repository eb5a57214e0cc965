"""The command line of bench/run.py."""

import argparse
import os
import sys
from pathlib import Path

from .bench import rerender, solve_and_report
from .scenarios import ROOT
from .sections import SECTIONS

DESCRIPTION = """make bench: reproduce the paper's numerical results with buoyplan and benchmark
the solver.

Every number on docs/results.md comes from a run this script makes: it writes the scenarios
(derived from examples/), solves each with `buoyplan solve` in its own process (at most
--jobs at once, each with a hard timeout), re-checks every plan with `buoyplan check`,
renders plans with `buoyplan render`, and writes docs/results/*.csv|json|svg and
docs/results.md. --rerender writes the page again from those files, without solving.
Python 3 standard library only. See bench/README.md.
"""


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="bench/run.py", description=DESCRIPTION,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build",
                    help="build directory holding buoyplan (default: build)")
    ap.add_argument("--out", default="docs/results",
                    help="output directory, relative to the repository")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                    help="solver processes at a time (default and maximum: 2)")
    ap.add_argument("--quick", action="store_true",
                    help="a small subset, for trying the driver out")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse plans left in BUILD/bench from an earlier run (development only)")
    ap.add_argument("--only", type=lambda text: text.split(","), default=None,
                    metavar="KEY[,KEY]",
                    help="solve and report only these sections (and the runs of other "
                         "sections they read); keys: " + ", ".join(k for k, _ in SECTIONS))
    ap.add_argument("--rerender", action="store_true",
                    help="solve nothing: write the page again from the raw results (runs.json, "
                         "bench.json, plans/, the drawn plans) of an earlier run in --from")
    ap.add_argument("--from", dest="source", default=None, metavar="DIR",
                    help="with --rerender: the results directory to read (default: --out)")
    args = ap.parse_args(argv)
    args.jobs = max(1, min(args.jobs, 2))
    unknown = set(args.only or []) - {k for k, _ in SECTIONS}
    if unknown:
        ap.error("--only: no section %s" % ", ".join(sorted(unknown)))
    if args.only and args.rerender:
        ap.error("--only solves a subset: --rerender writes a recorded run as it was")
    return args


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    out = (ROOT / args.out).resolve()
    if args.rerender:
        return rerender((ROOT / (args.source or args.out)).resolve(), out)
    build = Path(args.build).resolve()
    exe = build / "buoyplan"
    if not exe.exists():
        sys.exit("no %s: run `make build` first" % exe)
    return solve_and_report(exe, out, build / "bench", args.jobs, args.quick, args.reuse,
                            args.only)
