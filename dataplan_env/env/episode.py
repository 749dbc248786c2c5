"""The symbolic household episode on an event clock: truth, locks, goals, interrupts, reward, termination.

One *cycle* is one event.  At the start of a cycle each actor's mask is computed from the current
state (preconditions hold now, and nothing that :func:`~dataplan_env.symbolic.interference.interferes`
with the other actor's running action; a busy actor may only ``wait``).  Both actors then choose (robot
first), the chosen actions start at the current time ``t`` (if the human's interferes with the robot's
new action, the robot's wins and the human's becomes a wait with a ``conflict`` event), and the clock
jumps to the next completion the executor reports (or interrupt, or ``max_time``; ``wait_s`` if nothing
runs; straight to the next interrupt when nothing runs and every task is done).  Every action ending
then applies its effects (delete, then add; robot before human on ties) unless the executor reports a
failed pick-up, releases its locks, due interrupts fire, and goal tasks are checked.

The bodies and the durations belong to the *executor* (:mod:`dataplan_env.sim`): the episode tells
it what starts, with the cost model's duration and the outcome the human-side outcome model intends,
and applies what it reports.  The symbolic executor ends every action exactly at its nominal end, so
plan-following actors reproduce :func:`dataplan_agent.planning.schedule.schedule`'s schedule to the bit.
Observations and infos are built by :class:`~dataplan_env.env.observer.Observer`.
"""

from __future__ import annotations

import math
from bisect import bisect_left
from collections.abc import Mapping
from typing import Any

import numpy as np

from dataplan_env.env.compiled import AGENTS, Compiled
from dataplan_env.env.config import EnvConfig
from dataplan_env.env.events import Conflict, Event, PickupFailed, Utterance, ended_dict, started_dict
from dataplan_env.env.observer import Observer
from dataplan_env.env.records import Executed, Running, fact_set
from dataplan_env.household import Household
from dataplan_env.plan_channel import SharedPlan
from dataplan_env.sim.base import ActionEnd, ActionStart, Executor, Outcome, ReadsPlan
from dataplan_env.sim.outcomes import OutcomeMismatchError, PickupOutcomes, outcome_disagrees
from dataplan_env.sim.symbolic import SymbolicExecutor
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import goal_for, instance_by_id

OTHER = {"robot": "human", "human": "robot"}
_DONE, _PICKUP_FAILED = Outcome.DONE, Outcome.PICKUP_FAILED
_OUTCOME_NAME = {o: o.value for o in Outcome}  # an enum's .value is a property: looked up once here


