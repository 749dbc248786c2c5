"""Joint planning: tasks -> goal -> grounded task -> Fast Downward -> validated candidates -> schedule.

``plan_joint`` is the one entry point the CLI, the policy, the scripted humans and the benchmarks
share.  The household is grounded once, its operators costed once and its mutex groups found once by
Fast Downward's translator (:mod:`dataplan_agent.planning.search`); a fresh process reads all of it,
with the rendered SAS operators, from one planning-state file (:mod:`dataplan_agent.planning.state`).
Durations come from one table (:mod:`dataplan_agent.planning.durations`, shared with the env).
Each call only builds the initial state and goal, writes the SAS task and starts Fast Downward's
search binary; while that search runs (its own process), the other candidates (for the cost the
chained one-task plans; for the makespan every task assignment and the handoffs, two sub-searches at a
time, :mod:`dataplan_agent.planning.subplans`) are planned beside it.
Every candidate (:mod:`dataplan_agent.planning.candidates`) is replayed on the project's own state
semantics once, and each valid one scheduled and costed once; the returned plan is the best of them
for the objective, with that replay as its validation and that schedule as its steps.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

from dataplan_agent.fast_downward.driver import Alias, FastDownward
from dataplan_agent.fast_downward.result import PlanResult, PlanStatus
from dataplan_agent.planning import candidates
from dataplan_agent.planning import state as plan_state
from dataplan_agent.planning.assignments import merge_by_time
from dataplan_agent.planning.candidates import Candidate, SubSolver
from dataplan_agent.planning.durations import costed_operators
from dataplan_agent.planning.improve import IMPROVE_BUDGET_S, improve
from dataplan_agent.planning.joint_plan import JointPlan
from dataplan_agent.planning.problem import write_problem
from dataplan_agent.planning.realize import queues_of
from dataplan_agent.planning.schedule import Schedule, schedule
from dataplan_agent.planning.search import default_focus, invariants, start_search
from dataplan_agent.planning.search import unreachable_facts as _unreachable
from dataplan_agent.planning.subplans import SUB_BUDGET_S, SubPlanner, restrict_to
from dataplan_env import paths
from dataplan_env.constants import ACTORS, DEFAULT_SETTING, HUMAN, ROBOT
from dataplan_env.household import Household, load_household
from dataplan_env.symbolic.durations import Durations, durations_for
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.ground import GroundAction, Grounding, grounding_of
from dataplan_env.symbolic.replay import ReplayResult, eliminate_redundant, replay
from dataplan_env.symbolic.task import GroundTask
from dataplan_env.tasks import Goal, TaskError, TaskInstance, goal_for, instance_by_id

ACTOR_SETS = {"both": ACTORS, ROBOT: (ROBOT,), HUMAN: (HUMAN,)}
ALIASES = ("lama", "lama-first")
OBJECTIVES = ("cost", "makespan")
DEFAULT_BUDGET_S = 0.2
"""Wall seconds the default anytime search may spend improving its first plan (``budget_s``), counted
from the search's start; the one place this number is set (CLI help and benchmarks read it)."""
IMPROVE_STARTS = 3
"""The makespan objective's local search starts from at most this many of the shortest candidates."""


def grounding(household: Household, actors: tuple[str, ...]) -> Grounding:
    """The household grounded for ``actors``, once per process and cached on disk (shared with the env)."""
    return grounding_of(household, actors)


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
            from dataplan_env.tasks.resolve import resolve  # free text only (it loads rapidfuzz)

            found = resolve(t, household)
            if found is None:
                raise TaskError(f"unknown task '{t}' for {household.name}; list the valid ones with "
                                f"`dataplan tasks --household {household.name}`") from None
            out.append(found)
    return tuple(out)


