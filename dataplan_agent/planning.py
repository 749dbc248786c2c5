"""Joint planning: tasks -> goal -> grounded task -> Fast Downward -> validated plan -> schedule.

``plan_joint`` is the one entry point the CLI, the policy, the scripted humans and the benchmarks
share.  The household is grounded once per process (see :mod:`dataplan_env.symbolic.ground`); each
call only builds the initial state and goal, writes the SAS task and runs Fast Downward's search
binary, so a call takes milliseconds plus the search.  Every returned plan has been replayed on the
project's own state semantics.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from dataplan_agent.planner.fast_downward import Alias, FastDownward
from dataplan_agent.planner.result import PlanResult, PlanStatus
from dataplan_agent.planner.sas import write_sas
from dataplan_agent.problem import write_problem
from dataplan_agent.schedule import Schedule, ScheduledStep, schedule
from dataplan_env import paths
from dataplan_env.costs import CostModel, cost_model_for
from dataplan_env.household import Household, load_household
from dataplan_env.plan_channel import PlanStep, SharedPlan
from dataplan_env.symbolic.facts import initial_fluents, split_fact
from dataplan_env.symbolic.ground import GroundAction, Grounding, grounding_of
from dataplan_env.symbolic.replay import ReplayResult, eliminate_redundant, replay
from dataplan_env.symbolic.task import GroundOperator, GroundTask
from dataplan_env.tasks import Goal, TaskError, TaskInstance, goal_for, instance_by_id
from dataplan_env.tasks.resolve import resolve

ACTOR_SETS = {"both": ("robot", "human"), "robot": ("robot",), "human": ("human",)}
ALIASES = ("lama-first", "lama")
OBJECTIVES = ("cost", "makespan")


@dataclass(frozen=True)
class JointPlan:
    """A plan for both actors (or one), validated and scheduled; durations and times in seconds."""

    status: PlanStatus
    household: str
    tasks: tuple[TaskInstance, ...]
    actors: tuple[str, ...]
    setting: str
    goal: Goal
    steps: tuple[ScheduledStep, ...]
    operators: int
    timings: dict[str, float]
    message: str = ""
    validation: ReplayResult | None = None
    planner: PlanResult | None = field(default=None, repr=False)

    @property
    def solved(self) -> bool:
        return self.status is PlanStatus.SOLVED

    @property
    def length(self) -> int:
        return len(self.steps)

    @property
    def schedule(self) -> Schedule:
        return Schedule(self.steps)

    @property
    def cost_s(self) -> float:
        """The paper's objective C(pi): the sum of all action durations [s]."""
        return round(sum(s.duration for s in self.steps), 1)

    @property
    def makespan(self) -> float:
        """[s] both actors working at once, each one action at a time."""
        return round(self.schedule.makespan, 1)

    def shared_plan(self, revision: int = 0) -> SharedPlan:
        return SharedPlan(tuple(PlanStep(s.index, s.actor, s.action.name, s.predecessors, s.start, s.duration)
                                for s in self.steps), revision)

    def to_json(self) -> dict[str, Any]:
        return {
            "status": self.status.value,
            "household": self.household,
            "tasks": [t.instance for t in self.tasks],
            "actors": list(self.actors),
            "setting": self.setting,
            "cost": self.cost_s,
            "makespan": self.makespan,
            "length": self.length,
            "plan": [{"actor": s.actor, "action": s.action.schema, "args": list(s.action.args[1:]),
                      "start": round(s.start, 1), "duration": s.duration} for s in self.steps],
            "goal": list(self.goal.facts),
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
            "operators": self.operators,
            "message": self.message,
        }


# ------------------------------------------------------------------------------ cached per household
# Keyed by the household's fingerprint: a scenario's situated household grounds differently.
_OPERATORS: dict[tuple[str, tuple[str, ...], str], tuple[tuple[GroundOperator, ...], CostModel]] = {}


def grounding(household: Household, actors: tuple[str, ...]) -> Grounding:
    """The household grounded for ``actors``, once per process (shared with the env)."""
    return grounding_of(household, actors)


