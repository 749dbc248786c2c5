"""The offline anticipator's knowledge: the parsed ``assets/anticipation.toml`` (rules and weights)."""

from __future__ import annotations

import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from dataplan_env import paths
from dataplan_env.names import did_you_mean
from dataplan_env.tasks.catalogue import family_ids
from dataplan_env.tasks.resolve import normalise

__all__ = ["OfflineKnowledge", "default_knowledge"]


@dataclass(frozen=True)
class OfflineKnowledge:
    """The parsed ``assets/anticipation.toml`` (see the file for the meaning of each table)."""

    weights: Mapping[str, float]
    facts: Mapping[str, tuple[str, ...]]
    cleaning: Mapping[str, tuple[str, ...]]
    meals: Mapping[str, tuple[float, float]]
    days: Mapping[str, tuple[str, ...]]
    follow_ups: Mapping[str, tuple[str, ...]]
    implies: Mapping[str, tuple[str, ...]]
    cues: tuple[tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]], ...]
    cue_meals: Mapping[str, tuple[str, ...]]
    utterance_cues: tuple[tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]], ...]
    negators: tuple[str, ...]
    negation_window: int

    _WEIGHTS = (
        "routine_next",
        "routine_decay",
        "routine_unmatched",
        "routine_time_scale_h",
        "routine_other_day",
        "situation",
        "background",
        "cue",
        "follow_up",
        "meal_due",
        "utterance",
        "utterance_context",
    )

    @classmethod
    def load(cls, path: str | Path | None = None) -> OfflineKnowledge:
        """Read the knowledge file (default ``assets/anticipation.toml``); errors name the missing key."""
        file = Path(path) if path is not None else paths.assets_dir() / "anticipation.toml"
        with open(file, "rb") as handle:
            data = tomllib.load(handle)
        return cls.from_mapping(data, source=file.name)

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], source: str = "<knowledge>") -> OfflineKnowledge:
        try:
            weights = {key: float(data["weights"][key]) for key in cls._WEIGHTS}

            def phrases(values: Iterable[str]) -> tuple[str, ...]:
                return tuple(normalise(v) for v in values)

            def cue_list(key: str) -> tuple[tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]], ...]:
                return tuple(
                    (phrases(c["phrases"]), tuple(c.get("tasks", ())), tuple(c.get("drops", ())))
                    for c in data.get(key, ())
                )

            knowledge = cls(
                weights=weights,
                facts={k: tuple(v) for k, v in data["facts"].items()},
                cleaning={k: phrases(v) for k, v in data["cleaning"].items()},
                meals={k: (float(v[0]), float(v[1])) for k, v in data["meals"].items()},
                days={k: phrases(v) for k, v in data["days"].items()},
                follow_ups={k: tuple(v) for k, v in data.get("follow_ups", {}).items()},
                implies={k: tuple(v) for k, v in data.get("implies", {}).items()},
                cues=cue_list("cues"),
                cue_meals={k: phrases(v) for k, v in data.get("cue_meals", {}).items()},
                utterance_cues=cue_list("utterance_cues"),
                negators=phrases(data["negation"]["words"]),
                negation_window=int(data["negation"]["window"]),
            )
        except KeyError as exc:
            raise ValueError(
                f"{source}: missing key {exc} (see assets/anticipation.toml for the layout)"
            ) from exc
        knowledge.check(source)
        return knowledge

    def patterns(self) -> list[str]:
        """Every task pattern the knowledge uses."""
        out = [
            p for table in (self.facts, self.follow_ups, self.implies) for ps in table.values() for p in ps
        ]
        out += [
            p
            for cues in (self.cues, self.utterance_cues)
            for _, tasks, drops in cues
            for p in (*tasks, *drops)
        ]
        return out

    def check(self, source: str = "<knowledge>") -> None:
        """Raise ``ValueError`` for a pattern whose family is not a task family (a typo would be silent)."""
        families = family_ids()
        for pattern in self.patterns():
            family = pattern.split("/")[0]
            if family not in families:
                raise ValueError(
                    f"{source}: task pattern '{pattern}' names no task family.{did_you_mean(family, families)}"
                )


@lru_cache(maxsize=1)
def default_knowledge() -> OfflineKnowledge:
    """The default knowledge file, read once."""
    return OfflineKnowledge.load()
