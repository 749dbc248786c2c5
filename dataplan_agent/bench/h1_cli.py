"""H1 as a registered benchmark: ``dataplan bench h1`` (a sweep, or ``--responses`` scoring), its part of
``bench all`` (both promptings), its report section and figure. The sweep is :mod:`dataplan_agent.bench.h1`."""

from __future__ import annotations

import argparse
import sys
import warnings
from dataclasses import asdict
from pathlib import Path
from typing import Any

from dataplan_agent.bench import h1, paper
from dataplan_agent.bench.protocol import Benchmark, Households, Rows, SuiteContext, Table, num
from dataplan_agent.bench.records import read_rows
from dataplan_agent.commands.common import emit
from dataplan_env.constants import DEFAULT_HOUSEHOLD

__all__ = ["BENCHMARK"]


def command(args: argparse.Namespace, households: Households) -> int:
    from dataplan_agent.commands.anticipation import _quiet_library_logging

    _quiet_library_logging()
    if args.responses or args.ground_truth:
        run, title, by_household = _score_recorded(args, households)
    else:
        run, title, by_household = _sweep(args, households.chosen)
    if args.json:
        emit({"summary": [_summary_json(r.summary) for r in run.reports],
              "by_household": [asdict(h) for h in by_household], "files": [str(p) for p in run.paths]})
    else:
        print(h1.format_summary(run.reports, by_household, title=title))
        print(f"wrote {', '.join(str(p) for p in run.paths)}")
    failed = [t for t in getattr(run, "trials", ()) if t.status == "error"]
    if failed:
        print(f"dataplan: {len(failed)} anticipation call(s) failed (status error, see trials.csv); "
              "they count as zero overlap", file=sys.stderr)
        return 1
    return 0


def _score_recorded(args: argparse.Namespace, households: Households) -> tuple[Any, str, tuple[Any, ...]]:
    """``bench h1 --responses DIR --ground-truth FILE``: the run, its title and (no) household rows."""
    if not (args.responses and args.ground_truth):
        raise ValueError("score recorded responses with both --responses DIR and --ground-truth FILE")
    default = households.chosen[0] if args.households else next(
        h for h in households.every if h.name == DEFAULT_HOUSEHOLD)
    run = h1.score_responses(args.responses, args.ground_truth, args.out, household=default,
                             households=households.every, k=args.k)
    for scenario, respondent, text in run.unresolved:
        print(f"dataplan: warning: ground truth {scenario}/{respondent}: '{text}' is not a task; dropped",
              file=sys.stderr)
    title = f"H1 scores of recorded responses in {args.responses} (ground truth {args.ground_truth})"
    return run, title, ()


def _sweep(args: argparse.Namespace, households: tuple[Any, ...]) -> tuple[Any, str, tuple[Any, ...]]:
    """``bench h1`` over the households' scenarios: the run, its title and the per-household rows."""
    from dataplan_agent.commands.anticipation import _report_warnings

    config = h1.H1Config(llm=args.llm, prompting=args.prompting, repetitions=args.repetitions, k=args.k,
                         kind=args.kind, households=households, model=args.model,
                         recordings_dir=Path(args.recordings) if args.recordings else None,
                         base_url=args.base_url, timeout_s=args.timeout)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = h1.run_h1(config, args.out)
    _report_warnings(caught)
    models = sorted({t.model for t in run.trials})
    title = (f"H1 {args.kind} scenarios: llm {args.llm} (model {', '.join(models)}), prompting "
             f"{args.prompting}, k {args.k}, repetitions {args.repetitions}; ground truth: authored")
    return run, title, run.by_household


def _summary_json(summary: Any) -> dict[str, Any]:
    data = asdict(summary)
    data["mode"] = summary.mode.value
    return data


def add_arguments(p: argparse.ArgumentParser) -> None:
    from dataplan_agent.commands.anticipation import _add_llm_options

    p.add_argument("--out", required=True, help="directory for responses.csv, summary.csv, ...")
    p.add_argument("--repetitions", type=int, default=1, help="calls per scenario (default 1; the paper used 25)")
    p.add_argument("--kind", choices=h1.KINDS, default="anticipation",
                   help="anticipation (H1) or preference-change (re-anticipation, H4's LLM part)")
    p.add_argument("--household", dest="households", default=None,
                   help="only this household's scenarios; with --responses, the household that resolves "
                   f"scenario keys that are not project scenario ids (default {DEFAULT_HOUSEHOLD})")
    p.add_argument("--responses", default=None, help="score recorded responses DIR/<scenario>/<repetition>.txt")
    p.add_argument("--ground-truth", default=None, help="JSON {scenario: {respondent: [task strings]}}")
    _add_llm_options(p)


def run_promptings(context: SuiteContext, out: Path, kind: str, promptings: tuple[str, ...]) -> None:
    """H1's sweep once per prompting (``bench all``); the anticipation kind writes one folder per prompting."""
    for prompting in promptings:
        target = out / prompting if kind == "anticipation" else out
        h1.run_h1(h1.H1Config(llm=context.llm, prompting=prompting, kind=kind, households=context.households),
                  target)


def _load(folder: Path) -> Rows:
    return [r for d in sorted(folder.glob("*")) if d.is_dir() for r in read_rows(d / "summary_by_household.csv")]


def section(rows: Rows) -> Table:
    out = []
    for r in rows:
        ref = paper.H1.get((r["household"], "claude", r["prompting"]))
        out.append([r["household"], r["llm"], r["prompting"], r["n"], num(r["mean_overlap"]),
                    num(r["overlap_ge_50"]), num(r["overlap_ge_75"]),
                    "-" if ref is None else " / ".join(f"{v:.2f}" for v in ref)])
    return ("H1: anticipation overlap", ["household", "anticipator", "prompting", "n", "overlap", ">=50 %",
                                         ">=75 %", "paper, Claude (overlap / >=50 % / >=75 %)"], out)


def figure(rows: Rows, folder: Path) -> Path | None:
    from dataplan_agent.bench import plots

    return plots.h1_table(rows, folder / "h1_table.png")


BENCHMARK = Benchmark(
    name="h1", add_arguments=add_arguments, command=command, suite=lambda context, out: run_promptings(context, out, "anticipation", ("few-shot", "cot")),
    load=_load, section=section, figures=(figure,))
