"""`dataplan simulate` (open-loop plan execution with a scripted human) and `dataplan demo`
(one DaTAPlan episode: anticipate offline -> plan jointly -> execute with the human in the env, monitor
and replan; ``--policy open-loop`` for the plan-once robot)."""

from __future__ import annotations

import argparse
from typing import Any

from dataplan_agent.commands.common import emit, seed_arg
from dataplan_env.constants import DEFAULT_HOUSEHOLD, DEFAULT_SETTING, SETTINGS


def _interrupt(text: str) -> tuple[float, str, list[str]]:
    """``"TIME:UTTERANCE"`` or ``"TIME:UTTERANCE:task1,task2"`` -> (seconds, utterance, new tasks)."""
    parts = text.split(":", 2)
    try:
        when = float(parts[0])
    except ValueError:
        raise ValueError(f"--interrupt '{text}': expected TIME:UTTERANCE[:task,task], TIME in seconds") from None
    if len(parts) < 2 or not parts[1].strip():
        raise ValueError(f"--interrupt '{text}': the utterance is missing (TIME:UTTERANCE)")
    tasks = [t for t in parts[2].split(",") if t] if len(parts) == 3 else []
    return when, parts[1].strip(), tasks


def _tasks_for_utterance(household: Any, utterance: str) -> list[str]:
    """The human's new tasks after ``utterance`` when ``--interrupt`` names none: those of the
    household's preference-change scenario with the same utterance, else what the offline model
    reads into it (its cue words, e.g. guests -> decorate, serve a drink, vacuum the living room)."""
    from dataplan_agent.anticipation import build_prompt, make_anticipator
    from dataplan_agent.anticipation.prompts import context_from_state
    said = utterance.strip().rstrip(".!").lower()
    for s in household.scenarios_of("preference-change"):
        if (s.utterance or "").strip().rstrip(".!").lower() == said:
            return list(s.expected)
    result = make_anticipator(household, "offline").anticipate(
        build_prompt(context_from_state(household, utterance=utterance)), 4)
    if not result.tasks:
        raise ValueError(f"--interrupt: no tasks follow from '{utterance}'; name them (TIME:UTTERANCE:task,task)")
    return [t.instance for t in result.tasks]


def cmd_simulate(args: argparse.Namespace) -> int:
    from dataplan_agent.simulate import format_timeline, simulate
    from dataplan_env.household import resolve_household

    household = resolve_household(args.household)  # once: the value travels from here
    interrupts = [_interrupt(i) for i in args.interrupt]
    interrupts = [(t, u, tasks or _tasks_for_utterance(household, u)) for t, u, tasks in interrupts]
    result = simulate(household, args.tasks, human=args.human, pickup_failures=args.pickup_failures,
                      interrupts=interrupts, setting=args.setting, seed=args.seed, objective=args.objective,
                      **_planner_kwargs(args), **_sim_kwargs(args))
    if args.json:
        emit({k: v for k, v in result.items() if k != "timeline"})
    else:
        print(format_timeline(result))
    return 0 if result["success"] else 1


