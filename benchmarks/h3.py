"""H3: see `dataplan bench h3 --help` and :mod:`dataplan_agent.bench.h3`.

    python benchmarks/h3.py --out results/h3        (same as `dataplan bench h3 ...`)

The implementation lives in :mod:`dataplan_agent.bench.h3` so that `dataplan bench h3` also works
from an installed wheel.
"""

import sys

from dataplan_agent.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "h3", *sys.argv[1:]]))