def costed_operators(household: Household, actors: tuple[str, ...], setting: str
                     ) -> tuple[tuple[GroundOperator, ...], CostModel]:
    """The grounding's operators with integer costs for one speed setting, once per process."""
    key = (household.fingerprint, actors, setting)
    if key not in _OPERATORS:
        model = cost_model_for(household, setting)  # the env uses the same (geometry seed 0)
        ops = tuple(GroundOperator(a.name, a.pre_pos, a.pre_neg, a.add, a.delete, model.tenths(a.schema, a.args))
                    for a in grounding(household, actors).actions)
        _OPERATORS[key] = (ops, model)
    return _OPERATORS[key]


def cost_model(household: Household, actors: tuple[str, ...], setting: str) -> CostModel:
    """The cost model :func:`plan_joint` uses for these actors and setting."""
    return costed_operators(household, actors, setting)[1]


def resolve_tasks(household: Household, tasks: Iterable[str | TaskInstance]) -> tuple[TaskInstance, ...]:
    """Instance ids, family ids (their default) or free text -> task instances; unknown text raises."""
    out = []
    for t in tasks:
        if isinstance(t, TaskInstance):
            out.append(t)
            continue
        try:
            out.append(instance_by_id(household, t))
        except TaskError:
            found = resolve(t, household)
            if found is None:
                raise TaskError(f"unknown task '{t}' for {household.name}; list the valid ones with "
                                f"`dataplan tasks --household {household.name}`") from None
            out.append(found)
    return tuple(out)


def _restrict(state: Iterable[str], actors: tuple[str, ...]) -> frozenset[str]:
    """Drop facts about an actor that is not part of this plan."""
    absent = {"robot", "human"} - set(actors)
    return frozenset(f for f in state if not absent & set(split_fact(f)[1:]))


def _unreachable(g: Grounding, init: frozenset[int], goal: Sequence[int]) -> list[str]:
    """Goal facts not reachable even ignoring deletes: why a goal is unsolvable for these actors."""
    reached = set(init)
    pending = list(g.actions)
    changed = True
    while changed:
        changed = False
        rest = []
        for a in pending:
            if all(f in reached for f in a.pre_pos):
                new = [f for f in a.add if f not in reached]
                if new:
                    reached.update(new)
                    changed = True
            else:
                rest.append(a)
        pending = rest
    return [g.facts[f] for f in goal if f not in reached]