def plan_joint(household: Household | str, tasks: Iterable[str | TaskInstance], *,
               actors: Sequence[str] = ACTORS, setting: str = DEFAULT_SETTING,
               state: Iterable[str] | None = None, starts: dict[str, str] | None = None,
               alias: Alias = "lama", time_limit_s: float = 10.0,
               objective: str = "cost", planner: FastDownward | None = None,
               save_dir: Path | None = None, goal: Goal | None = None,
               budget_s: float | None = None, chain: bool = True, encoding: str = "multi-valued",
               budget_clock: str = "wall", focus: bool | None = None,
               sub_budget_s: float = SUB_BUDGET_S, improve_s: float = IMPROVE_BUDGET_S) -> JointPlan:
    """Plan for ``tasks`` from ``state`` (fluent atoms; default: the household's initial state).

    ``objective="cost"`` minimises the paper's C(pi), the sum of durations, within the budget: the
    default search is anytime LAMA (``alias="lama"``: a first plan fast, then cheaper plans until
    ``budget_s`` wall seconds have passed, default :data:`DEFAULT_BUDGET_S`; it keeps searching up to
    ``time_limit_s`` if it has no plan yet).  With two or more tasks the chained one-task plans (each
    from the previous end state, ``lama-first``) are a candidate too, so the result is never costlier
    than planning one task at a time.  ``alias="lama-first"`` is the old single greedy search.
    ``objective="makespan"`` keeps the validated plan with the shortest schedule of: the joint search's
    plans, every assignment of the tasks to the actors with each actor planned alone (H3's baseline, so
    never a longer schedule than the best assignment: :mod:`~dataplan_agent.planning.assignments`),
    the handoffs (one actor achieves some of the goal literals alone, the other the rest from there:
    work shared inside a task) and each of these re-interleaved by start time; their sub-searches are cost-aware anytime LAMA with
    ``sub_budget_s`` CPU seconds each, two at a time (:mod:`~dataplan_agent.planning.subplans`); the
    chained one-task plans are a candidate of ``objective="cost"`` only (and of one actor's plans).
    ``goal`` overrides the goal mapping (e.g. literals computed once for a whole routine and planned for
    in parts).  ``encoding="binary"`` uses one binary SAS variable per fact instead of the translator's
    mutex groups; ``budget_clock="cpu"`` counts
    the budget in the search's CPU seconds (as Fast Downward's own limits do) instead of wall seconds.
    ``focus`` (default: for ``alias="lama"``) searches first on the operators of the items a relaxed plan
    uses, then the full task if that has no plan (:mod:`dataplan_agent.planning.search`).

    Raises :class:`TaskError` / :class:`HouseholdError` for unknown names, ``ValueError`` for bad
    options; planner outcomes (unsolvable, timeout, error) come back as a status with a message.
    """
    t0 = time.perf_counter()
    if isinstance(household, str):
        household = load_household(household)
    actors = _check_options(actors, alias, objective)
    budget = min(DEFAULT_BUDGET_S if budget_s is None else budget_s, time_limit_s)
    focus = default_focus(alias, focus)
    instances = resolve_tasks(household, tasks)
    ops = costed_operators(household, actors, setting)  # primes the grounding and the durations table
    g = grounding_of(household, actors)
    table = durations_for(household, g, setting)
    planner = planner or default_planner()

    fluents = restrict_to(initial_fluents(household, actors, starts) if state is None else state, actors)
    goal = goal if goal is not None else goal_for(household, instances, fluents)
    fluents = fluents | set(goal.incidents)
    save = (lambda plan: save_plan(plan, g, fluents, table, Path(save_dir))) if save_dir is not None else None
    impossible = [f for f in goal.facts if f not in g.index]
    if impossible:  # no action of these actors ever makes these facts true
        return _unsolvable(household, instances, actors, setting, goal, len(ops), impossible, t0, save)
    p = _Problem(household, instances, actors, setting, goal, g, table, g.state_of(fluents),
                 tuple(g.fact_id(f) for f in goal.facts), len(ops), t0)
    if all(f in p.init for f in p.goal_ids):
        zero = {"translate_s": 0.0, "search_s": 0.0, "first_plan_s": 0.0, "candidates_s": 0.0}
        return _saved(_finish(p, PlanStatus.SOLVED, _evaluate(p, "", ()), "the goal already holds", None, zero,
                              ()), save)
    if encoding == "multi-valued":
        invariants(household, g, ops, table)  # once per household and actors (translator, disk cache)
        plan_state.store(household, actors, setting, ops)  # once: a fresh process then reads one file
    t_search = time.perf_counter()  # the time limit and the budget count from here
    joint = start_search(household, g, GroundTask(g.facts, p.init, p.goal_ids, (), ops), table, planner,
                         alias=alias, time_limit_s=time_limit_s, budget_s=budget, encoding=encoding, focus=focus,
                         budget_clock=budget_clock)
    # The other candidates are planned while the joint search runs (its own process, on the other core).
    t_cand = time.perf_counter()
    solve = SubSolver(household, g, planner, setting, encoding, time_limit_s, t_search, focus)
    sub = SubPlanner(household, setting, planner, time_limit_s, sub_budget_s, encoding, alias)
    try:
        more = _more_candidates(solve, sub, chain, objective, actors, instances, goal, fluents)
    except BaseException:  # e.g. Ctrl-C: stop the joint search too, then pass the exception on
        joint.cancel()
        raise
    candidates_s = time.perf_counter() - t_cand
    result, steps, write_s = joint.result()
    timings = {"translate_s": write_s, "search_s": result.search_s,
               "first_plan_s": (t_search - t0 + write_s + result.first_plan_s) if result.first_plan_s else 0.0,
               "candidates_s": candidates_s}
    if result.status is PlanStatus.UNSOLVABLE:  # name what cannot be reached (not on the hot path)
        missing = _unreachable(g, p.init, p.goal_ids)
        if missing:
            return _unsolvable(household, instances, actors, setting, goal, len(ops), missing, t0, save)
    tried = [_evaluate(p, label, s) for label, s in _searched(result, steps, alias, p) + more]
    if objective == "makespan" and len(actors) == 2:
        tried += _interleaved(p, tried)
        tried += _improved(p, tried, improve_s)
    status, best, message, summary = _choose(tried, result, objective)
    return _saved(_finish(p, status, best, message, result, timings, summary), save)


