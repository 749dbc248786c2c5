"""The paper's published figures (DaTAPlan, "Anticipate & Collab"), to print beside ours.

Transcribed from the paper's tables and text; nothing here is measured.
"""

from __future__ import annotations

__all__ = ["H1", "H2_COST_DROP", "H2_LENGTH_DROP", "H3", "H3_ROOMS", "H4", "H4_ALL", "REPROMPT_OVERLAP"]

H1: dict[tuple[str, str, str], tuple[float, float, float]] = {
    # (household, llm, prompting) -> (overlap, >=50 % overlap, >=75 % overlap)   [Table "LLM overlap"]
    ("household-1", "claude", "few-shot"): (0.72, 0.99, 0.77), ("household-1", "claude", "cot"): (0.86, 1.0, 1.0),
    ("household-1", "gpt-4", "few-shot"): (0.75, 1.0, 0.80), ("household-1", "gpt-4", "cot"): (0.82, 1.0, 0.96),
    ("household-1", "gemini", "few-shot"): (0.59, 0.92, 0.46), ("household-1", "gemini", "cot"): (0.77, 1.0, 0.78),
    ("household-2", "claude", "few-shot"): (0.70, 0.94, 0.69), ("household-2", "claude", "cot"): (0.71, 0.98, 0.79),
    ("household-2", "gpt-4", "few-shot"): (0.68, 0.96, 0.68), ("household-2", "gpt-4", "cot"): (0.72, 1.0, 0.76),
    ("household-2", "gemini", "few-shot"): (0.57, 0.90, 0.32), ("household-2", "gemini", "cot"): (0.60, 0.93, 0.42),
}

H2_COST_DROP = {"household-1": 0.125, "household-2": 0.25}
"""Fall of the execution cost from 1 to 4 anticipated tasks (text: "approx 12.5 % and 25 %")."""
H2_LENGTH_DROP = {"household-1": 0.10, "household-2": 0.175}
"""Fall of the plan length from 1 to 4 anticipated tasks ("approximately 10 % and 17.5 %")."""

H3_ROOMS = ("livingroom", "storeroom", "bathroom", "kitchen")
H3: dict[tuple[str, str, str], float] = {}
"""(human room, robot room, setting) -> mean zeta; the paper gives one table (its household is not named)."""
_H3_ROWS = {  # human room -> (robot room x (HFAS, AFHS)) in H3_ROOMS order
    "livingroom": (0.913, 0.778, 0.883, 0.747, 0.913, 0.788, 0.895, 0.757),
    "storeroom": (0.969, 0.873, 0.959, 0.863, 0.98, 0.843, 0.929, 0.853),
    "bathroom": (0.968, 0.838, 0.926, 0.794, 0.949, 0.828, 0.911, 0.833),
    "kitchen": (0.943, 0.846, 0.927, 0.81, 0.925, 0.826, 0.924, 0.856),
}
for _human, _values in _H3_ROWS.items():
    for _i, _robot in enumerate(H3_ROOMS):
        H3[(_human, _robot, "HFAS")] = _values[2 * _i]
        H3[(_human, _robot, "AFHS")] = _values[2 * _i + 1]

H4: dict[tuple[int, int], tuple[float, float]] = {
    # (tasks, errors) -> (mean, std) of the fraction of tasks done without adaptation
    (1, 1): (0.0, 0.0), (1, 2): (0.0, 0.0), (1, 3): (0.0, 0.0),
    (2, 1): (0.5, 0.0), (2, 2): (0.25, 0.25), (2, 3): (0.0, 0.0),
    (3, 1): (0.49, 0.16), (3, 2): (0.33, 0.23), (3, 3): (0.25, 0.14),
    (4, 1): (0.62, 0.12), (4, 2): (0.56, 0.11), (4, 3): (0.43, 0.11),
}
H4_ALL: dict[int, tuple[float, float]] = {1: (0.0, 0.0), 2: (25.0, 8.33), 3: (36.11, 9.21), 4: (54.17, 9.32)}
"""The table's last column ("Success Rate %", the average over the error levels, in percent)."""

REPROMPT_OVERLAP = {"gemini": 0.59, "claude": 0.98, "gpt-4": 0.91}
"""Re-anticipation after a preference change: overlap with the human subjects' new tasks."""
