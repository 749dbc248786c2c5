"""Median wall time of FastDownward.plan_sas vs plan_pddl on the test fixture, for the record.

Both routes plan the same task: the PDDL route runs the official driver twice (translate, search); the
SAS route pipes the translator's own output.sas (kept by a first plan_pddl call with save_dir) straight
into the search binary.  The result cache is disabled.  Usage::

    python benchmarks/fd_overhead.py [--runs 15] [--alias lama-first]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from dataplan_agent.fast_downward.driver import FastDownward

FIXTURES = Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "pddl"


def _median_ms(samples: list[float]) -> str:
    return f"{statistics.median(samples) * 1000:7.1f} ms"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15, help="repetitions per route (default 15)")
    parser.add_argument("--alias", default="lama-first", choices=["lama-first", "lama"])
    args = parser.parse_args()

    domain = (FIXTURES / "gripper_domain.pddl").read_text()
    problem = (FIXTURES / "gripper_problem.pddl").read_text()
    fd = FastDownward(cache_size=0)
    with tempfile.TemporaryDirectory() as tmp:
        first = fd.plan_pddl(domain, problem, args.alias, 10.0, save_dir=tmp)
        sas_text = (Path(tmp) / "output.sas").read_text()
    assert first.solved, first.message

    sas_wall, sas_search, pddl_wall, pddl_tr, pddl_se = [], [], [], [], []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        r = fd.plan_sas(sas_text, args.alias, 10.0)
        sas_wall.append(time.perf_counter() - t0)
        sas_search.append(r.search_s)
        assert r.solved and r.cost == first.cost, (r, first)
        t0 = time.perf_counter()
        r = fd.plan_pddl(domain, problem, args.alias, 10.0)
        pddl_wall.append(time.perf_counter() - t0)
        pddl_tr.append(r.translate_s)
        pddl_se.append(r.search_s)
        assert r.solved and r.cost == first.cost

    print(f"fixture gripper_problem.pddl, alias {args.alias}, {args.runs} runs, cost {first.cost}, "
          f"{first.operators} operators")
    print(f"  plan_sas  (search binary) : {_median_ms(sas_wall)}  (search process {_median_ms(sas_search)})")
    print(f"  plan_pddl (driver x2)     : {_median_ms(pddl_wall)}  (translate {_median_ms(pddl_tr)}, "
          f"search {_median_ms(pddl_se)})")
    print(f"  speed-up                  : {statistics.median(pddl_wall) / statistics.median(sas_wall):.1f}x")


if __name__ == "__main__":
    main()
