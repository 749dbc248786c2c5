"""The simulator seam: the episode drives any executor, and handles one that ends actions late or
reports an outcome of its own."""

from __future__ import annotations

import math

import pytest

import dataplan_env
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.env.episode import OutcomeMismatchError
from dataplan_env.env.runner import run_episode
from dataplan_env.humans import make_human
from dataplan_env.sim import ActionEnd, ActionStart, Executor, Outcome
from dataplan_env.sim.symbolic import SymbolicExecutor

TASKS = ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"]


class YieldingExecutor(SymbolicExecutor):
    """Every robot move takes ``extra`` seconds longer than its nominal duration (a robot that yields)."""

    def __init__(self, extra: float):
        super().__init__()
        self.extra = extra
        self.ends: dict[str, float] = {}

    def start(self, start: ActionStart) -> None:
        super().start(start)
        late = start.actor == "robot" and start.action.schema == "move"
        self.ends[start.actor] = start.nominal_end + (self.extra if late else 0.0)

    def next_end(self) -> float:
        return min((self.ends[a] for a, r in self._running.items() if r is not None), default=math.inf)

    def end_of(self, actor: str) -> float:
        return self.ends[actor] if self._running[actor] is not None else math.inf

    def advance(self, t: float) -> list[ActionEnd]:
        out = []
        for actor in ("robot", "human"):
            r = self._running[actor]
            if r is not None and self.ends[actor] <= t:
                out.append(ActionEnd(actor, self.ends[actor], r.intended, self.ends[actor] - r.nominal_end))
                self._running[actor] = None
        return out


class LyingExecutor(SymbolicExecutor):
    """Reports every human pick-up as failed, whatever the episode intended."""

    def advance(self, t: float) -> list[ActionEnd]:
        ends = super().advance(t)
        return [ActionEnd(e.actor, e.end, Outcome.PICKUP_FAILED) if e.actor == "human" and e.outcome is Outcome.DONE
                and "pick" in self.last.get(e.actor, "") else e for e in ends]

    def start(self, start: ActionStart) -> None:
        super().start(start)
        self.last = {**getattr(self, "last", {}), start.actor: start.action.schema}


def _episode(executor: Executor | None = None, tasks: list[str] = TASKS):
    env = dataplan_env.make("household-v0", tasks=tasks, setting="AFHS")
    if executor is not None:
        env.unwrapped.episode.executor = executor
    robot = OpenLoopRobot(tasks, alias="lama-first")  # the same plan in both runs
    return env, run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)


def test_the_symbolic_executor_satisfies_the_protocol() -> None:
    assert isinstance(SymbolicExecutor(), Executor)


def test_an_executor_that_ends_actions_late_is_followed_by_the_episode() -> None:
    # the juice alone: with two hands the robot serves it by itself, so its moves are the critical path
    _, nominal = _episode(tasks=["serve_drink/juice"])
    env, late = _episode(YieldingExecutor(extra=2.0), tasks=["serve_drink/juice"])
    assert nominal.success and late.success
    robot_moves = [e for e in late.timeline if e.actor == "robot" and e.action.startswith("move")]
    assert robot_moves
    c = env.unwrapped.episode.compiled
    for e in robot_moves:  # each lasted exactly its duration plus the yield
        k = c.names["robot"][e.action]
        assert e.end - e.start == pytest.approx(float(c.duration[c.internal("robot", k)]) + 2.0)
    assert late.makespan is not None and nominal.makespan is not None
    assert late.makespan >= nominal.makespan + 2.0  # at least one move sits on the critical path
    assert [e.action for e in late.timeline] != [] and {e.action for e in late.timeline} == \
        {e.action for e in nominal.timeline}  # same actions, later


def test_time_remaining_is_measured_against_the_postponed_end() -> None:
    env = dataplan_env.make("household-v0", tasks=TASKS, setting="AFHS")
    env.unwrapped.episode.executor = YieldingExecutor(extra=10.0)
    env.reset(seed=0)
    raw = env.unwrapped
    env.step(raw.action_index("robot", "move robot charging_point fridge"))
    mask = raw.observe("human")["action_mask"]
    shortest = min((k for k in range(1, len(mask)) if mask[k]), key=raw.view("human").duration)
    env.step(shortest)  # the human's short action ends first: the robot is still moving then
    obs = raw.observe("robot")["observation"]
    r = raw.episode.running["robot"]
    assert r is not None and r.end == pytest.approx(r.nominal_end + 10.0)
    layout = raw.observation_layout()
    assert obs[layout["remaining"]] == pytest.approx((r.end - raw.episode.t) / (r.end - r.start), rel=1e-5)


def test_an_outcome_the_episode_did_not_intend_raises() -> None:
    with pytest.raises(OutcomeMismatchError, match="failure_source='physics'"):
        _episode(LyingExecutor())
