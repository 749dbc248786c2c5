"""``dataplan bench all --out DIR``: every hypothesis with the paper's trial counts (or ``--quick``), then the report.

Writes ``DIR/h1/<prompting>/`` (H1, both promptings), ``DIR/h2``, ``DIR/h3``, ``DIR/h4``, ``DIR/preference``
(episodes), ``DIR/preference/anticipation`` (re-anticipation overlap, H1's preference-change kind) and
``DIR/collision`` (potential collisions and avoidance, :mod:`~dataplan_agent.bench.collision`), each
with ``trials.csv`` and ``summary.csv``; ``DIR/run.json`` (machine, versions, revision, durations); then
``DIR/report.md`` and ``DIR/figures`` (:func:`~dataplan_agent.bench.report.write_report`). Every part
resumes like its own command, so an interrupted ``all`` continues where it stopped.

``--quick`` is a smoke run: the same code on a few trials of each part (used by the test suite).
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from dataplan_agent.bench import collaboration, collision, h2, h3, h4, preference
from dataplan_agent.bench.provenance import git_revision, machine, package_version
from dataplan_agent.bench.runner import RunOptions
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.constants import DEFAULT_SETTING, SETTINGS

__all__ = ["SuiteConfig", "run_all"]

VERSIONED = ("numpy", "pettingzoo", "gymnasium", "up-fast-downward", "matplotlib", "tqdm", "ray")


@dataclass(frozen=True)
class SuiteConfig:
    households: tuple[str, ...] = ("household-1", "household-2")
    quick: bool = False
    alias: Alias = "lama-first"
    time_limit_s: float = 5.0  # the planner's budget per call [s] (H2: 4x this per level)
    llm: str = "offline"
    collaboration: bool = False  # the extra every-pair sweep (not one of the paper's experiments)


def _versions() -> dict[str, str]:
    out = {}
    for name in VERSIONED:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            continue
    return out


def _h1(config: SuiteConfig, out: Path, kind: str, promptings: tuple[str, ...]) -> None:
    from dataplan_agent.bench.h1 import H1Config, run_h1

    for prompting in promptings:
        target = out if kind != "anticipation" else out / prompting
        run_h1(H1Config(llm=config.llm, prompting=prompting, kind=kind, households=config.households), target)


def _parts(config: SuiteConfig, out: Path, options: RunOptions) -> dict[str, Any]:
    """Each part as a no-argument callable, in the order they run."""
    q, hh, alias, limit = config.quick, config.households, config.alias, config.time_limit_s
    first_scenarios = _first_scenarios(hh) if q else ()
    parts: dict[str, Any] = {
        "h1": lambda: _h1(config, out / "h1", "anticipation", ("few-shot", "cot")),
        "h2": lambda: h2.run_h2(h2.H2Config(households=hh, scenarios=first_scenarios,
                                            levels=(0, 1, 4) if q else (0, 1, 2, 3, 4), alias=alias,
                                            budget_s=4 * limit), out / "h2", options),
        "h3": lambda: h3.run_h3(h3.H3Config(households=hh, trials=1 if q else 50, alias=alias, time_limit_s=limit,
                                            robot_rooms=("kitchen", "bathroom") if q else (),
                                            human_rooms=("livingroom", "storeroom") if q else ()),
                                out / "h3", options),
        "h4": lambda: h4.run_h4(h4.H4Config(households=hh, task_counts=(1, 2) if q else (1, 2, 3, 4),
                                            goals_per_count=1 if q else 4, errors=(1, 2) if q else (1, 2, 3),
                                            alias=alias, time_limit_s=2 * limit), out / "h4", options),
        "preference": lambda: preference.run_preference(
            preference.PrefConfig(households=hh, llm=config.llm, alias=alias, time_limit_s=2 * limit,
                                  limit=1 if q else None), out / "preference", options),
        "preference_anticipation": lambda: _h1(config, out / "preference" / "anticipation", "preference-change",
                                               ("cot",)),
        "collision": lambda: collision.run_collision(
            collision.CollisionConfig(households=hh, settings=(DEFAULT_SETTING,) if q else SETTINGS,
                                      trials=2 if q else 20, alias=alias, time_limit_s=2 * limit),
            out / "collision", options),
    }
    if config.collaboration:
        parts["collaboration"] = lambda: collaboration.run_collaboration(
            collaboration.CollabConfig(households=hh, alias=alias, limit=3 if q else None), out / "collaboration",
            options)
    return parts


def _first_scenarios(households: tuple[str, ...]) -> tuple[str, ...]:
    from dataplan_agent.bench.h1 import project_scenarios

    out: dict[str, str] = {}
    for household, table_ in project_scenarios("anticipation", households):
        out.setdefault(household.name, table_.id)
    return tuple(out.values())


def run_all(config: SuiteConfig, out_dir: str | Path, options: RunOptions | None = None) -> Path:
    """Run every part into ``out_dir`` (resuming), record ``run.json``, write the report; returns its path."""
    from dataplan_agent.bench.report import write_report

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    options = options or RunOptions()
    durations: dict[str, float] = {}
    for name, part in _parts(config, out, options).items():
        t0 = time.perf_counter()
        if options.progress:
            print(f"bench all: {name} ...", file=sys.stderr, flush=True)
        part()
        durations[name] = round(time.perf_counter() - t0, 1)
    run = {"git_revision": git_revision(), "env_version": package_version(), "machine": machine(),
           "versions": _versions(), "command": " ".join(["dataplan", *sys.argv[1:]]) if sys.argv else "",
           "config": {"households": list(config.households), "quick": config.quick, "alias": config.alias,
                      "time_limit_s": config.time_limit_s, "llm": config.llm, "jobs": options.jobs,
                      "executor": options.executor},
           "durations_s": durations}
    (out / "run.json").write_text(json.dumps(run, indent=2) + "\n", encoding="utf-8")
    return write_report(out)