class _Problem(NamedTuple):
    """What one :func:`plan_joint` call plans for, in the joint grounding ``g``."""

    household: Household
    instances: tuple[TaskInstance, ...]
    actors: tuple[str, ...]
    setting: str
    goal: Goal
    g: Grounding
    durations: Durations
    init: frozenset[int]
    goal_ids: tuple[int, ...]
    operators: int
    t0: float


class _Evaluated(NamedTuple):
    """One candidate replayed once; a valid one also scheduled and costed once."""

    label: str
    steps: tuple[GroundAction, ...]
    check: ReplayResult
    schedule: Schedule | None  # None unless valid
    tenths: int  # C(pi) [0.1 s] (0 unless valid)


def _evaluate(p: _Problem, label: str, steps: tuple[GroundAction, ...]) -> _Evaluated:
    check = replay(p.g, p.init, steps, p.goal_ids)
    if not check.valid:
        return _Evaluated(label, steps, check, None, 0)
    return _Evaluated(label, steps, check, schedule(steps, p.durations.seconds_of(steps), p.g.is_place, p.household),
                      p.durations.tenths_of(steps))


def _check_options(actors: Sequence[str], alias: str, objective: str) -> tuple[str, ...]:
    """The actors in canonical order; ``ValueError`` for no actor, an unknown alias or objective."""
    actors = tuple(a for a in ACTORS if a in actors)
    if not actors:
        raise ValueError("actors must include 'robot' and/or 'human'")
    if alias not in ALIASES:
        raise ValueError(f"unknown planner alias '{alias}'; valid: {', '.join(ALIASES)}")
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown objective '{objective}'; valid: {', '.join(OBJECTIVES)}")
    return actors


