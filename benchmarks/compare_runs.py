"""Are two `dataplan bench all` result folders the same, timing and revision aside?

    python benchmarks/compare_runs.py /tmp/registry-before /tmp/registry-after

Prints every other difference and exits 1 if there is one (0: identical);
see :mod:`dataplan_agent.bench.compare`.
"""

import sys

from dataplan_agent.bench.compare import compare_runs

if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python benchmarks/compare_runs.py BEFORE_DIR AFTER_DIR")
    differences = compare_runs(sys.argv[1], sys.argv[2])
    print("\n".join(differences) or f"identical apart from timing and revision: {sys.argv[1]} {sys.argv[2]}")
    sys.exit(1 if differences else 0)