def cmd_demo(args: argparse.Namespace) -> int:
    """Anticipate the human's next tasks (offline), plan jointly for them, run the episode.

    ``--policy dataplan`` (default) runs :class:`~dataplan_agent.policies.dataplan.DaTAPlanRobot` (it
    anticipates, plans, monitors and replans itself); ``--policy open-loop`` anticipates once here and runs
    :class:`~dataplan_agent.policies.open_loop.OpenLoopRobot` for those tasks (no monitoring).
    """
    import dataplan_env
    from dataplan_agent.anticipation import make_anticipator, scenario_context
    from dataplan_agent.simulate import finish_video, format_timeline, start_video
    from dataplan_env.household import resolve_household

    household = resolve_household(args.household)  # once: the value travels from here
    openings = household.scenarios_of("anticipation")
    if not args.scenario and not openings:
        raise ValueError(f"{household.name} defines no anticipation [[scenarios]]; name one with --scenario")
    scenario = args.scenario or openings[0].id
    # a preference-change scenario runs its predecessor first; its utterance comes as an interrupt
    context = scenario_context(household, household.opening_scenario(scenario).id)
    print(f"{household.name}, scenario {scenario} at {context.time_of_day}: {context.description}")
    anticipator = make_anticipator(household, "offline")
    sim_kw = _sim_kwargs(args)
    video = sim_kw.pop("video")
    env = dataplan_env.make("household-v0", household=household, scenario=scenario, setting=args.setting, **sim_kw)
    recorder = start_video(env, video)
    run = _demo_open_loop if args.policy == "open-loop" else _demo_dataplan
    record, solved, final = run(args, env, anticipator, context, scenario)
    finish_video(env, recorder, video)
    print(format_timeline(record.as_dict()))
    true_tasks = set(record.tasks)
    print(f"the human's true tasks: {', '.join(record.tasks)}")
    print(f"completed: {', '.join(record.completed_tasks) or 'none'}; anticipated {len(true_tasks & set(final))}"
          f" of {len(true_tasks)} true tasks")
    return 0 if solved else 1


def _demo_open_loop(args: argparse.Namespace, env: Any, anticipator: Any, context: Any,
                    scenario: str) -> tuple[Any, bool, list[str]]:
    """Anticipate once, plan once, execute open loop; (record, solved, anticipated tasks)."""
    from dataplan_agent.anticipation import build_prompt
    from dataplan_agent.policies.open_loop import OpenLoopRobot
    from dataplan_env.env.runner import run_episode
    from dataplan_env.humans import make_human

    anticipation = anticipator.anticipate(build_prompt(context, prompting="few-shot", k=4), 4)
    predicted = [t.instance for t in anticipation.tasks]
    print(f"anticipated ({anticipation.model}, {anticipation.status.value}): {', '.join(predicted)}")
    robot = OpenLoopRobot(predicted, objective=args.objective, **_planner_kwargs(args))
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=args.seed)
    plan = robot.plan
    print(f"joint plan: {plan.status.value}, {plan.length} actions, makespan {plan.makespan:.1f} s, sum of "
          f"costs {plan.cost_s:.1f} s ({plan.timings['total_s']:.2f} s to plan, objective {args.objective})")
    return record, plan.solved, predicted


def _demo_dataplan(args: argparse.Namespace, env: Any, anticipator: Any, context: Any,
                   scenario: str) -> tuple[Any, bool, list[str]]:
    """The DaTAPlan robot's episode, and what it anticipated and planned; (record, solved, final tasks)."""
    from dataplan_agent.policies.dataplan import DaTAPlanRobot
    from dataplan_env.env.runner import run_episode
    from dataplan_env.humans import make_human

    robot = DaTAPlanRobot(anticipator, k=4, scenario=scenario, objective=args.objective, **_planner_kwargs(args))
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=args.seed)
    log = robot.record
    print(f"anticipated ({getattr(anticipator, 'model', 'offline')}, {log.anticipations[0].status}): "
          f"{', '.join(log.anticipated)}")
    p0 = log.plans[0] if log.plans else None
    if p0 is None:
        print("joint plan: none (nothing anticipated)")
    else:
        print(f"joint plan: {p0.status}, {p0.length} actions, makespan {p0.makespan:.1f} s, sum of costs "
              f"{p0.cost_s:.1f} s ({p0.planning_s:.2f} s to plan, objective {args.objective})")
    reasons = ", ".join(f"{p.reason} at {p.time:.1f} s" for p in log.replans)
    print(f"replans: {log.n_replans}{' (' + reasons + ')' if reasons else ''}; planning {log.planning_s:.2f} s "
          f"in total")
    for again in log.anticipations[1:]:
        print(f"re-anticipated at {again.time:.1f} s after \"{again.utterance}\" ({again.status}): "
              f"{', '.join(again.tasks) or 'none'}")
    return record, p0 is not None and p0.status == "solved", list(log.final_tasks)