def _searched(result: PlanResult, steps: tuple[GroundAction, ...], alias: str, p: _Problem) -> list[Candidate]:
    """The joint search's plans as candidates, redundant steps removed (none if it found no plan)."""
    candidates: list[Candidate] = []
    if result.solved:
        candidates.append((f"joint search ({alias})", eliminate_redundant(p.init, steps, p.goal_ids)))
        for k, (names, _cost) in enumerate(result.earlier):  # anytime: an earlier plan may clean up better
            earlier = tuple(p.g.action(n) for n in names)
            candidates.append((f"joint search ({alias}), plan {k + 1} of {result.plans}",
                               eliminate_redundant(p.init, earlier, p.goal_ids)))
    return candidates


def _more_candidates(solve: SubSolver, sub: SubPlanner, chain: bool, objective: str, actors: tuple[str, ...],
                     instances: tuple[TaskInstance, ...], goal: Goal, fluents: frozenset[str]) -> list[Candidate]:
    """The chained one-task plans or, for the makespan, every task assignment and the handoffs."""
    out: list[Candidate] = []
    if chain and (objective == "cost" or len(actors) < 2):  # for a makespan the assignments replace it
        chained_plan = candidates.chained(solve, actors, instances, goal, fluents)
        if chained_plan is not None:
            out.append(chained_plan)
    if objective == "makespan" and len(actors) == 2:
        out += candidates.makespan_candidates(sub, solve.g, [t.instance for t in instances], goal, fluents)
    return out


def _interleaved(p: _Problem, tried: Sequence[_Evaluated]) -> list[_Evaluated]:
    """Each valid two-actor candidate re-interleaved by start time (:func:`merge_by_time`), where that
    gives another sequence that replays; the schedule decides whether it is shorter."""
    out = []
    seen = {c.steps for c in tried}
    for c in tried:
        if c.schedule is None or len({s.actor for s in c.steps}) < 2:
            continue
        steps = merge_by_time(c.steps, p.init, p.durations.seconds_of(c.steps), p.g.is_place)
        if steps is not None and steps not in seen:
            seen.add(steps)
            out.append(_evaluate(p, f"{c.label}, interleaved by start time", steps))
    return out


def _improved(p: _Problem, tried: Sequence[_Evaluated], budget_s: float) -> list[_Evaluated]:
    """The shortest valid candidates improved by the plan-space local search
    (:mod:`~dataplan_agent.planning.improve`: steps handed over between the actors and reordered, iterated
    with seeded kicks), at most :data:`IMPROVE_STARTS` starts with distinct step queues (a candidate that
    differs only in its walks or hand counts is the same start), each given an equal share of what is left
    of ``budget_s`` CPU seconds; each result re-validated by replay and scheduled like every candidate."""
    deadline = time.process_time() + budget_s
    ordered = sorted((c for c in tried if c.schedule is not None), key=lambda c: (_makespan(c), c.tenths))
    starts: list[_Evaluated] = []
    seen: set[tuple[tuple[tuple[str, ...], ...], ...]] = set()
    for c in ordered:
        key = tuple(queues_of(c.steps).values())
        if key not in seen:
            seen.add(key)
            starts.append(c)
        if len(starts) == IMPROVE_STARTS:
            break
    out = []
    for k, c in enumerate(starts):
        now = time.process_time()
        if now >= deadline:
            break
        share = now + (deadline - now) / (len(starts) - k)
        found = improve(p.g, p.durations, p.init, p.goal_ids, c.steps, bound=_makespan(c), deadline=share, seed=k)
        if found is not None:
            out.append(_evaluate(p, f"{c.label}, improved by local search ({found.moves} moves)", found.steps))
    return out


