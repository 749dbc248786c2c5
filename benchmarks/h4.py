"""H4: see `dataplan bench h4 --help` and :mod:`dataplan_agent.bench.h4`.

    python benchmarks/h4.py --out results/h4        (same as `dataplan bench h4 ...`)

The implementation lives in :mod:`dataplan_agent.bench.h4` so that `dataplan bench h4` also works
from an installed wheel.
"""

import sys

from dataplan_agent.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "h4", *sys.argv[1:]]))
