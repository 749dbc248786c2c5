"""PNG figures of the benchmarks, drawn from the summary CSVs only (matplotlib, Agg backend).

* H1: the overlap table (ours beside the paper's), as a figure.
* H2: ratio curves (cost, plan length, makespan, planning time) over the anticipation level, per household,
  with the paper's level-4 cost and length figures marked.
* H3: the zeta table as a heatmap per (household, setting): human start room x robot start room
  (the makespan objective's rows when there are any).
* H4: bars of the fraction of tasks done without adaptation, with std error bars, per number of tasks and
  errors, the paper's beside ours.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

from dataplan_env.constants import SETTINGS

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from dataplan_agent.bench import paper

__all__ = ["h1_table", "h2_curves", "h3_heatmaps", "h4_bars"]

Rows = Sequence[dict[str, str]]


def _f(text: str) -> float | None:
    return float(text) if text not in ("", None) else None


def _save(fig: plt.Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def h1_table(rows: Rows, path: Path) -> Path | None:
    """Mean overlap / >=50 % / >=75 % per household and prompting, ours and the paper's Claude."""
    if not rows:
        return None
    cells = []
    for r in rows:
        ref = paper.H1.get((r["household"], "claude", r["prompting"]))
        cells.append([r["household"], r["llm"], r["prompting"], f"{float(r['mean_overlap']):.2f}",
                      f"{float(r['overlap_ge_50']):.2f}", f"{float(r['overlap_ge_75']):.2f}",
                      "-" if ref is None else f"{ref[0]:.2f} / {ref[1]:.2f} / {ref[2]:.2f}"])
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(cells) + 1.0))
    ax.axis("off")
    tab = ax.table(cellText=cells, colLabels=["household", "anticipator", "prompting", "overlap", ">=50 %",
                                              ">=75 %", "paper (Claude)"], loc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(9)
    tab.scale(1, 1.3)
    ax.set_title("H1: overlap of anticipated tasks with the ground truth")
    return _save(fig, path)


def h2_curves(rows: Rows, path: Path) -> Path | None:
    """One panel per household: mean ratio to level 0 of each measure over the levels."""
    households = list(dict.fromkeys(r["household"] for r in rows))
    if not households:
        return None
    fig, axes = plt.subplots(1, len(households), figsize=(5.5 * len(households), 4), squeeze=False)
    for ax, household in zip(axes[0], households, strict=True):
        mine = sorted((r for r in rows if r["household"] == household), key=lambda r: int(r["level"]))
        levels = [int(r["level"]) for r in mine]
        for column, label in (("cost_ratio", "execution cost"), ("length_ratio", "plan length"),
                              ("makespan_ratio", "makespan"), ("planning_ratio", "planning time")):
            values = [_f(r[column]) for r in mine]
            errs = [_f(r[column + "_std"]) or 0.0 for r in mine]
            pts = [(lv, v, e) for lv, v, e in zip(levels, values, errs, strict=True) if v is not None]
            if pts:
                ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], marker="o",
                            capsize=3, label=label)
        if household in paper.H2_COST_DROP:
            ax.plot([4], [1 - paper.H2_COST_DROP[household]], "k*", markersize=12, label="paper: cost at 4")
            ax.plot([4], [1 - paper.H2_LENGTH_DROP[household]], "kx", markersize=10, label="paper: length at 4")
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xlabel("tasks anticipated")
        ax.set_ylabel("ratio to one task at a time")
        ax.set_title(f"H2: {household}")
        ax.set_xticks(range(5))
        ax.legend(fontsize=8)
    return _save(fig, path)


