"""The symbolic household on an event clock: a pure engine, free of PettingZoo and Gymnasium.

One *cycle* is one event.  At the start of a cycle each actor's mask is computed from the current
state (preconditions hold now, no object locked by the other actor, nothing that would change what
the other actor's running action needs or changes; a busy actor may only ``wait``).
Both actors then choose (robot first), the chosen actions start at the current time ``t`` (if the
human's conflicts with the robot's new action, the robot's wins and the human's becomes a wait with
a ``conflict`` event), and the clock jumps to the next completion (or interrupt, or ``max_time``;
``wait_s`` if nothing runs; straight to the next interrupt when nothing runs and every task is
done).  Every action ending then applies its effects (delete, then add; robot
before human on ties) and releases its locks, due interrupts fire, and goal tasks are checked.

Because the state changes only at the end of a cycle, the parallel API is exact, and plan-following
actors reproduce :func:`dataplan_agent.schedule.schedule`'s earliest-start schedule to the bit.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from dataplan_env.env.compiled import AGENTS, Compiled
from dataplan_env.env.config import EnvConfig
from dataplan_env.plan_channel import SharedPlan
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import goal_for, instance_by_id

OTHER = {"robot": "human", "human": "robot"}
_PAIRS = (("robot", "human"), ("human", "robot"))


@dataclass(slots=True)
class Running:
    action: int  # internal action id
    start: float  # [s]
    end: float  # [s]
    fails: bool  # a human pick-up the outcome model decided to fail


@dataclass(frozen=True, slots=True)
class Executed:
    """One action in the episode's timeline."""

    actor: str
    action: str
    start: float  # [s]
    end: float  # [s] (the cut time for an action still running when the episode ended)
    outcome: str  # "done", "pickup_failed" or "cut"

    def as_dict(self) -> dict[str, Any]:
        return {"actor": self.actor, "action": self.action, "start": self.start, "end": self.end,
                "outcome": self.outcome}