def _sim_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """``--sim/--mode/--camera/--avoidance/--video`` as keywords (only the ones given)."""
    out: dict[str, Any] = {"sim": args.sim, "video": args.video}
    if args.video and args.sim != "mujoco":
        raise ValueError("--video needs the MuJoCo embodiment: add --sim mujoco")
    for name in ("mode", "camera"):
        if getattr(args, name) is not None:
            out[name] = getattr(args, name)
    if args.avoidance:
        out["avoidance"] = True
    return out


def _planner_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    if not args.budget > 0:
        raise ValueError(f"--budget must be a positive number of seconds, got {args.budget:g}")
    return {"alias": args.alias, "budget_s": args.budget}


def _add_planner_options(p: Any) -> None:
    from dataplan_agent.fast_downward.aliases import POLICY_BUDGET_S

    p.add_argument("--alias", choices=("lama", "lama-first"), default="lama",
                   help="the robot's search: lama (anytime, cost-aware, stopped by --budget) or lama-first "
                        "(one greedy search that ignores costs; episodes reproducible bit for bit)")
    p.add_argument("--budget", type=float, default=POLICY_BUDGET_S,
                   help=f"lama: CPU seconds to improve each plan (default {POLICY_BUDGET_S:g})")


def _add_sim_options(p: Any) -> None:
    p.add_argument("--sim", choices=("symbolic", "mujoco"), default="symbolic",
                   help="mujoco: act the episode out with the Fetch robot and the CMU human")
    p.add_argument("--mode", choices=("kinematic", "hybrid"), help="--sim mujoco: hybrid simulates the items")
    p.add_argument("--camera", choices=("overview", "follow"), help="--sim mujoco: the video's camera")
    p.add_argument("--avoidance", action="store_true", help="the robot stops for a passing human")
    p.add_argument("--video", metavar="FILE.mp4", help="--sim mujoco: write a video of the whole episode")


def register(sub: Any) -> None:
    s = sub.add_parser("simulate", help="plan jointly, run the episode with a scripted human, print it")
    s.add_argument("--household", default=DEFAULT_HOUSEHOLD)
    s.add_argument("--tasks", nargs="+", required=True, help="instance ids or free text")
    s.add_argument("--human", default="plan-following",
                   choices=("plan-following", "collaborative", "random", "idle", "independent"))
    s.add_argument("--pickup-failures", type=int, default=0, metavar="K",
                   help="the human's first K pick-up attempts fail")
    s.add_argument("--interrupt", action="append", default=[], metavar="TIME:UTTERANCE[:TASKS]",
                   help="a preference change at TIME seconds; TASKS (comma-separated ids) become the human's "
                        "(default: the matching scenario's, else the offline model's reading of the utterance)")
    s.add_argument("--setting", choices=SETTINGS, default=DEFAULT_SETTING)
    s.add_argument("--seed", type=seed_arg, default=0)
    s.add_argument("--objective", choices=("cost", "makespan"), default="cost",
                   help="cost: the paper's sum of durations (often one actor does it all); makespan: the "
                        "shortest schedule")
    s.add_argument("--json", action="store_true")
    _add_planner_options(s)
    _add_sim_options(s)
    s.set_defaults(func=cmd_simulate)

    d = sub.add_parser("demo", help="one DaTAPlan episode: anticipate (offline), plan jointly, collaborate")
    d.add_argument("--household", default=DEFAULT_HOUSEHOLD)
    d.add_argument("--scenario", help="a scenario id (default: the household's first anticipation scenario)")
    d.add_argument("--setting", choices=SETTINGS, default=DEFAULT_SETTING)
    d.add_argument("--objective", choices=("cost", "makespan"), default="makespan")
    d.add_argument("--policy", choices=("dataplan", "open-loop"), default="dataplan",
                   help="dataplan: monitor, replan and re-anticipate; open-loop: plan once, execute")
    d.add_argument("--seed", type=seed_arg, default=0)
    _add_planner_options(d)
    _add_sim_options(d)
    d.set_defaults(func=cmd_demo)