def h3_heatmaps(rows: Rows, path: Path, column: str = "zeta_best") -> Path | None:
    """One heatmap per (household, setting) of ``column`` (the makespan objective's rows, the headline;
    the cost objective's if there are none), the paper's table last."""
    objective = "makespan" if any(r["objective"] == "makespan" for r in rows) else "cost"
    rows = [r for r in rows if r["objective"] == objective] or list(rows)
    panels = list(dict.fromkeys((r["household"], r["setting"]) for r in rows))
    if not panels:
        return None
    rooms = list(paper.H3_ROOMS)
    ref = [(f"paper ({s})", s) for s in SETTINGS]
    n = len(panels) + len(ref)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 3.6), squeeze=False)
    grids: list[tuple[str, list[list[float | None]]]] = [
        *((f"{h} {s}", _grid(rows, h, s, rooms, column)) for h, s in panels),
        *((t, [[_opt(paper.H3[(hr, rr, s)]) for rr in rooms] for hr in rooms]) for t, s in ref)]
    for k, (ax, (title, grid)) in enumerate(zip(axes[0], grids, strict=True)):
        image = ax.imshow([[v if v is not None else float("nan") for v in line] for line in grid], cmap="RdYlGn_r",
                          vmin=0.5, vmax=1.5)
        for i, line in enumerate(grid):
            for j, v in enumerate(line):
                ax.text(j, i, "-" if v is None else f"{v:.2f}", ha="center", va="center", fontsize=8)
        ax.set_xticks(range(len(rooms)), [r[:5] for r in rooms], fontsize=8)
        ax.set_yticks(range(len(rooms)), [r[:5] for r in rooms], fontsize=8)
        ax.set_xlabel("robot starts in")
        if k == 0:
            ax.set_ylabel("human starts in")
        ax.set_title(title, fontsize=9)
    fig.colorbar(image, ax=axes[0].tolist(), shrink=0.8, label=f"mean {column}")
    fig.suptitle(f"H3: {column} = makespan with collaboration / without (< 1: collaboration pays), "
                 f"joint objective {objective}")
    return _save(fig, path)


def _opt(value: float) -> float | None:
    return value


def _grid(rows: Rows, household: str, setting: str, rooms: list[str], column: str) -> list[list[float | None]]:
    cells = {(r["human_room"], r["robot_room"]): _f(r[column]) for r in rows
             if r["household"] == household and r["setting"] == setting}
    return [[cells.get((hr, rr)) for rr in rooms] for hr in rooms]


def h4_bars(rows: Rows, path: Path) -> Path | None:
    """Bars per (tasks, errors): ours per household with their 95 % confidence intervals, and the paper's
    with its std (the paper gives no interval)."""
    rows = [r for r in rows if r["errors"] != "all" and r["fraction"] != ""]
    keys = sorted({(int(r["n_tasks"]), int(r["errors"])) for r in rows})
    if not keys:
        return None

    def bar(r: dict[str, str]) -> tuple[float, float, float]:  # mean, the distances down and up to the CI
        mean = float(r["fraction"])
        if r.get("fraction_ci_low", "") == "":
            return mean, 0.0, 0.0
        return mean, mean - float(r["fraction_ci_low"]), float(r["fraction_ci_high"]) - mean

    households = list(dict.fromkeys(r["household"] for r in rows))
    series = [(f"{h} (95 % CI)", {(int(r["n_tasks"]), int(r["errors"])): bar(r) for r in rows if r["household"] == h})
              for h in households]
    series.append(("paper (± std)", {k: (m, sd, sd) for k, (m, sd) in paper.H4.items() if k in keys}))
    width = 0.8 / len(series)
    fig, ax = plt.subplots(figsize=(max(6.0, 0.7 * len(keys) * len(series)), 4))
    for i, (label, data) in enumerate(series):
        xs = [j + i * width for j, k in enumerate(keys) if k in data]
        shown = [data[k] for k in keys if k in data]
        ax.bar(xs, [m for m, _, _ in shown], width, yerr=[[d for _, d, _ in shown], [u for _, _, u in shown]],
               capsize=2, label=label)
    ax.set_xticks([j + 0.4 - width / 2 for j in range(len(keys))], [f"{n}t/{e}e" for n, e in keys], fontsize=8)
    ax.set_ylim(0, 1.1)
    ax.set_xlabel("tasks in the goal / human pick-up errors")
    ax.set_ylabel("fraction of tasks done without adaptation")
    ax.set_title("H4: the non-adaptive agent in the adaptive run's time")
    ax.legend(fontsize=8)
    return _save(fig, path)
