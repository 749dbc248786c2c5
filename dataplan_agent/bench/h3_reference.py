"""H3's reference row: an external temporal planner, Aries (``up-aries``, through unified-planning), on a
durative-action version of the joint domain (the optional ``reference`` extra; ``make reference``).

* :func:`durative_problem`: the household's PDDL domain and a problem for one start state and goal,
  read by unified-planning's PDDL reader, each action made durative: its duration is its cost (the
  same durations table in tenths of a second, the integer durations Aries supports), its
  preconditions hold at the start, its effects at the end, and the env's interference rule becomes
  locks: an actor does one action at a time (``busy``), and an item, container or tool an action
  touches is locked while it runs (``locked-<type>``).  The objective is the makespan.  To keep the
  problem within reach, only the objects (items and places) the goal, the actors' start places or
  the given plans (our candidates, e.g. the baseline's own plans) mention are kept, with every room
  and count: Aries may still hand any step on them to either actor and order them freely.
* :func:`solve`: Aries' anytime planner with a wall-clock budget (a separate process, its binary
  shipped in the wheel: nothing is downloaded); the last (shortest) plan found in time is kept.
* :func:`reference_makespan`: that plan's actions ordered by start time, replayed on the project's
  own semantics and scheduled by the same partial order as every H3 plan, so its makespan is
  measured exactly like ours; a plan that does not replay counts as none, with the reason.
"""

from __future__ import annotations

import csv
import threading
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dataplan_env import paths
from dataplan_env.errors import ToolError
from dataplan_env.symbolic.durations import Durations
from dataplan_env.symbolic.facts import HANDS, split_fact
from dataplan_env.symbolic.ground import GroundAction, Grounding

__all__ = ["ReferenceResult", "available", "durative_problem", "reference_makespan", "reference_table", "solve"]

PREFIX = "o-"  # object names of the problem text: several objects share a predicate's or action's name
SHARED_TYPES = ("place", "appliance", "room", "count", "actor")  # never locked (the actor: ``busy``)
ALWAYS_KEPT = ("room", "count", "actor")  # places are kept when the goal, a plan or a start mentions them
MAX_TENTHS = 1_000_000  # an upper bound of every duration [0.1 s] (Aries wants bounded integer types)
_LOCK = threading.Lock()  # unified-planning's environment is global: one problem built at a time


def available() -> str | None:
    """``None`` when ``unified-planning`` and ``up-aries`` import, else what to install."""
    try:
        import unified_planning  # noqa: F401
        import up_aries  # noqa: F401
    except ImportError as e:
        return f"the reference planner is not installed ({e.name}): pip install 'dataplan[reference]' (make reference)"
    return None


def _atom(fact: str) -> str:
    t = split_fact(fact)
    return "(" + " ".join([t[0], *(PREFIX + x for x in t[1:])]) + ")"


def _problem_text(g: Grounding, fluents: Iterable[str], goal: Sequence[str], durations: Durations,
                  keep: set[str]) -> str:
    def kept(names: Iterable[str]) -> bool:
        return all(x in keep or g.objects.get(x) in ALWAYS_KEPT or x in HANDS for x in names)

    by_type: dict[str, list[str]] = {}
    for obj, typ in g.objects.items():
        if kept((obj,)):
            by_type.setdefault(typ, []).append(PREFIX + obj)
    facts = [f for f in sorted(set(fluents) | set(g.statics)) if kept(split_fact(f)[1:])]
    costs = dict.fromkeys(
        f"(= ({a.cost_term[0]} {' '.join(PREFIX + x for x in a.cost_term[1])}) {durations.tenths[i]})"
        for i, a in enumerate(g.actions) if kept(a.args))
    objects = "\n".join(f"{' '.join(sorted(v))} - {t}" for t, v in sorted(by_type.items()))
    return (f"(define (problem reference) (:domain dataplan-household)\n(:objects {objects})\n"
            f"(:init {chr(10).join(_atom(f) for f in facts)}\n{chr(10).join(costs)}\n(= (total-cost) 0))\n"
            f"(:goal (and {' '.join(_atom(f) for f in goal)}))\n(:metric minimize (total-cost)))\n")


