"""Collaboration sweep: see `dataplan bench collaboration --help` and :mod:`dataplan_agent.bench.collaboration`.

    python benchmarks/collaboration.py --out results/collab [--limit 10] [--jobs 2]
        (same as `dataplan bench collaboration ...`; resumable, with provenance like every benchmark)
"""

import sys

from dataplan_agent.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "collaboration", *sys.argv[1:]]))
