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

4. **Wrong anticipation** (``adapt=True``; :class:`~dataplan_agent.policies.belief.TaskBelief` keeps this
   bookkeeping).  A task of the robot's that is achieved without counting among the completed goal tasks is
   dropped and its variants tried (vacuum instead of mop, the kitchen instead of the bathroom, juice instead
   of coffee); a completed task it did not anticipate, or an idle, finished plan while the episode goes on,
   makes it re-anticipate (the completed tasks as ``just_done``, skipping those shown wrong and those done
   that hold now) and replan (reason ``wrong_anticipation``), at most ``max_reanticipations`` times per
   utterance; the answer is kept whole.  A completed goal task that stops holding goes back on the list,
   and every plan keeps the completed goal tasks that hold true (their literals join its goal).

5. **A human who does not take part** (``adapt=True``).  A human who starts an unplanned action right after a
   replan made for the same reason is doing its own tasks: the robot then plans for itself alone, and the
   human's actions are no deviations while the plan has no steps left for it.  When the robot's own next
   step is ready but not allowed (the human took or used what it needs) for ``human_idle_s / 4``, it
   replans (reason ``robot_blocked``).  When nothing runs, the human's part of the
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
   When no plan is found for the tasks (unsolvable, timeout), each task without a plan of its own is dropped
   with a :class:`PlanWarning` and the rest is planned; a replan that would start from the same state for
   the same tasks as an empty plan just made is not repeated (no zero-length replan loops).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from dataplan_agent.anticipation.base import Anticipator
from dataplan_agent.fast_downward.aliases import POLICY_BUDGET_S
from dataplan_agent.fast_downward.driver import Alias
from dataplan_agent.policies import evidence
from dataplan_agent.policies.belief import TaskBelief, advance_clock
from dataplan_agent.policies.record import REASONS, AnticipationRecord, PlanRecord, PolicyRecord
from dataplan_env.constants import ACTORS
from dataplan_env.env.events import ActionEnded, ActionStarted, PickupFailed, Utterance, events_of
from dataplan_env.env.view import EnvView
from dataplan_env.humans.plan_following import PlanFollowingHuman, PlanTracker
from dataplan_env.plan_channel import SharedPlan
from dataplan_env.symbolic.facts import hands_empty
from dataplan_env.symbolic.pickups import is_pickup
from dataplan_env.tasks import Goal

__all__ = ["REASONS", "AnticipationRecord", "DaTAPlanRobot", "PlanRecord", "PlanWarning", "PolicyRecord"]

_advance_clock = advance_clock  # its old name here


