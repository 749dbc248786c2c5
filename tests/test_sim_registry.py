"""The executor registry: adding an executor is one module (its class and one ``register_executor``
call) plus its test, as here; ``sim=`` finds it, and its capabilities are explicit protocols."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

import dataplan_env
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.env.compiled import Compiled
from dataplan_env.env.runner import run_episode
from dataplan_env.humans import make_human
from dataplan_env.sim import ActionEnd, ActionStart, Executor, ExecutorSettings, Records, Renders
from dataplan_env.sim.registry import executor_names, make_executor, register_executor, unregister_executor
from dataplan_env.sim.symbolic import SymbolicExecutor

TASKS = ["serve_drink/juice"]


class TinyExecutor:
    """Every action ends at its nominal end with the intended outcome; draws a flat grey frame."""

    def __init__(self, grey: int) -> None:
        self.grey = grey
        self.starts: list[str] = []
        self._running: dict[str, ActionStart] = {}

    def reset(self, seed: int | None, facts: tuple[str, ...], starts: dict[str, str]) -> None:
        self._running = {}

    def start(self, start: ActionStart) -> None:
        self._running[start.actor] = start
        self.starts.append(start.action.name)

    def next_end(self) -> float:
        return min((r.nominal_end for r in self._running.values()), default=math.inf)

    def end_of(self, actor: str) -> float:
        r = self._running.get(actor)
        return math.inf if r is None else r.nominal_end

    def advance(self, t: float) -> list[ActionEnd]:
        ended = [ActionEnd(a, r.nominal_end, r.intended) for a in ("robot", "human")
                 if (r := self._running.get(a)) is not None and r.nominal_end <= t]
        for e in ended:
            del self._running[e.actor]
        return ended

    def cut(self, t: float) -> None:
        self._running = {}

    def poses(self) -> dict[str, object]:
        return {}

    def stats(self) -> dict[str, float]:
        return {}

    def close(self) -> None:
        pass

    def render(self, camera: str | None = None) -> np.ndarray:
        return np.full((4, 6, 3), self.grey, dtype=np.uint8)


def make_tiny(compiled: Compiled, settings: ExecutorSettings) -> Executor:
    return TinyExecutor(grey=len(compiled.household.rooms))


@pytest.fixture
def tiny() -> Iterator[str]:
    register_executor("tiny", make_tiny)
    yield "tiny"
    unregister_executor("tiny")


def _timeline(sim: str) -> tuple[list[tuple[str, str, float, float, str]], bool]:
    env = dataplan_env.make("household-v0", tasks=TASKS, sim=sim)
    record = run_episode(env, {"robot": OpenLoopRobot(TASKS), "human": make_human("plan-following")}, seed=0)
    return [(e.actor, e.action, e.start, e.end, e.outcome) for e in record.timeline], record.success


def test_a_registered_executor_runs_an_episode_exactly_as_the_symbolic_one(tiny: str) -> None:
    timeline, success = _timeline(tiny)
    assert success
    assert (timeline, success) == _timeline("symbolic")
    assert len(timeline) >= 4  # a real plan ran, both actors' steps


def test_the_env_builds_the_registered_executor_and_draws_its_frames(tiny: str) -> None:
    env = dataplan_env.make("household-v0", tasks=TASKS, sim=tiny, render_mode="rgb_array")
    env.reset(seed=0)
    executor = env.unwrapped.episode.executor
    assert isinstance(executor, TinyExecutor) and isinstance(executor, Renders)
    assert not isinstance(executor, Records)  # it draws frames but cannot film
    frame = env.render()
    assert frame.shape == (4, 6, 3) and int(frame[0, 0, 0]) == 4  # household-1 has four rooms


def test_unknown_sim_lists_the_registered_names(tiny: str) -> None:
    with pytest.raises(ValueError, match=r"unknown sim 'tnyi'\. Did you mean 'tiny'\?.*mujoco, symbolic, tiny"):
        dataplan_env.make("household-v0", sim="tnyi")
    assert executor_names() == ("symbolic", "mujoco", "tiny")


def test_a_name_is_registered_once_unless_replaced(tiny: str) -> None:
    with pytest.raises(ValueError, match="already registered; pass replace=True"):
        register_executor("tiny", make_tiny)
    register_executor("tiny", make_tiny, replace=True)
    with pytest.raises(TypeError, match="factory must be callable"):
        register_executor("other", "not a factory")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="Registered executors: mujoco, symbolic, tiny"):
        unregister_executor("nope")


def test_built_in_executors_and_their_capabilities() -> None:
    env = dataplan_env.make("household-v0", tasks=TASKS)
    raw = env.unwrapped
    built = make_executor(raw.episode.compiled, raw.config)
    assert type(built) is SymbolicExecutor
    assert not isinstance(built, Renders) and not isinstance(built, Records)