def plan_joint(household: Household | str, tasks: Iterable[str | TaskInstance], *,
               actors: Sequence[str] = ("robot", "human"), setting: str = "HFAS",
               state: Iterable[str] | None = None, starts: dict[str, str] | None = None,
               alias: Alias = "lama-first", time_limit_s: float = 10.0,
               objective: str = "cost", planner: FastDownward | None = None,
               save_dir: Path | None = None, goal: Goal | None = None) -> JointPlan:
    """Plan for ``tasks`` from ``state`` (fluent atoms; default: the household's initial state).

    ``objective="cost"`` is the paper's: one Fast Downward call minimising the sum of durations
    C(pi), which never rewards parallel work.  ``objective="makespan"`` also tries every split of the
    tasks between the two actors (each actor planned alone, the second from the first's end state,
    both orders) and keeps the validated plan with the shortest schedule; it costs a few planner calls.
    ``goal`` overrides the goal mapping (e.g. literals computed once for a whole routine and planned
    for in parts); by default the tasks' goal is computed from ``state``.

    Raises :class:`TaskError` / :class:`HouseholdError` for unknown names; planner outcomes
    (unsolvable, timeout, error) come back as a status with a message, never as an exception.
    """
    t0 = time.perf_counter()
    if isinstance(household, str):
        household = load_household(household)
    actors = tuple(a for a in ("robot", "human") if a in actors)
    if not actors:
        raise ValueError("actors must include 'robot' and/or 'human'")
    if alias not in ALIASES:
        raise ValueError(f"unknown planner alias '{alias}'; valid: {', '.join(ALIASES)}")
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown objective '{objective}'; valid: {', '.join(OBJECTIVES)}")
    instances = resolve_tasks(household, tasks)
    g = grounding(household, actors)
    ops, model = costed_operators(household, actors, setting)

    fluents = _restrict(initial_fluents(household, actors, starts) if state is None else state, actors)
    goal = goal if goal is not None else goal_for(household, instances, fluents)
    fluents = fluents | set(goal.incidents)
    impossible = [f for f in goal.facts if f not in g.index]
    if impossible:  # no action of these actors ever makes these facts true
        empty = GroundTask(g.facts, g.state_of(fluents), (), (), ops)
        return _unsolvable(household, instances, actors, setting, goal, len(ops), impossible, t0, empty)
    task = GroundTask(g.facts, g.state_of(fluents), tuple(g.fact_id(f) for f in goal.facts), (), ops)

    def finish(status: PlanStatus, steps: tuple[GroundAction, ...], message: str, result: PlanResult | None,
               translate_s: float, search_s: float | None = None) -> JointPlan:
        if status is PlanStatus.SOLVED and replay(g, task.init, steps, task.goal_pos).valid:
            steps = eliminate_redundant(task.init, steps, task.goal_pos)
        durations = [model.seconds(a.schema, a.args) for a in steps]
        sched = schedule(steps, durations, g.is_place)
        check = replay(g, task.init, steps, task.goal_pos) if status is PlanStatus.SOLVED else None
        if check is not None and not check.valid:
            status, message = PlanStatus.ERROR, f"the planner's plan does not validate: {check.failure}"
        if search_s is None:
            search_s = result.search_s if result else 0.0
        timings = {"translate_s": translate_s, "search_s": search_s, "total_s": time.perf_counter() - t0}
        return JointPlan(status, household.name, instances, actors, setting, goal, sched.steps, len(ops),
                         timings, message, check, result)

    if all(f in task.init for f in task.goal_pos):
        return finish(PlanStatus.SOLVED, (), "the goal already holds", None, 0.0)
    sas = write_sas(task)
    translate_s = time.perf_counter() - t0
    planner = planner or default_planner()
    result = planner.plan_sas(sas, alias=alias, time_limit_s=time_limit_s)
    if result.status is PlanStatus.UNSOLVABLE:  # name what cannot be reached (not on the hot path)
        missing = _unreachable(g, task.init, task.goal_pos)
        if missing:
            return _unsolvable(household, instances, actors, setting, goal, len(ops), missing, t0, task)
    steps = tuple(g.action(name) for name in result.steps) if result.solved else ()
    plan = finish(result.status, steps, result.message, result, translate_s)
    if objective == "makespan" and len(actors) == 2:
        deadline = t0 + time_limit_s  # one budget for all the split searches
        best, split_search_s = _best_split(household, instances, goal, fluents, setting, alias, deadline, planner)
        search_s = result.search_s + split_search_s
        if best is not None and (not plan.solved or _makespan(best, model, g) < plan.makespan - 1e-9):
            steps, label = best
            plan = finish(PlanStatus.SOLVED, steps, f"objective makespan: {label}", result, translate_s, search_s)
        else:
            plan = finish(plan.status, steps, plan.message, result, translate_s, search_s)
    if save_dir is not None:
        save_plan(plan, g, fluents, model, Path(save_dir))
    return plan


def _makespan(candidate: tuple[tuple[GroundAction, ...], str], model: CostModel, g: Grounding) -> float:
    steps = candidate[0]
    return schedule(steps, [model.seconds(a.schema, a.args) for a in steps], g.is_place).makespan


def _plan_alone(household: Household, actor: str, fluents: frozenset[str], literals: Sequence[str],
                setting: str, alias: Alias, deadline: float, planner: FastDownward
                ) -> tuple[tuple[GroundAction, ...] | None, float]:
    """One actor's plan for ``literals`` from ``fluents`` (None when it has none), and the search time."""
    g1 = grounding(household, (actor,))
    remaining = deadline - time.perf_counter()
    if any(f not in g1.index for f in literals) or remaining <= 0.05:
        return None, 0.0
    ops1, _ = costed_operators(household, (actor,), setting)
    init = g1.state_of(_restrict(fluents, (actor,)))
    goal = tuple(g1.index[f] for f in literals)
    if all(f in init for f in goal):
        return (), 0.0
    result = planner.plan_sas(write_sas(GroundTask(g1.facts, init, goal, (), ops1)), alias=alias,
                              time_limit_s=remaining)
    return (tuple(g1.action(n) for n in result.steps) if result.solved else None), result.search_s


