"""H1: anticipation overlap with the expected tasks, or scoring of recorded responses.

    python benchmarks/h1.py --llm offline --out results/h1        (same as `dataplan bench h1 ...`)

The implementation lives in :mod:`dataplan_agent.bench.h1` so that `dataplan bench h1` also works
from an installed wheel.
"""

import sys

from dataplan_agent.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "h1", *sys.argv[1:]]))