def durative_problem(g: Grounding, fluents: Iterable[str], goal: Sequence[str], durations: Durations,
                     plans: Iterable[Sequence[GroundAction]] = ()) -> Any:
    """The durative unified-planning problem (module docstring) for ``goal`` from ``fluents``."""
    import unified_planning.shortcuts as up
    from unified_planning.io import PDDLReader

    keep = {x for f in goal for x in split_fact(f)[1:]} | {x for p in plans for a in p for x in a.args}
    keep |= {t[2] for f in fluents if (t := split_fact(f))[0] == "at" and g.objects.get(t[1]) == "actor"}
    with _LOCK:
        env = up.get_environment()
        env.error_used_name = False  # the domain has an action and a type both called "place"
        env.credits_stream = None
        read = PDDLReader(environment=env).parse_problem_string(
            g.domain_text or paths.domain_path().read_text(), _problem_text(g, fluents, goal, durations, keep))
        costs = read.quality_metrics[0].costs
        out = up.Problem("dataplan-durative", environment=env)
        numeric = {}  # the duration functions, as integers (tenths of a second: Aries wants integer durations)
        for f in read.fluents:
            if f.type.is_bool_type():
                out.add_fluent(f, default_initial_value=False)
            elif f.name != "total-cost":
                numeric[f.name] = up.Fluent(f.name, up.IntType(0, MAX_TENTHS), f.signature)
                out.add_fluent(numeric[f.name], default_initial_value=0)
        out.add_objects(read.all_objects)
        busy = up.Fluent("busy", up.BoolType(), a=read.user_type("actor"))
        out.add_fluent(busy, default_initial_value=False)
        locks: dict[str, Any] = {}
        for act in read.actions:
            out.add_action(_durative(up, act, costs[act], numeric, busy, locks, out))
        for f, v in read.explicit_initial_values.items():
            name = f.fluent().name
            if f.fluent().type.is_bool_type():
                out.set_initial_value(f, v)
            elif name in numeric:
                out.set_initial_value(numeric[name](*f.args), int(v.constant_value()))
        for goal_expr in read.goals:
            out.add_goal(goal_expr)
        out.add_quality_metric(up.MinimizeMakespan())
    return out


def _durative(up: Any, act: Any, cost: Any, numeric: dict[str, Any], busy: Any, locks: dict[str, Any],
              problem: Any) -> Any:
    params = {p.name: p.type for p in act.parameters}
    da = up.DurativeAction(act.name, **params)
    sub = {act.parameter(n): da.parameter(n) for n in params}
    env = problem.environment
    if not cost.is_fluent_exp():
        raise ToolError(f"action {act.name}: its cost {cost} is not one function value")
    da.set_fixed_duration(numeric[cost.fluent().name](*(env.substituter.substitute(x, sub) for x in cost.args)))
    for c in act.preconditions:
        da.add_condition(up.StartTiming(), env.substituter.substitute(c, sub))
    for e in act.effects:
        da.add_effect(up.EndTiming(), env.substituter.substitute(e.fluent, sub),
                      env.substituter.substitute(e.value, sub))
    for p in act.parameters:
        typ = p.type.name
        if typ == "actor":
            lock = busy(da.parameter(p.name))
        elif typ in SHARED_TYPES:
            continue
        else:
            if typ not in locks:
                locks[typ] = up.Fluent(f"locked-{typ}", up.BoolType(), x=p.type)
                problem.add_fluent(locks[typ], default_initial_value=False)
            lock = locks[typ](da.parameter(p.name))
        da.add_condition(up.StartTiming(), up.Not(lock))
        da.add_effect(up.StartTiming(), lock, True)
        da.add_effect(up.EndTiming(), lock, False)
    return da


@dataclass(frozen=True)
class ReferenceResult:
    makespan: float | None  # [s] by the project's schedule of the plan's actions; None: no valid plan in time
    reason: str  # "" when solved
    plans: int  # plans Aries reported in the budget
    aries_makespan: float | None  # [s] Aries' own timing of the kept plan