def _best_split(household: Household, instances: tuple[TaskInstance, ...], goal: Goal, fluents: frozenset[str],
                setting: str, alias: Alias, deadline: float, planner: FastDownward
                ) -> tuple[tuple[tuple[GroundAction, ...], str] | None, float]:
    """The shortest-makespan valid plan over task splits between the actors (see ``plan_joint``),
    and the total search time of the planner calls it made (all within one ``deadline``)."""
    g = grounding(household, ("robot", "human"))
    _ops, model = costed_operators(household, ("robot", "human"), setting)
    per_task = dict(goal.per_task)
    init = g.state_of(fluents)
    goal_ids = tuple(g.index[f] for f in goal.facts)
    best: tuple[float, tuple[GroundAction, ...], str] | None = None
    searched = 0.0
    n = len(instances)
    for mask in range(1, 2 ** n - 1):  # every split with work for both actors
        share = {"human": [t for i, t in enumerate(instances) if mask >> i & 1],
                 "robot": [t for i, t in enumerate(instances) if not mask >> i & 1]}
        for first, second in (("robot", "human"), ("human", "robot")):
            lits_first = list(dict.fromkeys(f for t in share[first] for f in per_task[t.instance]))
            steps1, spent = _plan_alone(household, first, fluents, lits_first, setting, alias, deadline, planner)
            searched += spent
            if steps1 is None:
                continue
            joint1 = tuple(g.action(a.name) for a in steps1)
            check1 = replay(g, init, joint1)
            if not check1.valid:
                continue
            middle = frozenset(g.facts[f] for f in check1.final_state)
            steps2, spent = _plan_alone(household, second, middle, goal.facts, setting, alias, deadline, planner)
            searched += spent
            if steps2 is None:
                continue
            steps = joint1 + tuple(g.action(a.name) for a in steps2)
            if not replay(g, init, steps, goal_ids).valid:
                continue
            span = schedule(steps, [model.seconds(a.schema, a.args) for a in steps], g.is_place).makespan
            if best is None or span < best[0] - 1e-9:
                label = "; ".join(f"{a}: {', '.join(t.instance for t in share[a])}" for a in ("robot", "human"))
                best = (span, steps, f"{label} ({first} planned first)")
    return (None if best is None else (best[1], best[2])), searched


def _unsolvable(household: Household, instances: tuple[TaskInstance, ...], actors: tuple[str, ...],
                setting: str, goal: Goal, operators: int, missing: Sequence[str], t0: float,
                task: GroundTask) -> JointPlan:
    who = " and ".join(actors)
    hint = "" if len(actors) == 2 else "; the other actor may be able to (try --actors both)"
    elapsed = time.perf_counter() - t0
    return JointPlan(PlanStatus.UNSOLVABLE, household.name, instances, actors, setting, goal, (), operators,
                     {"translate_s": elapsed, "search_s": 0.0, "total_s": elapsed},
                     f"unsolvable: {who} can never make {', '.join(missing)} true{hint}")


@lru_cache(maxsize=1)
def default_planner() -> FastDownward:
    return FastDownward()


def save_plan(plan: JointPlan, g: Grounding, state: frozenset[str], model: CostModel, out: Path) -> None:
    """Write the exact domain, problem and plan used, for checking with any PDDL tool."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "domain.pddl").write_text(paths.domain_path().read_text())
    (out / "problem.pddl").write_text(write_problem(g, state, plan.goal.facts, model))
    cost = sum(model.tenths(s.action.schema, s.action.args) for s in plan.steps)
    lines = [f"({s.action.name})" for s in plan.steps] + [f"; cost = {cost} (general cost)"]
    (out / "plan.txt").write_text("\n".join(lines) + "\n")


def plan_single_actor(household: Household | str, fluents: Iterable[str], task_ids: Sequence[str], actor: str,
                      setting: str = "HFAS") -> list[str]:
    """For scripted humans: ``actor``'s own plan for its tasks, as ground action names (empty if none)."""
    plan = plan_joint(household, task_ids, actors=(actor,), setting=setting, state=fluents)
    return [s.action.name for s in plan.steps] if plan.solved else []