def _choose(tried: Sequence[_Evaluated], result: PlanResult, objective: str
            ) -> tuple[PlanStatus, _Evaluated | None, str, tuple[tuple[str, float, float], ...]]:
    """Status, the best valid candidate for the objective and its message, and each valid one's figures."""
    valid = [c for c in tried if c.schedule is not None]
    summary = tuple((c.label, round(c.tenths / 10, 1), round(_makespan(c), 1)) for c in valid)
    if not valid:
        status = result.status if not result.solved else PlanStatus.ERROR
        return status, None, result.message if not result.solved else "the planner's plan does not validate", summary
    if objective == "makespan":
        best = min(valid, key=lambda c: (_makespan(c), c.tenths))
    else:
        best = min(valid, key=lambda c: (c.tenths, _makespan(c)))
    message = result.message if best.label == valid[0].label and result.solved else f"objective {objective}: {best.label}"
    return PlanStatus.SOLVED, best, message, summary


def _makespan(c: _Evaluated) -> float:
    assert c.schedule is not None  # only valid candidates are scheduled
    return c.schedule.makespan


def _saved(plan: JointPlan, save: Callable[[JointPlan], None] | None) -> JointPlan:
    if save is not None:
        save(plan)
    return plan


def _finish(p: _Problem, status: PlanStatus, chosen: _Evaluated | None, message: str,
            result: PlanResult | None, timings: dict[str, float], summary: tuple[tuple[str, float, float], ...]
            ) -> JointPlan:
    """The chosen candidate's schedule and replay, as evaluated once, become the plan's steps and validation."""
    steps = chosen.schedule.steps if chosen is not None and chosen.schedule is not None else ()
    check = chosen.check if chosen is not None else None
    timings = {**timings, "total_s": time.perf_counter() - p.t0}
    return JointPlan(status, p.household.name, p.instances, p.actors, p.setting, p.goal, steps, p.operators,
                     timings, message, check, result, summary, chosen.label if chosen is not None else "")


def _unsolvable(household: Household, instances: tuple[TaskInstance, ...], actors: tuple[str, ...],
                setting: str, goal: Goal, operators: int, missing: Sequence[str], t0: float,
                save: Callable[[JointPlan], None] | None) -> JointPlan:
    who = " and ".join(actors)
    hint = "" if len(actors) == 2 else "; the other actor may be able to (try --actors both)"
    elapsed = time.perf_counter() - t0
    plan = JointPlan(PlanStatus.UNSOLVABLE, household.name, instances, actors, setting, goal, (), operators,
                     {"translate_s": elapsed, "search_s": 0.0, "first_plan_s": 0.0, "candidates_s": 0.0,
                      "total_s": elapsed},
                     f"unsolvable: {who} can never make {', '.join(missing)} true{hint}")
    return _saved(plan, save)


@lru_cache(maxsize=1)
def default_planner() -> FastDownward:
    return FastDownward()


def save_plan(plan: JointPlan, g: Grounding, state: frozenset[str], durations: Durations, out: Path) -> None:
    """Write the exact domain and problem used, and ``plan.txt`` if solved, for checking with any PDDL tool.

    Unsolvable, timed-out and failed calls write the domain and problem too (what one wants to inspect
    then), plus ``status.txt`` with the status and message; a stale ``plan.txt`` is removed.
    """
    out.mkdir(parents=True, exist_ok=True)
    (out / "domain.pddl").write_text(g.domain_text or paths.domain_path().read_text())
    (out / "problem.pddl").write_text(write_problem(g, state, plan.goal.facts, durations))
    (out / "status.txt").write_text(f"{plan.status.value}\n{plan.message}\n")
    if not plan.solved:
        (out / "plan.txt").unlink(missing_ok=True)
        return
    cost = durations.tenths_of([s.action for s in plan.steps])
    lines = [f"({s.action.name})" for s in plan.steps] + [f"; cost = {cost} (general cost)"]
    (out / "plan.txt").write_text("\n".join(lines) + "\n")


def plan_single_actor(household: Household | str, fluents: Iterable[str], task_ids: Sequence[str], actor: str,
                      setting: str = DEFAULT_SETTING) -> list[str]:
    """For scripted humans: ``actor``'s own plan for its tasks, as ground action names (empty if none)."""
    plan = plan_joint(household, task_ids, actors=(actor,), setting=setting, state=fluents, alias="lama-first")
    return [s.action.name for s in plan.steps] if plan.solved else []
