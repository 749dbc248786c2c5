"""``DIR/report.md`` and ``DIR/figures/*.png`` from the CSV files of ``dataplan bench all`` (and nothing else).

Layout read: ``DIR/h1/<prompting>/summary_by_household.csv``, ``DIR/h2/summary.csv``, ``DIR/h3/summary.csv``,
``DIR/h4/summary.csv``, ``DIR/preference/summary.csv``, ``DIR/preference/anticipation/summary_by_household.csv``,
``DIR/collision/summary.csv`` (the paper has no collision figures)
and ``DIR/run.json`` (machine, versions, revision, timings; written by the suite). A missing part is
reported as missing. Every table is built by :func:`tables` from the summary rows, so a test can
recompute it; numbers are printed to 3 decimals.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

from dataplan_agent.bench import paper, plots
from dataplan_agent.bench.records import read_rows

__all__ = ["Table", "differences", "tables", "write_report"]

Rows = list[dict[str, str]]
Table = tuple[str, list[str], list[list[str]]]  # title, header, rows of cells


def num(text: str | float | None, digits: int = 3) -> str:
    """A number cell: ``-`` for missing."""
    if text in ("", None):
        return "-"
    return f"{float(text):.{digits}f}"


def pm(mean: str | float | None, std: str | float | None) -> str:
    return "-" if mean in ("", None) else f"{num(mean)} ± {num(std)}"


def _summary(path: Path, header: tuple[str, ...]) -> Rows:
    """A summary file's rows, refusing one written by another version (other columns)."""
    rows = read_rows(path)
    if rows and tuple(rows[0]) != header:
        part = path.parent.name
        raise ValueError(f"{path} has the columns of another version of the benchmark; re-run it "
                         f"(`dataplan bench {part} --out {path.parent}` summarises the existing trials.csv)")
    return rows


def load(root: Path) -> dict[str, Rows]:
    """Every summary the report uses, by part name (an empty list when a part was not run)."""
    from dataplan_agent.bench import collision, h2, h3, h4, preference

    h1 = [r for d in sorted((root / "h1").glob("*")) if d.is_dir()
          for r in read_rows(d / "summary_by_household.csv")]
    return {"h1": h1, "h2": _summary(root / "h2" / "summary.csv", h2.SUMMARY_HEADER),
            "h3": _summary(root / "h3" / "summary.csv", h3.SUMMARY_HEADER),
            "h4": _summary(root / "h4" / "summary.csv", h4.SUMMARY_HEADER),
            "pref": _summary(root / "preference" / "summary.csv", preference.SUMMARY_HEADER),
            "pref_anticipation": read_rows(root / "preference" / "anticipation" / "summary_by_household.csv"),
            "collision": _summary(root / "collision" / "summary.csv", collision.SUMMARY_HEADER)}


def _h1(rows: Rows) -> Table:
    out = []
    for r in rows:
        ref = paper.H1.get((r["household"], "claude", r["prompting"]))
        out.append([r["household"], r["llm"], r["prompting"], r["n"], num(r["mean_overlap"]),
                    num(r["overlap_ge_50"]), num(r["overlap_ge_75"]),
                    "-" if ref is None else " / ".join(f"{v:.2f}" for v in ref)])
    return ("H1: anticipation overlap", ["household", "anticipator", "prompting", "n", "overlap", ">=50 %",
                                         ">=75 %", "paper, Claude (overlap / >=50 % / >=75 %)"], out)


def _h2(rows: Rows) -> Table:
    out = []
    for r in rows:
        at4 = r["level"] == "4" and r["household"] in paper.H2_COST_DROP
        out.append([r["household"], r["level"], r["n"], pm(r["cost_ratio"], r["cost_ratio_std"]),
                    pm(r["length_ratio"], r["length_ratio_std"]), pm(r["makespan_ratio"], r["makespan_ratio_std"]),
                    pm(r["planning_ratio"], r["planning_ratio_std"]), r["cost_above_baseline"],
                    num(1 - paper.H2_COST_DROP[r["household"]]) if at4 else "-",
                    num(1 - paper.H2_LENGTH_DROP[r["household"]]) if at4 else "-"])
    return ("H2: ratios to one task at a time (mean ± std over scenarios)",
            ["household", "level", "n", "cost", "plan length", "makespan", "planning time",
             "cost > chained", "paper cost", "paper length"], out)