def solve(problem: Any, budget_s: float) -> tuple[list[tuple[float, str, tuple[str, ...]]], float | None, int]:
    """Aries' anytime plans within ``budget_s`` wall seconds: the last one as (start [s], schema, args)
    sorted by start time, its makespan [s] in Aries' timing, and how many plans it reported."""
    import unified_planning.shortcuts as up
    from unified_planning.engines import PlanGenerationResultStatus as Status

    best: list[tuple[float, str, tuple[str, ...]]] = []
    span, count = None, 0
    try:
        with up.AnytimePlanner(name="aries", problem_kind=problem.kind) as planner:
            for result in planner.get_solutions(problem, timeout=budget_s):
                if result.status in (Status.INTERMEDIATE, Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY) \
                        and result.plan is not None:
                    count += 1
                    steps = [(float(start), a.action.name, tuple(str(x)[len(PREFIX):] for x in a.actual_parameters))
                             for start, a, dur in result.plan.timed_actions]
                    best = sorted(steps)
                    span = max((float(s) + float(d) for s, _a, d in result.plan.timed_actions), default=0.0)
    except Exception as e:  # the engine's own failures (its server process, its protocol): a tool error
        raise ToolError(f"the reference planner (Aries) failed: {e}") from e
    return best, span, count


def reference_makespan(g: Grounding, durations: Durations, fluents: Iterable[str], goal: Sequence[str],
                       budget_s: float, plans: Iterable[Sequence[GroundAction]] = ()) -> ReferenceResult:
    """Aries' makespan for ``goal`` from ``fluents`` under the project's semantics (module docstring)."""
    from dataplan_agent.planning.schedule import schedule
    from dataplan_env.symbolic.replay import replay

    fluents = frozenset(fluents)
    problem = durative_problem(g, fluents, goal, durations, plans)
    steps, aries_span, count = solve(problem, budget_s)
    if count == 0:
        return ReferenceResult(None, f"no plan within {budget_s:g} s", 0, None)
    ground = []
    for _start, schema, args in steps:
        ground.append(g.action(f"{schema} {' '.join(args)}"))
    check = replay(g, g.state_of(fluents), ground, [g.index[f] for f in goal])
    if not check.valid:
        return ReferenceResult(None, f"its plan does not replay: {check.failure}", count,
                               None if aries_span is None else aries_span / 10)
    span = schedule(ground, durations.seconds_of(ground), g.is_place).makespan
    return ReferenceResult(round(span, 1), "", count, None if aries_span is None else round(aries_span / 10, 1))


def reference_table(root: Path) -> tuple[str, list[str], list[list[str]]] | None:
    """The report's reference rows from ``root/h3-reference/trials.csv`` (``benchmarks/h3_reference.py``),
    one per cell: how many goals Aries solved in its budget, our mean zeta against it, why not (None if
    that file is absent)."""
    path = root / "h3-reference" / "trials.csv"
    if not path.is_file():
        return None
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    out = []
    for key in dict.fromkeys((r["household"], r["setting"], r["robot_room"], r["human_room"]) for r in rows):
        mine = [r for r in rows if (r["household"], r["setting"], r["robot_room"], r["human_room"]) == key]
        zetas = [float(r["zeta_reference"]) for r in mine if r["zeta_reference"]]
        reasons = sorted({r["reference_reason"] for r in mine if r["reference_reason"]})
        out.append([*key, str(len(mine)), str(len(zetas)), f"{sum(zetas) / len(zetas):.3f}" if zetas else "-",
                    str(sum(z < 1 for z in zetas)), mine[0]["budget_s"], "; ".join(reasons) or "-"])
    return ("H3 reference: our makespan plan against Aries (up-aries, durative domain) on the same goals",
            ["household", "setting", "robot room", "human room", "goals", "Aries solved", "mean zeta vs Aries",
             "ours shorter", "Aries budget s", "why not solved"], out)
