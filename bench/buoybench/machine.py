"""Where a run happened: the machine, its load, the source tree, the solver's version."""

import os
import platform
import subprocess

from .scenarios import ROOT


def machine_info():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        with open("/proc/loadavg") as f:
            load = f.read().split()[:3]
    except OSError:
        load = []
    return {"nproc": os.cpu_count(), "cpu_model": cpu, "loadavg_1_5_15": load,
            "python": platform.python_version(), "kernel": platform.release()}


def git_state():
    def git(*args):
        try:
            return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                                  timeout=20).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    return {"commit": git("rev-parse", "--short", "HEAD"),
            "dirty": bool(git("status", "--porcelain", "--untracked-files=no"))}


def solver_version(exe):
    try:
        return subprocess.run([str(exe), "--version"], capture_output=True, text=True,
                              timeout=10).stdout.strip()
    except (subprocess.SubprocessError, OSError):
        return "buoyplan"
