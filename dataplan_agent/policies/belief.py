"""What the DaTAPlan robot believes the human wants: anticipating, and revising the tasks on evidence.

:class:`TaskBelief` is the anticipation half of :class:`~dataplan_agent.policies.dataplan.DaTAPlanRobot`
(the acting loop is the other): it asks the anticipator at reset and after an utterance, and on evidence of
a wrong anticipation (:mod:`dataplan_agent.policies.evidence`) it revises the task list the robot plans for.
Its bookkeeping is per *phase* (from one utterance to the next):

* a task shown wrong (its literals hold but it did not count as done) is never asked for again in the phase,
  and its variants (other room, dish, drink or method) are tried first;
* a completed goal task is excluded from a new answer only while it holds now; one undone since (the dishes
  dirty again after cooking) is a goal task the human still wants, so it goes back on the list;
* a re-anticipated answer is kept whole (the list grows to ``k`` plus the variants tried);
* :meth:`protected` gives the literals of the completed goal tasks that hold now, which every plan keeps
  true (a plan for a guess must not undo a salad already made).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import Any

from dataplan_agent.anticipation.base import Anticipator
from dataplan_agent.policies import evidence
from dataplan_agent.policies.record import AnticipationRecord
from dataplan_env.tasks import Goal


def advance_clock(time_of_day: str, seconds: float) -> str:
    """``"HH:MM"`` plus ``seconds`` (wrapping at midnight); ``""`` or a malformed time stays as it is."""
    try:
        hours, minutes = (int(x) for x in time_of_day.split(":"))
    except ValueError:
        return time_of_day
    total = (hours * 60 + minutes + int(seconds // 60)) % (24 * 60)
    return f"{total // 60:02d}:{total % 60:02d}"


def _unique(*groups: Iterable[str]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(t for group in groups for t in group))


class TaskBelief:
    """The anticipated tasks and the evidence bookkeeping of one robot (see the module docstring)."""

    def __init__(self, anticipator: Anticipator, k: int, prompting: str, max_reanticipations: int):
        self.anticipator, self.k, self.prompting = anticipator, k, prompting
        self.max_reanticipations = max_reanticipations
        self.anticipations: list[AnticipationRecord] = []
        self.literals: dict[str, tuple[str, ...]] = {}  # task -> the goal literals it was planned with
        self._view: Any = None
        self._context: Any = None
        self._completed: frozenset[str] | None = None  # goal tasks seen completed
        self._before_phase: frozenset[str] = frozenset()  # completed before the last utterance (old goal tasks)
        self.utterance: str | None = None
        self._cache: tuple[frozenset[str], dict[str, tuple[str, ...] | None]] = (frozenset(), {})
        self._new_phase()

    def _new_phase(self) -> None:
        self.shown_wrong: set[str] = set()  # anticipated tasks whose literals held without counting as done
        self.variants: set[str] = set()  # variants of missed tasks tried in this phase
        self.reanticipations = 0
        self._surprises: set[str] = set()  # completed goal tasks that were not anticipated, not yet acted on
        self.idle_cycles = 0  # consecutive cycles with the plan done and nothing running
        self._held: set[str] = set()  # the completed goal tasks that held at the last revision

    def start(self, view: Any, context: Any) -> tuple[str, ...]:
        """The first anticipation, from ``context`` (the scenario's, or one built from the state)."""
        self._view, self._context = view, context
        return self.ask(0.0, None)

    def ask(self, now: float, utterance: str | None, *, just_done: Sequence[str] = (),
            exclude: Iterable[str] = ()) -> tuple[str, ...]:
        """Ask for ``k`` tasks, plus as many as ``exclude`` holds (dropped after)."""
        from dataplan_agent.anticipation import build_prompt

        exclude = sorted(set(exclude))
        context = self._context
        if utterance is not None:  # the re-anticipation path: the context plus what was said, as of now
            context = context.with_utterance(utterance, time_of_day=advance_clock(context.time_of_day, now) or None)
        if utterance is not None or just_done:
            context = replace(context, fluents=frozenset(self._view.fluents()),
                              just_done=tuple(just_done) or context.just_done)
        k = self.k + min(len(exclude), 3 * self.k)
        t0 = time.perf_counter()
        result = self.anticipator.anticipate(build_prompt(context, prompting=self.prompting, k=k), k)
        tasks = tuple(t.instance for t in result.tasks if t.instance not in exclude)[:self.k] \
            if result.usable else ()
        self.anticipations.append(AnticipationRecord(now, utterance, tasks, result.status.value,
                                                     round(time.perf_counter() - t0, 6)))
        return tasks

    def heard(self, utterance: str, now: float) -> tuple[str, ...]:
        """A preference change: a new phase, and the tasks of a fresh anticipation with the utterance."""
        self.utterance = utterance
        self._new_phase()
        self._before_phase = self._completed or frozenset()
        return self.ask(now, utterance)

    def learn(self, per_task: Iterable[tuple[str, tuple[str, ...]]]) -> None:
        """Remember the literals a plan posed each task with (a later replan keeps the same objects)."""
        self.literals.update(dict(per_task))
        self._cache = (frozenset(), {})

    # ----------------------------------------------------------------------------------- completed tasks
    def done_literals(self, task: str, facts: frozenset[str]) -> tuple[str, ...] | None:
        """The literals by which ``task`` holds in ``facts`` (None: it does not hold); cached per state."""
        if self._cache[0] != facts:
            self._cache = (facts, {})
        memo = self._cache[1]
        if task not in memo:
            memo[task] = evidence.holding_literals(self._view.household, task, facts, self.literals)
        return memo[task]

    def holding(self, facts: frozenset[str], phase: bool = True) -> set[str]:
        """The goal tasks completed in this phase (``phase=False``: ever) that hold in ``facts``."""
        return {t for t in (self.completed if phase else self._completed or ()) if self.done_literals(t, facts) is not None}

    @property
    def completed(self) -> frozenset[str]:
        """The goal tasks completed in this phase (those of before the last utterance were other goals)."""
        return (self._completed or frozenset()) - self._before_phase

    def protected(self, facts: Iterable[str], tasks: Sequence[str]) -> tuple[str, ...]:
        """The literals of the completed goal tasks (not among ``tasks``) that hold in ``facts``: kept true."""
        facts = frozenset(facts)
        out: list[str] = []
        for task in sorted(self.completed):
            if task not in tasks:
                out += self.done_literals(task, facts) or ()
        return tuple(dict.fromkeys(out))

    # ----------------------------------------------------------------------------------- evidence
    def revise(self, info: Mapping[str, Any], now: float, tasks: tuple[str, ...], plan: Any, robot: Any,
               human: Any, pending: str | None) -> tuple[tuple[str, ...], bool]:
        """The tasks to plan for after this cycle's evidence, and whether that needs a new plan.

        ``robot`` and ``human`` are the trackers of the two parts of the plan; ``pending`` the reason of a
        replan already wanted (an utterance or a revision already pending is not revised again)."""
        completed = frozenset(info["completed_tasks"])
        facts = frozenset(info["facts"])
        self._surprises |= set(evidence.surprises(completed, self._completed or completed, tasks))
        self._completed = completed
        missed = [t for t in evidence.misses(plan, facts, completed) if t not in self.shown_wrong]
        idle = evidence.plan_done(info["current_actions"], robot, human)
        self.idle_cycles = self.idle_cycles + 1 if idle else 0
        if pending in ("utterance", "wrong_anticipation"):
            return tasks, False
        done = self.holding(facts)
        undone = sorted(self.completed - done)  # goal tasks the human wants that stopped holding
        # a task the current plan is for may be undone on the way (the laptop leaves the desk to charge): only
        # one outside the plan coming undone needs a new plan
        planned = {t for t, _ in plan.goal.per_task} if plan is not None and getattr(plan, "solved", False) else set()
        came_undone, self._held = bool(self._held - done - planned), done
        self.shown_wrong |= set(missed)
        variants = evidence.alternatives(self._view.household, [t for t in missed if t not in self.variants],
                                         self.shown_wrong | self.variants | done)  # no variants of variants
        self.variants |= set(variants)
        kept = [t for t in tasks if t not in self.shown_wrong and t not in done]
        if (self._surprises or self.idle_cycles >= 2) and self.reanticipations < self.max_reanticipations:
            self.reanticipations += 1
            surprised, self._surprises = sorted(self._surprises), set()
            answer = self.ask(now, self.utterance, just_done=surprised or sorted(self.completed),
                              exclude=self.shown_wrong | self.holding(facts, phase=False))
            new = _unique(undone, variants, answer, kept)
            return new[:len(undone) + len(variants) + self.k], True
        if missed or came_undone:  # drop what was shown wrong; redo what came undone
            new = _unique(undone, variants, kept)[:len(undone) + len(variants) + self.k]
            return new, bool(variants) or came_undone
        return tasks, False

    def goal_with_protection(self, goal: Goal | None, tasks: Sequence[str], household: Any,
                             state: Iterable[str]) -> Goal | None:
        """``goal`` (or the goal of ``tasks`` posed in ``state``) plus the :meth:`protected` literals."""
        state = frozenset(state)
        keep = self.protected(state, tasks)
        if not keep:
            return goal
        if goal is None:
            from dataplan_env.tasks import goal_for
            from dataplan_env.tasks.catalogue import instance_by_id

            goal = goal_for(household, [instance_by_id(household, t) for t in tasks], state)
        return replace(goal, facts=tuple(dict.fromkeys((*goal.facts, *keep))))
