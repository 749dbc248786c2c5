"""H2: see `dataplan bench h2 --help` and :mod:`dataplan_agent.bench.h2`.

    python benchmarks/h2.py --out results/h2        (same as `dataplan bench h2 ...`)

The implementation lives in :mod:`dataplan_agent.bench.h2` so that `dataplan bench h2` also works
from an installed wheel.
"""

import sys

from dataplan_agent.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "h2", *sys.argv[1:]]))
