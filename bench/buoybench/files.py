"""Reading and writing the bench's JSON and CSV files, and its progress log."""

import csv
import json
import threading
import time

START = time.monotonic()
_PRINT_LOCK = threading.Lock()


def log(msg):
    elapsed = time.monotonic() - START
    with _PRINT_LOCK:
        print("[%2d:%02d] %s" % (elapsed // 60, elapsed % 60, msg), flush=True)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def dump_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=1, sort_keys=False, allow_nan=False, default=str)
        f.write("\n")


def write_csv(path, rows):
    """One row per dict, the columns those of the first (an empty file if there are none)."""
    fields = list(rows[0].keys()) if rows else []
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in fields})