def _h3(rows: Rows) -> Table:
    out = []
    for r in rows:
        ref = paper.H3.get((r["human_room"], r["robot_room"], r["setting"]))
        out.append([r["household"], r["objective"], r["setting"], r["robot_room"], r["human_room"], r["n"],
                    pm(r["zeta_best"], r["zeta_best_std"]), num(r["zeta_best_below_1"]), r["n_fixed"],
                    pm(r["zeta_fixed"], r["zeta_fixed_std"]), pm(r["zeta_single"], r["zeta_single_std"]),
                    pm(r["zeta_cost_best"], r["zeta_cost_best_std"]), pm(r["zeta_cost_fixed"], r["zeta_cost_fixed_std"]),
                    num(ref)])
    return ("H3: zeta = makespan with collaboration / without (mean ± std over goals)",
            ["household", "objective", "setting", "robot room", "human room", "n", "zeta best assignment",
             "share < 1", "n fixed", "zeta fixed assignment", "zeta single actor", "cost zeta best",
             "cost zeta fixed", "paper zeta"], out)


def _h4(rows: Rows) -> Table:
    out = []
    for r in rows:
        if r["errors"] == "all":
            ref = paper.H4_ALL.get(int(r["n_tasks"]))
            paper_cell = "-" if ref is None else f"{ref[0] / 100:.3f} ± {ref[1] / 100:.3f}"
        else:
            ref = paper.H4.get((int(r["n_tasks"]), int(r["errors"])))
            paper_cell = "-" if ref is None else f"{ref[0]:.3f} ± {ref[1]:.3f}"
        out.append([r["household"], r["n_tasks"], r["errors"], r["n"], r["adaptive_failed"],
                    pm(r["fraction"], r["fraction_std"]), paper_cell, num(r["adaptive_success"]), num(r["replans"]),
                    num(r["baseline_replans"])])
    return ("H4: fraction of the goal's tasks done without adaptation, in the adaptive run's time",
            ["household", "tasks", "errors", "n", "adaptive failed", "fraction (ours)", "paper",
             "adaptive success", "adaptive replans", "baseline replans"], out)


def _pref(rows: Rows, anticipation: Rows) -> Table:
    out = [[r["household"], r["llm"], r["n"], pm(r["overlap"], r["overlap_std"]), num(r["revised_goal_reached"]),
            num(paper.REPROMPT_OVERLAP["claude"])] for r in rows]
    out += [[r["household"], f"{r['llm']} ({r['prompting']}, anticipation only)", r["n"], num(r["mean_overlap"]),
             "-", num(paper.REPROMPT_OVERLAP["claude"])] for r in anticipation]
    return ("Preference change: re-anticipation overlap and episodes reaching the revised goal",
            ["household", "anticipator", "n", "overlap", "revised goal reached", "paper overlap (Claude)"], out)


def _collision(rows: Rows) -> Table:
    out = [[r["household"], r["setting"], r["n"], r["potential_collisions"], r["kept_clearance"],
            num(r["watch_min_separation_m"]), num(r["avoid_min_separation_m"]), num(r["robot_yield_s"]),
            num(r["makespan_ratio"])] for r in rows]
    return ("Collision avoidance: potential collisions (separation below the clearance) and the robot yielding",
            ["household", "setting", "n", "potential collisions", "of which kept clearance",
             "min separation watching [m]", "min separation avoiding [m]", "robot yield [s]",
             "makespan ratio"], out)


def tables(parts: dict[str, Rows]) -> dict[str, Table]:
    """The report's tables from the summaries (see :func:`load`)."""
    return {"h1": _h1(parts["h1"]), "h2": _h2(parts["h2"]), "h3": _h3(parts["h3"]), "h4": _h4(parts["h4"]),
            "preference": _pref(parts["pref"], parts["pref_anticipation"]),
            "collision": _collision(parts.get("collision", []))}


