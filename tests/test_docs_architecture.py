"""docs/architecture.md: its human-model example runs as written, and the files it names exist."""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import dataplan_env
from dataplan_env import run_episode

DOC = Path(__file__).resolve().parents[1] / "docs" / "architecture.md"


def _example(section: str) -> str:
    found = re.search(rf"### {section}\n.*?```python\n(.*?)```", DOC.read_text(), re.DOTALL)
    assert found, f"no python example under '### {section}' in {DOC.name}"
    return found.group(1)


def test_the_human_model_example_drives_the_human() -> None:
    namespace: dict[str, object] = {}
    exec(_example("A human model"), namespace)  # noqa: S102 - our own documentation
    human = namespace["SlowHuman"]()  # type: ignore[operator]
    record = run_episode(dataplan_env.make("household-v0", human=human), {"human": human}, seed=0, max_cycles=40)
    steps = [s for s in record.timeline if s.actor == "human"]
    assert len(steps) >= 5 and all(s.outcome == "done" for s in steps)
    assert steps[0].start == 1.0  # the first cycle is a wait [s]
    assert all(b.start > a.end for a, b in itertools.pairwise(steps))  # a wait between actions


def test_the_files_the_doc_names_exist() -> None:
    root = DOC.parents[1]
    named = set(re.findall(r"`((?:dataplan_env|dataplan_agent|tests|docs)/[\w/.]+\.(?:py|md))`", DOC.read_text()))
    assert len(named) >= 8
    assert sorted(p for p in named if not (root / p).exists()) == []