class Engine:
    """State, clock, masks, observations and infos of one household episode."""

    def __init__(self, compiled: Compiled, config: EnvConfig):
        self.compiled, self.config = compiled, config
        c = compiled
        h = c.household
        self.household = h
        for place in config.starts.values():
            h.place(place)  # raises with the valid place names
        self._tasks0 = tuple(instance_by_id(h, t).instance for t in config.tasks)
        self._interrupt_tasks = tuple(tuple(instance_by_id(h, t).instance for t in i.tasks)
                                      for i in config.interrupts)
        fluents = initial_fluents(h, AGENTS, dict(config.starts))
        index = c.grounding.index
        truth = np.zeros(c.n_facts, dtype=bool)
        truth[[index[f] for f in fluents if f in index]] = True
        goal = goal_for(h, [instance_by_id(h, t) for t in self._tasks0], frozenset(fluents))
        for f in goal.incidents:
            truth[index[f]] = True
        self._truth0, self._goal0 = truth, self._goal_ids(goal)
        self._need0 = c.need_for(truth)

        # observation layout
        n_facts, n_schemas = c.n_facts, len(c.schemas)
        self.i_time, self.i_busy, self.i_remaining = n_facts, n_facts + 1, n_facts + 2
        self.i_other = n_facts + 3
        self.i_other_remaining = self.i_other + n_schemas
        self.i_utterance = self.i_other_remaining + 1
        self.obs_size = self.i_utterance + len(config.interrupts)
        self._obs = {a: np.zeros(self.obs_size, dtype=np.float32) for a in AGENTS}
        self._mask_buf = {a: np.zeros(1 + c.count[a], dtype=bool) for a in AGENTS}
        self.truth = truth.copy()
        self.need = self._need0.copy()
        # per-agent views and tables for _begin_cycle (the hot path)
        self._need_view = {a: self.need[c.offset[a]: c.offset[a] + c.count[a]] for a in AGENTS}
        self._mask_view = {a: self._mask_buf[a][1:] for a in AGENTS}
        self._lock_masks = {a: tuple(u + 1 for u in c.lock_users[a]) for a in AGENTS}
        self._action_names = tuple(a.name for a in c.actions)
        self._mask: dict[str, np.ndarray] = {}
        self._wait_only = {a: np.zeros(1 + c.count[a], dtype=bool) for a in AGENTS}
        for a in AGENTS:
            self._wait_only[a][0] = True
            self._mask_buf[a][0] = True  # wait is always legal
        self.shared_plan: SharedPlan | None = None
        self.reset(None)

    # ------------------------------------------------------------------------------ episode
    def reset(self, seed: int | None) -> None:
        self.rng = np.random.default_rng(seed)
        np.copyto(self.truth, self._truth0)  # in place: the per-agent views below stay valid
        np.copyto(self.need, self._need0)
        self.t = 0.0
        self.cycle = 0
        self.running: dict[str, Running | None] = {a: None for a in AGENTS}
        self.tasks = self._tasks0
        self._goal = self._goal0
        self._goal_facts = _fact_set(self._goal)
        self.completed: tuple[str, ...] = ()
        self.all_done = False
        self.utterance: str | None = None
        self._next_interrupt = 0
        self._failures_left = self.config.pickup_failures
        self.human_pickups = 0
        self.pickup_failures = 0
        self.timeline: list[Executed] = []
        self.history: list[dict[str, Any]] = []  # every event except routine starts and ends
        self.events: tuple[dict[str, Any], ...] = ()
        self.goal_time: float | None = None
        self.shared_plan = None
        self._facts_cache: tuple[str, ...] | None = None
        self._goal_dirty = True
        for o in self._obs.values():
            o[:] = 0.0
            o[: self.compiled.n_facts] = self.truth
        events: list[dict[str, Any]] = []
        self._fire_interrupts(events)
        self._check_tasks()  # tasks that already hold count as done from the start (no reward)
        if self.all_done and self._next_interrupt >= len(self.config.interrupts):
            self.goal_time = 0.0
        self.events = tuple(events)
        self._begin_cycle()

    def publish_plan(self, plan: SharedPlan) -> None:
        """The robot's joint plan, for a plan-following human (the only channel between the two)."""
        if not isinstance(plan, SharedPlan):
            raise TypeError(f"publish_plan expects a dataplan_env.plan_channel.SharedPlan, got {type(plan).__name__}")
        self.shared_plan = plan

    def advance(self, choices: Mapping[str, int], notes: tuple[dict[str, Any], ...] = ()
                ) -> tuple[float, bool, bool]:
        """Start the chosen actions (agent action indices, 0 = wait) and run the clock to the next event.

        Returns the shared reward, whether all goal tasks hold, and whether the episode is truncated.
        The caller has checked legality against :meth:`mask`; ``notes`` are events it adds to this
        cycle (illegal actions turned into waits).
        """
        c, t = self.compiled, self.t
        events: list[dict[str, Any]] = list(notes)
        self.history.extend(notes)
        robot_new = -1
        for agent in AGENTS:
            k = choices.get(agent, 0)
            if not k:
                continue
            i = c.offset[agent] + k - 1
            if agent == "human" and robot_new >= 0 and c.conflict(robot_new, i):
                ev = {"type": "conflict", "time": t, "actor": "human", "action": c.actions[i].name,
                      "with": c.actions[robot_new].name}
                events.append(ev)
                self.history.append(ev)
                continue
            self._start(agent, i, events)
            if agent == "robot":
                robot_new = i

        nxt = np.inf
        for r in self.running.values():
            if r is not None and r.end < nxt:
                nxt = r.end
        pending = self._next_interrupt < len(self.config.interrupts)
        if nxt == np.inf:
            # nothing runs: tick, or, when every task is done, jump to the human's next change of mind
            nxt = self.config.interrupts[self._next_interrupt].time_s if pending and self.all_done \
                else t + self.config.wait_s
        if pending:
            nxt = min(nxt, self.config.interrupts[self._next_interrupt].time_s)
        nxt = min(nxt, self.config.max_time)
        self.t = nxt
        for agent in AGENTS:
            r = self.running[agent]
            if r is not None and r.end <= nxt:
                self._complete(agent, r, events)
        self._fire_interrupts(events)

        reward = -self.config.time_cost * (nxt - t)
        if self._goal_dirty:
            reward += self._check_tasks()
        self.cycle += 1
        # the episode ends when the human's tasks are done and the human will not change them again
        terminated = self.all_done and self._next_interrupt >= len(self.config.interrupts)
        truncated = not terminated and (nxt >= self.config.max_time or (
            self.config.max_cycles is not None and self.cycle >= self.config.max_cycles))
        if terminated and self.goal_time is None:
            self.goal_time = nxt
        if terminated or truncated:
            self._cut_running()
        self.events = tuple(events)
        self._begin_cycle()
        return reward, terminated, truncated

    # ------------------------------------------------------------------------------ queries
    def mask(self, agent: str) -> np.ndarray:
        """The agent's legal actions this cycle as a bool array (index 0 = wait); do not modify."""
        return self._mask[agent]

    def observation(self, agent: str) -> dict[str, np.ndarray]:
        """A fresh copy (never aliases the engine's buffers)."""
        return {"observation": self._obs[agent].copy(), "action_mask": self._mask[agent].view(np.int8).copy()}

    def info(self, agent: str) -> dict[str, Any]:
        return self._infos[agent]

    def fluents(self) -> tuple[str, ...]:
        """The true facts now, as PDDL atoms, in grounding order."""
        if self._facts_cache is None:
            self._facts_cache = tuple(self.compiled.fact_names[self.truth])
        return self._facts_cache

    def current_action(self, agent: str) -> str | None:
        r = self.running[agent]
        return None if r is None else self.compiled.actions[r.action].name

    def locked_objects(self, agent: str) -> tuple[str, ...]:
        """Objects ``agent``'s running action holds (empty when idle)."""
        r = self.running[agent]
        return () if r is None else tuple(self.compiled.objects[o] for o in self.compiled.locks[r.action])

    # ------------------------------------------------------------------------------ internals
    def _goal_ids(self, goal: Any) -> tuple[tuple[str, np.ndarray | None], ...]:
        index = self.compiled.grounding.index
        out = []
        for task, literals in goal.per_task:
            ids = [index.get(f) for f in literals]
            out.append((task, None if None in ids else np.asarray(ids, dtype=np.intp)))
        return tuple(out)

    def _set(self, f: int, value: bool) -> None:
        if self.truth[f] == value:
            return
        self.truth[f] = value
        pos, neg = self.compiled.pos_users[f], self.compiled.neg_users[f]
        step = -1 if value else 1
        if pos.size:
            self.need[pos] += step
        if neg.size:
            self.need[neg] -= step
        self._obs["robot"][f] = self._obs["human"][f] = value
        self._facts_cache = None
        if f in self._goal_facts:
            self._goal_dirty = True

    def _start(self, agent: str, i: int, events: list[dict[str, Any]]) -> None:
        c = self.compiled
        fails = False
        if agent == "human" and c.pickup[i]:
            self.human_pickups += 1
            if self._failures_left > 0:
                self._failures_left -= 1
                fails = True
            elif self.human_pickups in self.config.pickup_failure_at:
                fails = True
            elif self.config.pickup_failure_prob > 0.0:
                fails = bool(self.rng.random() < self.config.pickup_failure_prob)
        end = self.t + float(c.duration[i])
        self.running[agent] = Running(i, self.t, end, fails)
        events.append({"type": "start", "time": self.t, "actor": agent, "action": c.actions[i].name, "end": end})
        self._obs[OTHER[agent]][self.i_other + c.schema_id[i]] = 1.0

    def _complete(self, agent: str, r: Running, events: list[dict[str, Any]]) -> None:
        c = self.compiled
        i = r.action
        name = c.actions[i].name
        if r.fails:
            self.pickup_failures += 1
            ev = {"type": "pickup_failed", "time": self.t, "actor": agent, "action": name}
            events.append(ev)
            self.history.append(ev)
            outcome = "pickup_failed"
        else:
            for f in c.deletes[i]:
                self._set(f, False)
            for f in c.adds[i]:
                self._set(f, True)
            events.append({"type": "end", "time": self.t, "actor": agent, "action": name})
            outcome = "done"
        self.timeline.append(Executed(agent, name, r.start, r.end, outcome))
        self.running[agent] = None
        self._obs[OTHER[agent]][self.i_other + c.schema_id[i]] = 0.0

    def _cut_running(self) -> None:
        for agent in AGENTS:
            r = self.running[agent]
            if r is not None:
                self.timeline.append(Executed(agent, self.compiled.actions[r.action].name, r.start, self.t, "cut"))
                self.running[agent] = None  # the episode is over: release its locks
                self._obs[OTHER[agent]][self.i_other + self.compiled.schema_id[r.action]] = 0.0

    def _fire_interrupts(self, events: list[dict[str, Any]]) -> None:
        interrupts = self.config.interrupts
        while self._next_interrupt < len(interrupts) and interrupts[self._next_interrupt].time_s <= self.t:
            n = self._next_interrupt
            self._next_interrupt += 1
            interrupt = interrupts[n]
            h = self.household
            instances = [instance_by_id(h, t) for t in self._interrupt_tasks[n]]
            goal = goal_for(h, instances, frozenset(self.fluents()))
            for f in goal.incidents:
                self._set(self.compiled.grounding.index[f], True)
            self.tasks = self._interrupt_tasks[n]
            self._goal = self._goal_ids(goal)
            self._goal_facts = _fact_set(self._goal)
            self._goal_dirty = True
            self.utterance = interrupt.utterance
            for o in self._obs.values():
                o[self.i_utterance: self.obs_size] = 0.0
                o[self.i_utterance + n] = 1.0
            ev = {"type": "utterance", "time": self.t, "text": interrupt.utterance}
            events.append(ev)
            self.history.append(dict(ev, tasks=list(self.tasks)))  # the record keeps the new tasks

    def _check_tasks(self) -> float:
        truth = self.truth
        newly = 0.0
        all_done = True
        for task, ids in self._goal:
            holds = ids is not None and bool(truth[ids].all())
            if holds and task not in self.completed:
                self.completed += (task,)
                newly += 1.0
            all_done = all_done and holds
        self.all_done = all_done
        self._goal_dirty = False
        return newly

    def _begin_cycle(self) -> None:
        t, running, locks = self.t, self.running, self.compiled.locks
        time_feature = min(t / self.config.max_time, 1.0)
        current: dict[str, str | None] = {}
        for agent, other in _PAIRS:
            o = self._obs[agent]
            o[self.i_time] = time_feature
            r, ro = running[agent], running[other]
            if r is None:
                current[agent] = None
                o[self.i_busy] = 0.0
                o[self.i_remaining] = 0.0
                m = self._mask_buf[agent]
                np.equal(self._need_view[agent], 0, out=self._mask_view[agent])
                if ro is not None:
                    users = self._lock_masks[agent]
                    for obj in locks[ro.action]:
                        m[users[obj]] = False
                    m[self.compiled.interference(ro.action, agent) + 1] = False
                self._mask[agent] = m
            else:
                current[agent] = self._action_names[r.action]
                o[self.i_busy] = 1.0
                o[self.i_remaining] = (r.end - t) / (r.end - r.start)
                self._mask[agent] = self._wait_only[agent]
            o[self.i_other_remaining] = 0.0 if ro is None else (ro.end - t) / (ro.end - ro.start)
        facts = self.fluents()
        base = {"time": t, "cycle": self.cycle, "facts": facts, "completed_tasks": self.completed,
                "current_actions": current, "events": self.events, "utterance": self.utterance}
        self._infos = {"robot": base,
                       "human": dict(base, current_actions=dict(current), tasks=self.tasks)}


def _fact_set(goal: tuple[tuple[str, np.ndarray | None], ...]) -> frozenset[int]:
    """The fact ids the goal's literals mention (a change to any other fact cannot complete a task)."""
    return frozenset(int(f) for _, ids in goal if ids is not None for f in ids)