def differences(parts: dict[str, Rows]) -> list[str]:
    """Plain statements of where our figures agree with the paper's and where not, with the numbers."""
    out = []
    for r in parts["h2"]:
        if r["level"] == "4" and r["cost_ratio"]:
            change = float(r["cost_ratio"]) - 1
            ref = paper.H2_COST_DROP.get(r["household"])
            out.append(f"H2 {r['household']}: level-4 cost ratio {float(r['cost_ratio']):.3f} "
                       f"({100 * abs(change):.1f} % {'lower' if change < 0 else 'higher'} than one task at a time; "
                       f"paper: {'-' if ref is None else f'{100 * ref:.1f} % lower'}); "
                       f"{r['cost_above_baseline']} of {r['n']} scenario(s) cost more than the chained plans.")
    for household, objective in dict.fromkeys((r["household"], r["objective"]) for r in parts["h3"]):
        mine = [r for r in parts["h3"] if (r["household"], r["objective"]) == (household, objective)]
        below = sum(r["zeta_best"] != "" and float(r["zeta_best"]) < 1 for r in mine)
        fixed = sum(r["zeta_fixed"] != "" and float(r["zeta_fixed"]) < 1 for r in mine)
        cost = sum(r["zeta_cost_fixed"] != "" and float(r["zeta_cost_fixed"]) < 1 for r in mine)
        out.append(f"H3 {household} (objective {objective}): mean makespan zeta < 1 in {below} of {len(mine)} cells "
                   f"against the best assignment and {fixed} of {len(mine)} against the fixed one; the cost zeta "
                   f"(fixed assignment) < 1 in {cost} of {len(mine)} (paper: 32 of 32).")
    for household in dict.fromkeys(r["household"] for r in parts["h4"]):
        for n in sorted({int(r["n_tasks"]) for r in parts["h4"] if r["household"] == household}):
            series = [(int(r["errors"]), float(r["fraction"])) for r in parts["h4"]
                      if r["household"] == household and int(r["n_tasks"]) == n and r["errors"] != "all"
                      and r["fraction"] != ""]
            values = [f for _, f in sorted(series)]
            falls = all(a >= b for a, b in itertools.pairwise(values))
            out.append(f"H4 {household}, {n} task(s): fraction by errors {', '.join(f'{v:.2f}' for v in values)}: "
                       f"{'does not rise' if falls else 'does NOT fall monotonically'} as errors increase.")
    return out


def markdown(table: Table) -> str:
    title, header, rows = table
    lines = [f"### {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in rows]
    return "\n".join(lines) if rows else f"### {title}\n\n(not run)"


def _figures(root: Path, parts: dict[str, Rows]) -> dict[str, Path | None]:
    fig = root / "figures"
    return {"h1": plots.h1_table(parts["h1"], fig / "h1_table.png"),
            "h2": plots.h2_curves(parts["h2"], fig / "h2_ratios.png"),
            "h3": plots.h3_heatmaps(parts["h3"], fig / "h3_zeta.png"),
            "h4": plots.h4_bars(parts["h4"], fig / "h4_fraction.png")}


def _header(run: dict[str, Any]) -> list[str]:
    machine = run.get("machine", {})
    lines = ["# DaTAPlan benchmark report", "",
             f"- revision: `{run.get('git_revision', 'unknown')}`, dataplan {run.get('env_version', 'unknown')}",
             (f"- machine: {machine.get('cores', '?')} cores, {machine.get('processor', '?')}, "
              f"{machine.get('os', '?')}, Python {machine.get('python', '?')}"),
             f"- versions: {', '.join(f'{k} {v}' for k, v in run.get('versions', {}).items()) or '-'}",
             f"- command: `{run.get('command', '-')}`"]
    lines += [f"- {part}: {secs:.1f} s" for part, secs in run.get("durations_s", {}).items()]
    return lines


def write_report(out_dir: str | Path) -> Path:
    """Draw the figures and write ``report.md`` from the CSVs under ``out_dir``; returns the report's path."""
    root = Path(out_dir)
    if not root.is_dir():
        raise ValueError(f"{root} is not a directory; give the --out directory of `dataplan bench all`")
    parts = load(root)
    run = json.loads((root / "run.json").read_text(encoding="utf-8")) if (root / "run.json").is_file() else {}
    figures = _figures(root, parts)
    lines = _header(run) + ["", "## Where we differ from the paper", ""]
    lines += [f"- {d}" for d in differences(parts)] or ["- (nothing to compare yet)"]
    for name, table in tables(parts).items():
        lines += ["", markdown(table)]
        if figures.get(name) is not None:
            lines += ["", f"![{name}](figures/{figures[name].name})"]  # type: ignore[union-attr]
    path = root / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def parse_markdown_tables(text: str) -> dict[str, list[list[str]]]:
    """The tables of a report (title -> rows of cells, header first): for tests and tools."""
    out: dict[str, list[list[str]]] = {}
    title = ""
    for line in text.splitlines():
        if line.startswith("### "):
            title = line[4:]
            out[title] = []
        elif line.startswith("| ") and title:
            out[title].append([c.strip() for c in line.strip().strip("|").split("|")])
    return out