class Episode:
    """Symbolic truth, clock, masks, goals and interrupts of one household episode.

    ``compiled.household`` is the household the episode runs in (a scenario's situation applied);
    ``base_household`` the one it was made from (default: the same).
    """

    def __init__(self, compiled: Compiled, config: EnvConfig, executor: Executor | None = None,
                 base_household: Household | None = None):
        self.compiled, self.config = compiled, config
        c = compiled
        h = c.household
        self.household = h
        self.base_household = base_household or h
        self.executor: Executor = executor if executor is not None else SymbolicExecutor()
        for place in config.starts.values():
            h.place(place)  # raises with the valid place names
        self._tasks0 = tuple(instance_by_id(h, t).instance for t in config.tasks)
        self._interrupt_tasks = tuple(tuple(instance_by_id(h, t).instance for t in i.tasks)
                                      for i in config.interrupts)
        self._starts = {a: config.starts.get(a, h.actors[a].start) for a in AGENTS}
        fluents = initial_fluents(h, AGENTS, dict(config.starts))
        index = c.grounding.index
        truth = np.zeros(c.n_facts, dtype=bool)
        truth[[index[f] for f in fluents if f in index]] = True
        goal = goal_for(h, [instance_by_id(h, t) for t in self._tasks0], frozenset(fluents))
        for f in goal.incidents:
            truth[index[f]] = True
        self._truth0, self._goal0 = truth, self._goal_ids(goal)
        self._duration, self._pickup = c.duration.tolist(), c.pickup.tolist()  # Python scalars: cheaper to index
        self._effects, self._action_names = c.effects, tuple(a.name for a in c.actions)
        self._fact_names = c.grounding.facts
        self._true0 = np.flatnonzero(truth).tolist()  # fact ids, ascending
        self._need0 = c.need_for(truth)
        self.truth = truth.copy()
        self.need = self._need0.copy()
        # per fact, its change as (view of self.need, row) segments: updated in place, no write-back
        self._need_change = [tuple((self.need[where], row) for where, row in segments) for segments in c.fact_change]
        self.outcomes = PickupOutcomes(config.pickup_failures, config.pickup_failure_prob, config.pickup_failure_at)
        self._failure_source = config.failure_source
        # per-agent mask buffers for begin_cycle (the hot path): int8 (what observations copy), read as bool
        self._mask8 = {a: np.zeros(1 + c.count[a], dtype=np.int8) for a in AGENTS}
        self._mask_buf = {a: m.view(bool) for a, m in self._mask8.items()}
        self._need_view = {a: self.need[c.offset[a]: c.offset[a] + c.count[a]] for a in AGENTS}
        self._mask_view = {a: self._mask_buf[a][1:] for a in AGENTS}
        self._wait_only8 = {a: np.zeros(1 + c.count[a], dtype=np.int8) for a in AGENTS}
        self._wait_only = {a: m.view(bool) for a, m in self._wait_only8.items()}
        for a in AGENTS:
            self._wait_only8[a][0] = 1
            self._mask8[a][0] = 1  # wait is always legal
        self._mask: dict[str, np.ndarray] = {}
        self._mask_int8: dict[str, np.ndarray] = {}
        self.observer = Observer(self)
        self.shared_plan: SharedPlan | None = None
        self.reset(None)

    # ------------------------------------------------------------------------------ episode
    def reset(self, seed: int | None) -> None:
        self.rng = np.random.default_rng(seed)
        np.copyto(self.truth, self._truth0)  # in place: the per-agent views stay valid
        self._true_ids = list(self._true0)  # the true facts in grounding order, kept by _set
        self._true_names = [self._fact_names[f] for f in self._true0]
        self.changed_facts: list[int] = []  # set by _apply since the cycle began, for the observer
        np.copyto(self.need, self._need0)
        self.t = 0.0
        self.cycle = 0
        self.running: dict[str, Running | None] = {a: None for a in AGENTS}
        self.tasks = self._tasks0
        self._goal = self._goal0
        self._goal_facts = fact_set(self._goal)
        self.completed: tuple[str, ...] = ()
        self.all_done = False
        self.utterance: str | None = None
        self.utterance_slot: int | None = None
        self._next_interrupt = 0
        self.outcomes.reset()
        self.pickup_failures = 0
        self.timeline: list[Executed] = []
        self.history: list[Event] = []  # every event except routine starts and ends
        self.events: tuple[dict[str, Any], ...] = ()  # this cycle's, as info["events"] shows them
        self.goal_time: float | None = None
        self.shared_plan = None
        self._facts_cache: tuple[str, ...] | None = None
        self._goal_dirty = True
        self.executor.reset(seed, self.fluents(), dict(self._starts))
        events: list[dict[str, Any]] = []
        self._fire_interrupts(events)
        self._check_tasks()  # tasks that already hold count as done from the start (no reward)
        if self.all_done and self._next_interrupt >= len(self.config.interrupts):
            self.goal_time = 0.0
        self.events = tuple(events)
        self.observer.reset()
        self._begin_cycle()

    @property
    def human_pickups(self) -> int:
        """Pick-up attempts the human started."""
        return self.outcomes.attempts

    def publish_plan(self, plan: SharedPlan) -> None:
        """The robot's joint plan, for a plan-following human (the only channel between the two)."""
        if not isinstance(plan, SharedPlan):
            raise TypeError(f"publish_plan expects a dataplan_env.plan_channel.SharedPlan, got {type(plan).__name__}")
        self.shared_plan = plan.indexed(self.compiled.names)  # followers read indices, not names
        if isinstance(self.executor, ReadsPlan):  # the robot's body reserves the human's next walk
            self.executor.plan_published(self.shared_plan, self.t)

    def advance(self, choices: Mapping[str, int], notes: tuple[Event, ...] = ()
                ) -> tuple[float, bool, bool]:
        """Start the chosen actions (agent action indices, 0 = wait) and run the clock to the next event.

        Returns the shared reward, whether all goal tasks hold, and whether the episode is truncated.
        The caller has checked legality against :meth:`mask`; ``notes`` are events it adds to this
        cycle (illegal actions turned into waits).
        """
        t = self.t
        self.changed_facts = []
        events: list[dict[str, Any]] = [n.to_dict() for n in notes]  # info["events"], built as it happens
        self.history.extend(notes)
        self._start_chosen(choices, events)
        nxt = self._next_time()
        self.t = nxt
        for ended in self.executor.advance(nxt):
            self._complete(ended, events)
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

    def action_mask(self, agent: str) -> np.ndarray:
        """:meth:`mask` as the int8 array it shares memory with (PettingZoo's mask type); do not modify."""
        return self._mask_int8[agent]

    def observation(self, agent: str) -> dict[str, np.ndarray]:
        """A fresh copy (never aliases the episode's buffers)."""
        return self.observer.observation(agent)

    def info(self, agent: str) -> dict[str, Any]:
        return self.observer.infos[agent]

    def goal_progress(self) -> float:
        """How much of the current goal holds, in [0, 1]: per task, the largest share of true facts among
        the literal sets that meet it, averaged over the tasks (1.0 exactly when every task holds).  The
        potential of the shaped reward of :class:`dataplan_env.wrappers.HouseholdRobotEnv`."""
        truth = self.truth
        shares = [max((float(truth[ids].mean()) if len(ids) else 1.0 for ids in options), default=0.0)
                  for _, options in self._goal]
        return sum(shares) / len(shares) if shares else 1.0

    def fluents(self) -> tuple[str, ...]:
        """The true facts now, as PDDL atoms, in grounding order."""
        if self._facts_cache is None:
            self._facts_cache = tuple(self._true_names)
        return self._facts_cache

    def current_action(self, agent: str) -> str | None:
        r = self.running[agent]
        return None if r is None else self.compiled.actions[r.action].name

    def locked_objects(self, agent: str) -> tuple[str, ...]:
        """Objects ``agent``'s running action holds (empty when idle)."""
        r = self.running[agent]
        return () if r is None else tuple(self.compiled.objects[o] for o in self.compiled.locks[r.action])

    # ------------------------------------------------------------------------------ internals
    def _goal_ids(self, goal: Any) -> tuple[tuple[str, tuple[np.ndarray, ...]], ...]:
        """Per task, the fact-id arrays any one of which meets it (``Goal.accepted_for``); a literal set
        naming a fact this grounding lacks can never hold and is left out."""
        index = self.compiled.grounding.index
        out = []
        for task, _ in goal.per_task:
            options = []
            for literals in goal.accepted_for(task):
                ids = [index.get(f) for f in literals]
                if None not in ids:
                    options.append(np.asarray(ids, dtype=np.intp))
            out.append((task, tuple(options)))
        return tuple(out)

    def _set(self, f: int, value: bool) -> None:
        self._apply(((f, value),))

    def _apply(self, changes: tuple[tuple[int, bool], ...]) -> None:
        """Set each fact ``f`` to ``value`` in turn and update the unsatisfied counts of the actions that
        read it (the masks follow); facts that already have the value are left alone."""
        truth, need_change = self.truth, self._need_change
        true_ids, true_names, changed = self._true_ids, self._true_names, self.changed_facts
        for f, value in changes:
            if truth.item(f) == value:  # a Python bool: comparing the numpy scalar costs 10x more
                continue
            truth[f] = value
            at = bisect_left(true_ids, f)
            if value:
                true_ids.insert(at, f)
                true_names.insert(at, self._fact_names[f])
            else:
                del true_ids[at], true_names[at]
            for view, row in need_change[f]:
                if value:
                    view += row
                else:
                    view -= row
            changed.append(f)
            self._facts_cache = None
            if f in self._goal_facts:
                self._goal_dirty = True

    def _start_chosen(self, choices: Mapping[str, int], events: list[dict[str, Any]]) -> None:
        c, t = self.compiled, self.t
        robot_new, started = -1, False
        for agent in AGENTS:
            k = choices.get(agent, 0)
            if not k:
                continue
            i = c.offset[agent] + k - 1
            if agent == "human" and robot_new >= 0 and c.conflict(robot_new, i):
                ev = Conflict(t, "human", c.actions[i].name, c.actions[robot_new].name)
                events.append(ev.to_dict())
                self.history.append(ev)
                continue
            self._start(agent, i, events)
            started = True
            if agent == "robot":
                robot_new = i
        if not started:
            return
        for agent in AGENTS:  # a start may postpone the other actor's end (yielding)
            r = self.running[agent]
            if r is not None:
                r.end = self.executor.end_of(agent)

    def _start(self, agent: str, i: int, events: list[dict[str, Any]]) -> None:
        t = self.t
        intended = _DONE
        if agent == "human" and self._pickup[i]:
            intended = self.outcomes.draw(self.rng)
        end = t + self._duration[i]
        self.running[agent] = Running(i, t, end, end, intended)
        self.executor.start(ActionStart(agent, self.compiled.actions[i], t, end, intended))
        events.append(started_dict(t, agent, self._action_names[i], end))

    def _next_time(self) -> float:
        nxt = self.executor.next_end()
        interrupts = self.config.interrupts
        pending = self._next_interrupt < len(interrupts)
        if nxt == math.inf:
            # nothing runs: tick, or, when every task is done, jump to the human's next change of mind
            nxt = interrupts[self._next_interrupt].time_s if pending and self.all_done \
                else self.t + self.config.wait_s
        if pending:
            nxt = min(nxt, interrupts[self._next_interrupt].time_s)
        return min(nxt, self.config.max_time)

    def _complete(self, ended: ActionEnd, events: list[dict[str, Any]]) -> None:
        agent = ended.actor
        r = self.running[agent]
        assert r is not None, f"the executor ended an action of idle {agent}"
        name = self._action_names[r.action]
        if outcome_disagrees(ended.outcome, r.intended, self._failure_source):
            raise OutcomeMismatchError(f"{agent} '{name}' ended {ended.outcome.value} in the simulator but the "
                                       f"episode intended {r.intended.value}; pass failure_source='physics' "
                                       "to let the simulator decide")
        if ended.outcome is _PICKUP_FAILED:
            self.pickup_failures += 1
            failed = PickupFailed(self.t, agent, name)
            events.append(failed.to_dict())
            self.history.append(failed)
        else:
            self._apply(self._effects[r.action])  # deletes then adds, net
            events.append(ended_dict(self.t, agent, name))
        self.timeline.append(Executed(agent, name, r.start, ended.end, _OUTCOME_NAME[ended.outcome]))
        self.running[agent] = None

    def _cut_running(self) -> None:
        self.executor.cut(self.t)
        for agent in AGENTS:
            r = self.running[agent]
            if r is not None:
                self.timeline.append(Executed(agent, self.compiled.actions[r.action].name, r.start, self.t, "cut"))
                self.running[agent] = None  # the episode is over: release its locks

    def _fire_interrupts(self, events: list[dict[str, Any]]) -> None:
        interrupts = self.config.interrupts
        while self._next_interrupt < len(interrupts) and interrupts[self._next_interrupt].time_s <= self.t:
            n = self._next_interrupt
            self._next_interrupt += 1
            h = self.household
            instances = [instance_by_id(h, t) for t in self._interrupt_tasks[n]]
            goal = goal_for(h, instances, frozenset(self.fluents()))
            for f in goal.incidents:
                self._set(self.compiled.grounding.index[f], True)
            self.tasks = self._interrupt_tasks[n]
            self._goal = self._goal_ids(goal)
            self._goal_facts = fact_set(self._goal)
            self._goal_dirty = True
            self.utterance, self.utterance_slot = interrupts[n].utterance, n
            events.append(Utterance(self.t, interrupts[n].utterance).to_dict())
            self.history.append(Utterance(self.t, interrupts[n].utterance, self.tasks))  # the record keeps the new tasks

    def _check_tasks(self) -> float:
        truth = self.truth
        newly = 0.0
        all_done = True
        for task, options in self._goal:
            holds = any(bool(truth[ids].all()) for ids in options)
            if holds and task not in self.completed:
                self.completed += (task,)
                newly += 1.0
            all_done = all_done and holds
        self.all_done = all_done
        self._goal_dirty = False
        return newly

    def _begin_cycle(self) -> None:
        running, blocked_slots = self.running, self.compiled.blocked_slots
        for agent in AGENTS:
            if running[agent] is None:
                m = self._mask_buf[agent]
                np.logical_not(self._need_view[agent], out=self._mask_view[agent])  # need == 0, int8: fastest
                ro = running[OTHER[agent]]
                if ro is not None:
                    m[blocked_slots(ro.action, agent)] = False
                self._mask[agent], self._mask_int8[agent] = m, self._mask8[agent]
            else:
                self._mask[agent], self._mask_int8[agent] = self._wait_only[agent], self._wait_only8[agent]
        self.observer.update()