class PlanWarning(UserWarning):
    """An anticipated task has no plan from the current state; the robot drops it and plans the others."""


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
        self.belief = TaskBelief(self.anticipator, self.k, self.prompting, self.max_reanticipations)
        self._follower: PlanFollowingHuman | None = None
        self._human: PlanTracker | None = None  # the monitor's view of the human part of the plan
        self._human_running: str | None = None
        self._revision = -1
        self._pending: str | None = None  # the reason of a pending replan
        self._pending_since = 0.0  # [s] episode time the pending replan was first wanted
        self._empty_for: tuple[frozenset[str], tuple[str, ...]] | None = None  # (state, tasks) of an empty plan
        self._stalled_since: float | None = None  # [s] since when both actors are seen idle, the human's part not done
        self._solo = False  # the next replan is for the robot alone (the human did not take part)
        self._blocked_since: float | None = None  # [s] since when the robot's ready next step is not allowed
        self._cycle = -1
        self._anticipated: tuple[str, ...] = ()
        self._plans: list[PlanRecord] = []
        self._deviations = 0

    # ----------------------------------------------------------------------------------- protocol
    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        self._reset_state()
        self._rng, self._view = rng, env_view
        self.tasks = self.belief.start(env_view, self._initial_context(env_view))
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
        action = 0 if self._follower is None else int(self._follower.act(observation, info))
        if self.adapt:
            self._check_blocked(action, info)
        return action

    def _check_blocked(self, action: int, info: dict[str, Any]) -> None:
        """The robot idle with its next step ready but not allowed for ``human_idle_s / 4``: replan."""
        tracker = self.tracker
        step = None if tracker is None or action or info["current_actions"]["robot"] is not None \
            else tracker.next_step()
        if step is None or not tracker or not tracker.ready(step) or self._pending is not None:
            self._blocked_since = None
            return
        now = float(info["time"])
        if self._blocked_since is None:
            self._blocked_since = now
        elif now - self._blocked_since >= self.human_idle_s / 4:
            self._blocked_since = None
            self._want_replan("robot_blocked", now)

    # ----------------------------------------------------------------------------------- results
    @property
    def record(self) -> PolicyRecord:
        return PolicyRecord(self._anticipated, self.tasks, tuple(self.belief.anticipations), tuple(self._plans),
                            self._deviations)

    @property
    def revision(self) -> int:
        """The revision of the last plan computed (-1 before any)."""
        return self._revision

    replans = property(lambda self: self.record.n_replans, doc="How many replans so far.")

    @property
    def tracker(self) -> PlanTracker | None:
        return None if self._follower is None else self._follower.tracker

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

    # ----------------------------------------------------------------------------------- planning
    def _replan(self, now: float, reason: str, info: dict[str, Any] | None,
                state: frozenset[str] | None = None) -> None:
        from dataplan_agent.planning import plan_joint

        self._pending = None
        view = self._view
        start = frozenset(view.fluents() if state is None else state)
        solo, self._solo = self._solo and "robot" in self.actors and len(self.actors) > 1, False
        if self._empty_for == (start, self.tasks) and not solo:
            return  # an empty plan was just made from this very state for these tasks: keep following it
        self._follower, self._human = None, None
        self._stalled_since = None
        t0 = time.perf_counter()
        planner = self._planner or plan_joint
        belief = self.belief

        def solve(tasks: tuple[str, ...], actors: Sequence[str], goal: Goal | None = None) -> Any:
            if goal is None:  # the objects first planned with, and the completed goal tasks kept done
                goal = belief.goal_with_protection(evidence.kept_goal(belief.literals, tasks), tasks,
                                                   view.household, start)
            return planner(view.household, tasks, actors=actors, setting=view.setting, state=start,
                           alias=self.alias, time_limit_s=self.time_limit_s, budget_s=self.budget_s,
                           budget_clock="cpu", objective=self.objective, goal=goal)

        while self.tasks:  # a goal the house cannot pose (no free plate for a 4th dish) drops the last task
            try:
                self.plan = self._solo_plan(solve, start) if solo else None
                if self.plan is None:
                    self.plan = solve(self.tasks, self.actors)
                    if not self.plan.solved and len(self.tasks) > 1:
                        self.plan = self._without_unplannable(solve, now)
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
        self._empty_for = (start, self.tasks) if self.plan.solved and self.plan.length == 0 else None
        if not self.plan.solved:
            self._withdraw(bump=False)  # this revision number is the failed plan's
            return
        belief.learn(self.plan.goal.per_task)
        shared: SharedPlan = self.plan.shared_plan(self._revision)
        if "human" in self.actors:
            view.publish_plan(shared)
        self._follower = PlanFollowingHuman(plan=shared, retry_failed_pickups=False)
        self._follower.reset(self._rng, view)
        self._human = PlanTracker(shared, "human")
        self._human_running = None  # the follower skips this cycle's events itself (they led to the plan)

    def _without_unplannable(self, solve: Callable[..., Any], now: float) -> Any:
        """No plan for all the tasks: drop (with a :class:`PlanWarning`) each task with no plan of its own and
        plan the rest; the failed plan when none is left or the rest has no plan either."""
        failed = self.plan
        keep = tuple(t for t in self.tasks if solve((t,), self.actors).solved)
        dropped = [t for t in self.tasks if t not in keep]
        if not keep or not dropped:
            return failed
        warnings.warn(f"DaTAPlan robot at {now:.1f} s: no plan for {', '.join(dropped)} from the current state "
                      f"({failed.status.value}); dropped, planning {', '.join(keep)}", PlanWarning, stacklevel=2)
        self.tasks = keep
        plan = solve(keep, self.actors)
        return plan if plan.solved else failed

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
                self.tasks = self.belief.heard(ev.text, now)
                self._want_replan("utterance", now, replace_reason=True)
                continue
            if ev.actor != "human" or self._human is None:
                continue
            tracker = self._human
            if isinstance(ev, ActionStarted):
                expected = tracker.next_step()
                if self._human_running is None and expected is not None and expected.action != ev.action:
                    # doing its own tasks again right after a replan for that: plan for the robot alone
                    self._solo = bool(self._plans) and self._plans[-1].reason == "unexpected_action"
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
        tasks, replan = self.belief.revise(info, now, self.tasks, self.plan, self.tracker, self._human, self._pending)
        self.tasks = tasks
        if replan:
            self._want_replan("wrong_anticipation", now, replace_reason=True)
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

    def _want_replan(self, reason: str, now: float, replace_reason: bool = False) -> None:
        if self._pending is None:
            self._pending_since = now
        if self._pending is None or replace_reason:
            self._pending = reason

    def _deviation(self, reason: str, now: float) -> None:
        self._deviations += 1
        self._want_replan(reason, now)
