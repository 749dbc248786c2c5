"""`dataplan scenarios` and `dataplan anticipate` (`dataplan bench h1` is :mod:`dataplan_agent.bench.h1_cli`).

Exit codes: 0 success; 1 the anticipator gave no usable answer; 2 bad input (unknown household or
scenario, missing files), reported by :func:`dataplan_agent.cli.main`.
"""

from __future__ import annotations

import argparse
import logging
import sys
import warnings
from typing import Any

from dataplan_agent.commands.common import emit

LLMS = ("offline", "claude", "replay")
PROMPTINGS = ("few-shot", "cot")
KINDS = ("anticipation", "preference-change")


def _quiet_library_logging() -> None:
    """Warnings reach the user once, as ``dataplan: warning: ...`` (not also via logging's last resort)."""
    logger = logging.getLogger("dataplan_agent")
    if not logger.handlers:
        logger.addHandler(logging.NullHandler())


def _report_warnings(caught: list[warnings.WarningMessage]) -> None:
    for message in dict.fromkeys(str(w.message) for w in caught):
        print(f"dataplan: warning: {message}", file=sys.stderr)


def _scenario_home(scenario: str, household: str | None) -> Any:
    """The household holding ``scenario``: ``household`` if given, else the one whose file defines it."""
    from dataplan_env import paths
    from dataplan_env.household import load_household

    if household is not None:
        home = load_household(household)
        home.scenario(scenario)  # raises, listing the valid ids
        return home
    ids = []
    for name in paths.household_names():
        h = load_household(name)
        ids += [s.id for s in h.scenarios]
        if scenario in ids:
            return h
    from dataplan_env.names import did_you_mean

    raise ValueError(f"no household has a scenario '{scenario}'.{did_you_mean(scenario, ids)}")


# ------------------------------------------------------------------------------------ scenarios
def cmd_scenarios(args: argparse.Namespace) -> int:
    from dataplan_env import paths
    from dataplan_env.household import load_household

    names = [args.household] if args.household else paths.household_names()
    rows = []
    for name in names:
        household = load_household(name)
        for s in household.scenarios_of(args.kind or None):
            table = s.as_dict()
            rows.append({"id": s.id, "kind": s.kind, "household": household.name,
                         **{k: v for k, v in table.items() if k not in ("id", "kind")}})
    if args.json:
        emit(rows)
        return 0
    for r in rows:
        text = r.get("utterance") if r["kind"] == "preference-change" else r.get("description", "")
        after = f" (after {r['after']})" if r.get("after") else ""
        print(f"{r['id']:26} {r['household']:12} {r['kind']:18} {r.get('time_of_day', ''):6} {text}{after}")
    return 0


# ------------------------------------------------------------------------------------ anticipate
def _claude_config(args: argparse.Namespace) -> Any:
    from dataplan_agent.anticipation.claude import ClaudeConfig

    return ClaudeConfig(model=args.model, base_url=args.base_url, timeout_s=args.timeout)


def cmd_anticipate(args: argparse.Namespace) -> int:
    from dataplan_agent.anticipation.factory import make_anticipator
    from dataplan_agent.anticipation.prompts import build_prompt, scenario_context
    from dataplan_env.tasks.catalogue import make_instance

    _quiet_library_logging()
    household = _scenario_home(args.scenario, args.household)
    context = scenario_context(household, args.scenario, utterance=args.utterance)
    prompt = build_prompt(context, prompting=args.prompting, k=args.k)
    if args.show_prompt:
        print(f"--- system\n{prompt.system}\n--- user\n{prompt.user}\n---", file=sys.stderr)
    anticipator = make_anticipator(
        context.household,
        args.llm,
        recordings_dir=args.recordings,
        model=args.model,
        config=_claude_config(args),
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = anticipator.anticipate(prompt, args.k)
    _report_warnings(caught)
    tasks = [t.instance for t in result.tasks]
    if args.json:
        emit(
            {
                "scenario": prompt.scenario_id,
                "household": household.name,
                "prompting": args.prompting,
                "k": args.k,
                "tasks": tasks,
                "hallucinations": list(result.hallucinations),
                "status": result.status.value,
                "model": result.model,
                "fallback": result.fallback,
                "fallback_reason": result.fallback_reason,
                "message": result.message,
            }
        )
    else:
        where = f"{household.name}, {args.prompting}, {result.model}"
        print(f"{prompt.scenario_id} ({where}): {result.status.value}")
        for n, instance in enumerate(tasks, start=1):
            family, *params = instance.split("/")
            print(f"  {n}. {instance:40} {make_instance(family, tuple(params)).title}")
        print(f"hallucinations: {', '.join(result.hallucinations) or 'none'}")
        if result.fallback:
            print(f"fell back to the offline anticipator: {result.fallback_reason}")
        if result.message:
            print(result.message)
    return 0 if result.usable else 1


# ------------------------------------------------------------------------------------ registration
def _add_llm_options(p: argparse.ArgumentParser) -> None:
    from dataplan_agent.anticipation.base import DEFAULT_MODEL

    p.add_argument(
        "--llm",
        choices=LLMS,
        default="offline",
        help="anticipator: offline (default, no network), claude (needs $ANTHROPIC_API_KEY; falls "
        "back to offline), replay (recorded claude answers)",
    )
    p.add_argument(
        "--prompting", choices=PROMPTINGS, default="few-shot", help="prompt template (default few-shot)"
    )
    p.add_argument("--k", type=int, default=4, help="number of tasks to anticipate (default 4)")
    p.add_argument("--model", default=DEFAULT_MODEL, help=f"Claude model id (default {DEFAULT_MODEL})")
    p.add_argument(
        "--recordings",
        default=None,
        help="recordings directory for claude/replay (default $DATAPLAN_RECORDINGS or "
        "recordings/anticipation in the user's data folder)",
    )
    p.add_argument(
        "--base-url", default=None, help="Anthropic API root (default $ANTHROPIC_BASE_URL or the SDK's)"
    )
    p.add_argument("--timeout", type=float, default=30.0, help="Claude request timeout [s] (default 30)")
    p.add_argument("--json", action="store_true", help="print one JSON document")


def register(sub: Any) -> None:
    s = sub.add_parser("scenarios", help="list the anticipation and preference-change scenarios")
    s.add_argument("--household", default=None, help="one household (default: all)")
    s.add_argument("--kind", choices=KINDS, default=None)
    s.add_argument("--json", action="store_true", help="print a JSON list of scenario objects")
    s.set_defaults(func=cmd_scenarios)

    a = sub.add_parser("anticipate", help="anticipate the next tasks in a scenario")
    a.add_argument("--household", default=None, help="the household (default: the one defining --scenario)")
    a.add_argument("--scenario", required=True, help="a scenario id (see `dataplan scenarios`)")
    a.add_argument(
        "--utterance", default=None, help='re-anticipate after the user says this ("Guests are coming over")'
    )
    a.add_argument("--show-prompt", action="store_true", help="print the prompt to stderr")
    _add_llm_options(a)
    a.set_defaults(func=cmd_anticipate)
