#!/usr/bin/env python3
"""make bench: reproduce the paper's numerical results with buoyplan (see bench/README.md).
The bench itself is the package bench/buoybench/; this is its command line."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from buoybench.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
