"""The closed-loop DaTAPlan robot: anticipate -> plan jointly -> execute -> monitor -> replan / re-anticipate.

:class:`DaTAPlanRobot` is a policy for the ``"robot"`` agent (the two-method protocol of
:mod:`dataplan_env.humans.base`: ``reset(rng, env_view)`` and ``act(observation, info)``).

1. **At reset** it asks its anticipator for the human's next ``k`` tasks, plans jointly for them with
   :func:`~dataplan_agent.planning.plan_joint` from the env's current state, publishes the joint plan
   (revision 0) on the shared-plan channel (the expected human actions) and follows its own part, each
   step once its predecessors have ended, exactly like :class:`~dataplan_agent.policies.open_loop.OpenLoopRobot`.

   The anticipation prompt: with ``scenario=`` (the id the env was made with, which the env view does not
   expose) it is the scenario's context (:func:`~dataplan_agent.anticipation.prompts.scenario_context`;
   for a preference-change scenario the anticipation scenario it interrupts: the utterance comes later);
   otherwise ``context=`` if given, else :func:`~dataplan_agent.anticipation.prompts.context_from_state`
   of the env's current state (with ``time_of_day`` / ``description`` if given).

2. **Monitoring** (``adapt=True``).  Every cycle it reads ``info["events"]`` against the published plan's
   human part: a ``pickup_failed`` of a human step of the plan, or the human starting an action that is
   not its next planned step, is a *deviation*.  The robot then stops starting new steps and, at the first
   cycle when **both actors are idle**, replans jointly from the current state for the same anticipated
   tasks and publishes the plan with the next revision (a plan-following human restarts from its first
   step).  Why wait: effects apply when an action ends and the objects it touches stay locked until then,
   so only when nothing runs is the observed state the state the next plan starts from.  The wait is
   bounded: after ``max_wait_s`` of episode time it replans anyway, from the state the running actions
   will leave (their effects applied); steps on objects still locked wait for the env's mask.

3. **Preference change** (``adapt=True``).  On an ``utterance`` event it re-anticipates: the same context
   with the utterance (:meth:`~dataplan_agent.anticipation.prompts.AnticipationContext.with_utterance`),
   the current state's facts and the time of day advanced by the episode's clock; the new tasks replace
   the anticipated ones and the robot replans for them at the next both-idle cycle.

4. **Wrong anticipation** (``adapt=True``; :mod:`dataplan_agent.policies.evidence`).  A task of the robot's that is
   achieved without counting among the completed goal tasks is dropped and its variant tried (vacuum
   instead of mop); a completed task it did not anticipate, or an idle, finished plan while the episode
   goes on, makes it re-anticipate (the completed tasks as ``just_done``, skipping those done or shown
   wrong) and replan (reason ``wrong_anticipation``), at most ``max_reanticipations`` times per utterance.

5. **A human who does not take part** (``adapt=True``).  When nothing runs, the human's part of the
   plan is not finished and the human has started nothing for ``human_idle_s`` of episode time, the
   human is not following the plan (a human doing its own tasks may be stuck, for instance on an item
   the robot holds, while the robot waits for its planned steps: nobody would act again).  The robot
   replans (reason ``human_idle``) for itself alone: all the anticipated tasks, else those it can do
   alone, else putting down what it holds (the human may need it); jointly if none of these has a plan.
   The new plan changes the state, so a human planning for itself can plan again.

6. ``adapt=False`` is the paper's non-adaptive baseline: steps 2 to 5 are off, so the robot keeps
   executing its original plan (open loop, like :class:`~dataplan_agent.policies.open_loop.OpenLoopRobot` with
   anticipated tasks): after a human deviation it keeps waiting for the steps it expects, and it never
   hears an utterance.

7. :attr:`DaTAPlanRobot.record` is a frozen :class:`PolicyRecord` for benchmarks: the anticipated tasks,
   every anticipation and every (re)plan with its episode time, reason and planning time, and the totals.
   A plan that is not found (unsolvable, timeout) leaves the robot waiting; the record keeps its status.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from dataplan_agent.anticipation.base import Anticipator
from dataplan_agent.fast_downward.aliases import POLICY_BUDGET_S
from dataplan_agent.fast_downward.driver import Alias
from dataplan_agent.policies import evidence
from dataplan_agent.policies.record import REASONS, AnticipationRecord, PlanRecord, PolicyRecord
from dataplan_env.constants import ACTORS
from dataplan_env.env.events import ActionEnded, ActionStarted, PickupFailed, Utterance, events_of
from dataplan_env.env.view import EnvView
from dataplan_env.humans.plan_following import PlanFollowingHuman, PlanTracker
from dataplan_env.plan_channel import SharedPlan
from dataplan_env.symbolic.facts import hands_empty
from dataplan_env.symbolic.pickups import is_pickup
from dataplan_env.tasks import Goal

__all__ = ["REASONS", "AnticipationRecord", "DaTAPlanRobot", "PlanRecord", "PolicyRecord"]


def _advance_clock(time_of_day: str, seconds: float) -> str:
    """``"HH:MM"`` plus ``seconds`` (wrapping at midnight); ``""`` or a malformed time stays as it is."""
    try:
        hours, minutes = (int(x) for x in time_of_day.split(":"))
    except ValueError:
        return time_of_day
    total = (hours * 60 + minutes + int(seconds // 60)) % (24 * 60)
    return f"{total // 60:02d}:{total % 60:02d}"


class DaTAPlanRobot:
    """The DaTAPlan robot policy (see the module docstring).

    Args:
        anticipator: anything with ``anticipate(prompt, k)`` (``make_anticipator(household, "offline")``).
        k: how many tasks to anticipate.
        scenario: the scenario id the env was made with, for the anticipation context.
        context: an :class:`~dataplan_agent.anticipation.prompts.AnticipationContext` to use instead.
        time_of_day, description: for a context built from the env's state (no scenario, no context).
        prompting: ``"few-shot"`` or ``"cot"``.
        actors: ``("robot", "human")`` (joint) or ``("robot",)`` (no collaboration).
        alias, time_limit_s, budget_s, objective: passed to :func:`~dataplan_agent.planning.plan_joint`
            (``budget_s`` in the search's CPU seconds, :data:`POLICY_BUDGET_S`); the setting is the env's.
        adapt: monitor and replan / re-anticipate (``False``: the non-adaptive baseline).
        planner: replaces ``plan_joint`` (same keywords), e.g. for tests.
        max_wait_s: the longest a pending replan waits for both actors to be idle [s of episode time].
        max_reanticipations: re-anticipations on evidence of a wrong anticipation, per utterance phase.
        human_idle_s: how long both actors may stand idle with the human's planned steps not done before
            the robot stops counting on the human [s of episode time].
    """

    name = "dataplan"

    def __init__(self, anticipator: Anticipator, *, k: int = 4, scenario: str | None = None, context: Any = None,
                 time_of_day: str = "", description: str = "", prompting: str = "few-shot",
                 actors: Sequence[str] = ACTORS, alias: Alias = "lama", time_limit_s: float = 10.0,
                 budget_s: float = POLICY_BUDGET_S, objective: str = "cost", adapt: bool = True,
                 planner: Callable[..., Any] | None = None, max_wait_s: float = 300.0, max_reanticipations: int = 12,
                 human_idle_s: float = 120.0):
        if not isinstance(anticipator, Anticipator):
            raise TypeError(f"anticipator must have anticipate(prompt, k), got {anticipator!r}")
        if not isinstance(k, int) or k < 1:
            raise ValueError(f"k must be a positive integer, got {k!r}")
        self.anticipator, self.k = anticipator, k
        self.scenario, self.context = scenario, context
        self.time_of_day, self.description, self.prompting = time_of_day, description, prompting
        self.actors = tuple(actors)
        self.alias, self.time_limit_s, self.budget_s, self.objective = alias, time_limit_s, budget_s, objective
        if not (isinstance(max_wait_s, int | float) and max_wait_s >= 0):
            raise ValueError(f"max_wait_s must be a number of seconds >= 0, got {max_wait_s!r}")
        if not isinstance(max_reanticipations, int) or max_reanticipations < 0:
            raise ValueError(f"max_reanticipations must be an integer >= 0, got {max_reanticipations!r}")
        if not (isinstance(human_idle_s, int | float) and human_idle_s > 0):
            raise ValueError(f"human_idle_s must be a number of seconds > 0, got {human_idle_s!r}")
        self.adapt, self.max_wait_s, self.max_reanticipations = adapt, float(max_wait_s), max_reanticipations
        self.human_idle_s = float(human_idle_s)
        self._planner = planner
        self.plan: Any = None  # the last JointPlan
        self.tasks: tuple[str, ...] = ()  # the anticipated tasks the robot currently plans for
        self._reset_state()

    def _reset_state(self) -> None:
        self._view: Any = None
        self._rng = np.random.default_rng(0)
        self._base_context: Any = None
        self._follower: PlanFollowingHuman | None = None
        self._human: PlanTracker | None = None  # the monitor's view of the human part of the plan
        self._human_running: str | None = None
        self._revision = -1
        self._pending: str | None = None  # the reason of a pending replan
        self._pending_since = 0.0  # [s] episode time the pending replan was first wanted
        self._utterance: str | None = None  # the last utterance heard (the current phase)
        self._excluded: set[str] = set()  # tasks done or shown wrong in this phase
        self._variants: set[str] = set()  # variants of missed tasks tried in this phase
        self._literals: dict[str, tuple[str, ...]] = {}  # task -> the goal literals it was planned with
        self._reanticipations = 0  # in this phase
        self._completed: frozenset[str] | None = None  # goal tasks seen completed
        self._surprises: set[str] = set()  # completed goal tasks that were not anticipated, not yet acted on
        self._idle_cycles = 0  # consecutive cycles with the plan done and nothing running
        self._stalled_since: float | None = None  # [s] since when both actors are seen idle, the human's part not done
        self._solo = False  # the next replan is for the robot alone (the human did not take part)
        self._cycle = -1
        self._anticipated: tuple[str, ...] = ()
        self._anticipations: list[AnticipationRecord] = []
        self._plans: list[PlanRecord] = []
        self._deviations = 0

    # ----------------------------------------------------------------------------------- protocol
    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        self._reset_state()
        self._rng, self._view = rng, env_view
        self._base_context = self._initial_context(env_view)
        self.tasks = self._anticipate(0.0, None)
        self._anticipated = self.tasks
        self._replan(0.0, "initial", None)

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        if self.adapt and info["cycle"] != self._cycle:
            self._cycle = info["cycle"]
            self._monitor(info)
        if self._pending is not None:
            current = info["current_actions"]
            busy = current["robot"] is not None or current.get("human") is not None
            if busy and float(info["time"]) - self._pending_since < self.max_wait_s:
                return 0  # start nothing new; replan once nothing runs (see the module docstring)
            state = evidence.state_after(self._view.household, self._view.fluents(), current.values()) if busy else None
            self._replan(float(info["time"]), self._pending, info, state)
        return 0 if self._follower is None else int(self._follower.act(observation, info))

    # ----------------------------------------------------------------------------------- results
    @property
    def record(self) -> PolicyRecord:
        return PolicyRecord(self._anticipated, self.tasks, tuple(self._anticipations), tuple(self._plans),
                            self._deviations)

    @property
    def revision(self) -> int:
        """The revision of the last plan computed (-1 before any)."""
        return self._revision

    replans = property(lambda self: self.record.n_replans, doc="How many replans so far.")

    @property
    def tracker(self) -> PlanTracker | None:
        return None if self._follower is None else self._follower.tracker

    # ----------------------------------------------------------------------------------- anticipation
    def _initial_context(self, env_view: EnvView) -> Any:
        from dataplan_agent.anticipation import context_from_state, scenario_context

        if self.context is not None:
            return self.context
        scenario = self.scenario or getattr(env_view, "scenario", None)
        if scenario:
            base = env_view.base_household  # scenario_context applies the situation itself
            # a preference change starts in its predecessor; its utterance comes later, as an interrupt
            return scenario_context(base, base.opening_scenario(scenario).id)
        return context_from_state(env_view.household, frozenset(env_view.fluents()), time_of_day=self.time_of_day,
                                  description=self.description)

    def _anticipate(self, now: float, utterance: str | None, *, just_done: Sequence[str] = (),
                    exclude: Sequence[str] = (), wanted: int | None = None) -> tuple[str, ...]:
        """Ask for ``wanted`` (default ``k``) tasks, plus as many as ``exclude`` holds (dropped after)."""
        from dataplan_agent.anticipation import build_prompt

        context = self._base_context
        if utterance is not None:  # the re-anticipation path: the context plus what was said, as of now
            context = context.with_utterance(utterance, time_of_day=_advance_clock(context.time_of_day, now) or None)
        if utterance is not None or just_done:
            context = replace(context, fluents=frozenset(self._view.fluents()),
                              just_done=tuple(just_done) or context.just_done)
        wanted = wanted or self.k
        k = wanted + min(len(exclude), 3 * self.k)
        t0 = time.perf_counter()
        result = self.anticipator.anticipate(build_prompt(context, prompting=self.prompting, k=k), k)
        tasks = tuple(t.instance for t in result.tasks if t.instance not in exclude)[:wanted] \
            if result.usable else ()
        self._anticipations.append(AnticipationRecord(now, utterance, tasks, result.status.value,
                                                      round(time.perf_counter() - t0, 6)))
        return tasks

    # ----------------------------------------------------------------------------------- planning
    def _replan(self, now: float, reason: str, info: dict[str, Any] | None,
                state: frozenset[str] | None = None) -> None:
        from dataplan_agent.planning import plan_joint

        self._pending = None
        self._follower, self._human = None, None
        self._stalled_since = None
        t0 = time.perf_counter()
        planner = self._planner or plan_joint
        view = self._view
        start = view.fluents() if state is None else state

        def solve(tasks: tuple[str, ...], actors: Sequence[str], goal: Goal | None = None) -> Any:
            return planner(view.household, tasks, actors=actors, setting=view.setting, state=start,
                           alias=self.alias, time_limit_s=self.time_limit_s, budget_s=self.budget_s,
                           budget_clock="cpu", objective=self.objective,
                           goal=goal or evidence.kept_goal(self._literals, tasks))  # the objects first planned with

        solo, self._solo = self._solo and "robot" in self.actors and len(self.actors) > 1, False
        while self.tasks:  # a goal the house cannot pose (no free plate for a 4th dish) drops the last task
            try:
                self.plan = self._solo_plan(solve, frozenset(start)) if solo else None
                if self.plan is None:
                    self.plan = solve(self.tasks, self.actors)
                break
            except ValueError:
                self.tasks = self.tasks[:-1]
        if not self.tasks:  # nothing anticipated (or posable): nothing to plan for, the old plan is void
            self.plan = None
            self._withdraw()
            return
        elapsed = time.perf_counter() - t0
        self._revision += 1
        # a solo plan may cover fewer tasks, or none (putting down what the robot holds)
        planned = tuple(t for t, _ in self.plan.goal.per_task) if self.plan.solved else self.tasks
        self._plans.append(PlanRecord(now, reason, self._revision, planned, self.plan.status.value,
                                      self.plan.length, self.plan.makespan, self.plan.cost_s, round(elapsed, 6)))
        if not self.plan.solved:
            self._withdraw(bump=False)  # this revision number is the failed plan's
            return
        self._literals.update(dict(self.plan.goal.per_task))
        shared: SharedPlan = self.plan.shared_plan(self._revision)
        if "human" in self.actors:
            view.publish_plan(shared)
        self._follower = PlanFollowingHuman(plan=shared, retry_failed_pickups=False)
        self._follower.reset(self._rng, view)
        self._human = PlanTracker(shared, "human")
        self._human_running = None  # the follower skips this cycle's events itself (they led to the plan)

    def _solo_plan(self, solve: Callable[..., Any], state: frozenset[str]) -> Any:
        """The human is not taking part: the robot's plan alone for the anticipated tasks, or for those it
        can do alone, or else to put down what it holds (the human may need it); ``None`` if none is."""
        plan = solve(self.tasks, ("robot",))
        if plan.solved:
            return plan
        if len(self.tasks) > 1:  # those it can do alone
            doable = tuple(t for t in self.tasks if solve((t,), ("robot",)).solved)
            plan = solve(doable, ("robot",)) if doable else plan
            if plan.solved:
                return plan
        empty = hands_empty("robot")
        if empty in state:
            return None
        plan = solve(self.tasks, ("robot",), Goal((empty,)))
        return plan if plan.solved else None

    def _withdraw(self, bump: bool = True) -> None:
        """Publish an empty revision so that a plan-following human stops following a stale plan."""
        self._revision += bump
        if "human" in self.actors and self._view is not None:
            self._view.publish_plan(SharedPlan((), self._revision))

    # ----------------------------------------------------------------------------------- monitoring
    def _monitor(self, info: dict[str, Any]) -> None:
        now = float(info["time"])
        for ev in events_of(info):
            if isinstance(ev, Utterance):
                self._utterance, self._excluded, self._variants = ev.text, set(), set()
                self._reanticipations = 0
                self.tasks = self._anticipate(now, self._utterance)
                self._want_replan("utterance", now, replace_reason=True)
                continue
            if ev.actor != "human" or self._human is None:
                continue
            tracker = self._human
            if isinstance(ev, ActionStarted):
                expected = tracker.next_step()
                if self._human_running is None and (expected is None or expected.action != ev.action):
                    self._deviation("unexpected_action", now)
                self._human_running = ev.action
            elif isinstance(ev, ActionEnded):
                tracker.observe((ev,))
                self._human_running = None
            elif isinstance(ev, PickupFailed):
                self._human_running = None
                if is_pickup(ev.action) and any(s.action == ev.action and s.index not in tracker.ended
                                                for s in tracker.mine):
                    self._deviation("pickup_failed", now)
        self._check_anticipation(info, now)
        self._check_human_idle(info, now)

    def _check_human_idle(self, info: dict[str, Any], now: float) -> None:
        """Both actors seen idle at every cycle for ``human_idle_s``, the human's part of the plan not done.
        (The state, not the events: the robot does not act, so does not see events, while it is busy.)"""
        current = info["current_actions"]
        running = current["robot"] is not None or current.get("human") is not None
        waiting = self._human is not None and bool(self._human.mine) and not self._human.finished
        if self._pending is not None or running or not waiting or info["events"]:
            self._stalled_since = None
            return
        if self._stalled_since is None:
            self._stalled_since = now
        elif now - self._stalled_since >= self.human_idle_s:
            self._solo = True
            self._deviation("human_idle", now)

    def _check_anticipation(self, info: dict[str, Any], now: float) -> None:
        """Act on evidence of a wrong anticipation.  Idle with the plan done for a second cycle: the env
        neither ended nor jumped to a preference change, so some of the human's tasks are still to do."""
        completed = frozenset(info["completed_tasks"])
        self._surprises |= set(evidence.surprises(completed, self._completed or completed, self.tasks))
        self._completed = completed
        missed = [t for t in evidence.misses(self.plan, info["facts"], completed) if t not in self._excluded]
        idle = evidence.plan_done(info["current_actions"], self.tracker, self._human)
        self._idle_cycles = self._idle_cycles + 1 if idle else 0
        if self._pending in ("utterance", "wrong_anticipation"):
            return
        self._excluded |= set(missed)
        variants = evidence.alternatives(self._view.household, [t for t in missed if t not in self._variants],
                                         self._excluded)  # no variants of variants
        self._variants |= set(variants)
        kept = [t for t in self.tasks if t not in self._excluded]
        if (self._surprises or self._idle_cycles >= 2) and self._reanticipations < self.max_reanticipations:
            self._reanticipations += 1
            self._excluded |= completed
            surprised, self._surprises = sorted(self._surprises), set()
            answer = self._anticipate(now, self._utterance, just_done=surprised or sorted(completed),
                                      exclude=sorted(self._excluded))
            kept = [t for t in kept if t not in self._excluded]
            right = sum(t in completed for t in self.tasks)  # ask for as many as the human seems to miss
            self.tasks = tuple(dict.fromkeys((*variants, *kept, *answer[: max(2, self.k - right)])))[: self.k]
            self._want_replan("wrong_anticipation", now, replace_reason=True)
        elif missed:  # drop what was shown wrong; a variant to try means a new plan
            self.tasks = tuple(dict.fromkeys((*variants, *kept)))[: self.k]
            if variants:
                self._want_replan("wrong_anticipation", now, replace_reason=True)

    def _want_replan(self, reason: str, now: float, replace_reason: bool = False) -> None:
        if self._pending is None:
            self._pending_since = now
        if self._pending is None or replace_reason:
            self._pending = reason

    def _deviation(self, reason: str, now: float) -> None:
        self._deviations += 1
        self._want_replan(reason, now)
