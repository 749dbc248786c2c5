"""`dataplan tasks` and `dataplan plan`."""

from __future__ import annotations

import argparse
from typing import Any

from dataplan_agent.commands.common import emit
from dataplan_env.constants import ACTORS, DEFAULT_HOUSEHOLD, DEFAULT_SETTING, SETTINGS


# ------------------------------------------------------------------------------------ tasks
def cmd_tasks(args: argparse.Namespace) -> int:
    from dataplan_env.household import load_household
    from dataplan_env.symbolic.facts import initial_fluents
    from dataplan_env.tasks import goal_for, instances

    household = load_household(args.household)
    state = initial_fluents(household)
    rows = [{"family": t.family, "instance": t.instance, "title": t.title,
             "goal": list(goal_for(household, [t], state).facts)} for t in instances(household)]
    if args.json:
        emit(rows)
    else:
        for r in rows:
            print(f"{r['instance']:40} {r['title']}")
    return 0


# ------------------------------------------------------------------------------------- plan
def _timeline(plan: Any) -> str:
    header = (f"{plan.household}: {', '.join(t.title for t in plan.tasks)}  [{plan.setting}, "
              f"actors: {' + '.join(plan.actors)}]")
    lines = [header]
    for s in sorted(plan.steps, key=lambda s: (s.start, s.index)):
        args = " ".join(s.action.args[1:])
        lines.append(f"  {s.start:7.1f}s  +{s.duration:6.1f}s  {s.actor:5}  {s.action.schema} {args}")
    lines.append(f"status {plan.status.value}: {plan.length} actions, makespan {plan.makespan:.1f} s, "
                 f"sum of costs {plan.cost_s:.1f} s, planned in {plan.timings['total_s']:.3f} s "
                 f"(first plan after {plan.timings.get('first_plan_s', 0.0):.3f} s; {plan.operators} operators)")
    if plan.message:
        lines.append(plan.message)
    return "\n".join(lines)


def cmd_plan(args: argparse.Namespace) -> int:
    from pathlib import Path

    from dataplan_agent.planning import ACTOR_SETS, plan_joint
    from dataplan_env.household import load_household

    household = load_household(args.household)
    starts = {a: p for a, p in (("robot", args.robot_room), ("human", args.human_room)) if p}
    starts = {a: _start_place(household, room) for a, room in starts.items()}
    plan = plan_joint(household, args.tasks, actors=ACTOR_SETS[args.actors], setting=args.setting,
                      starts=starts or None, alias=args.alias, time_limit_s=args.time_limit,
                      objective=args.objective, budget_s=args.budget,
                      save_dir=Path(args.save) if args.save else None)
    if args.json:
        emit(plan.to_json())
    else:
        print(_timeline(plan))
    return 0 if plan.solved else 1


def _start_place(household: Any, room_or_place: str) -> str:
    """``--robot-room kitchen`` starts the actor at the room's first place; a place name works too."""
    from dataplan_env.household import HouseholdError

    if room_or_place in household.place_names:
        return room_or_place
    if room_or_place in household.room_names:
        return household.places_in(room_or_place)[0].name
    valid = ", ".join(household.room_names)
    raise HouseholdError(f"unknown room '{room_or_place}'; valid rooms: {valid} (or a place name)")



class _PlanHelp(argparse.HelpFormatter):
    """``plan --help``: the default budget is read from :mod:`dataplan_agent.planning` when the help is
    shown, so the number lives in one place and ``dataplan --help`` does not import the planner."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = super()._get_help_string(action)
        if text and "{default_budget_s}" in text:
            from dataplan_agent.planning import DEFAULT_BUDGET_S

            text = text.replace("{default_budget_s}", f"{DEFAULT_BUDGET_S:g}")
        return text


def register(sub: Any) -> None:
    t = sub.add_parser("tasks", help="list the task instances a household offers")
    t.add_argument("--household", default=DEFAULT_HOUSEHOLD)
    t.add_argument("--json", action="store_true")
    t.set_defaults(func=cmd_tasks)

    pl = sub.add_parser("plan", help="plan jointly for some tasks and print the timeline", formatter_class=_PlanHelp)
    pl.add_argument("--household", default=DEFAULT_HOUSEHOLD)
    pl.add_argument("--tasks", nargs="+", required=True, help="instance ids or free text")
    pl.add_argument("--actors", choices=("both", *ACTORS), default="both")
    pl.add_argument("--setting", choices=SETTINGS, default=DEFAULT_SETTING)
    pl.add_argument("--robot-room", help="room (or place) where the robot starts")
    pl.add_argument("--human-room", help="room (or place) where the human starts")
    pl.add_argument("--alias", choices=("lama", "lama-first"), default="lama",
                    help="lama: anytime, cost-aware (first plan fast, cheaper ones until --budget); "
                         "lama-first: one greedy search that ignores action costs")
    pl.add_argument("--time-limit", type=float, default=10.0, help="planner time limit for a first plan [s]")
    pl.add_argument("--budget", type=float, default=None,
                    help="lama: stop improving after this many wall seconds from the search's start, once a "
                         "plan exists (default {default_budget_s})")
    pl.add_argument("--objective", choices=("cost", "makespan"), default="cost",
                    help="cost (default): the paper's sum of durations C(pi), also against the chained "
                         "one-task plans; makespan: also try every assignment of the tasks to the actors "
                         "(each planned alone) and handoffs inside a task, and keep the shortest schedule "
                         "(never longer than the best assignment; ~0.7 s CPU for 2 tasks)")
    pl.add_argument("--save", metavar="DIR", help="write domain.pddl, problem.pddl and plan.txt here")
    pl.add_argument("--json", action="store_true")
    pl.set_defaults(func=cmd_plan)
