"""What happened in one cycle of an episode, as typed records.

The episode creates these; ``info["events"]`` carries them as plain dicts (:meth:`to_dict`, the
documented format: ``{"type": "end", "time": 12.5, "actor": "robot", "action": "..."}``), so that
infos stay JSON-ready.  Policies read them back with :func:`events_of` (or :func:`event_from_dict`).
Times in seconds of episode time.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar


@dataclass(frozen=True, slots=True)
class ActionStarted:
    """``actor`` began ``action`` at ``time``; it is expected to end at ``end`` (its nominal end)."""

    kind: ClassVar[str] = "start"
    time: float
    actor: str
    action: str
    end: float

    def to_dict(self) -> dict[str, Any]:
        return started_dict(self.time, self.actor, self.action, self.end)


@dataclass(frozen=True, slots=True)
class ActionEnded:
    """``actor``'s ``action`` ended at ``time`` and its effects applied."""

    kind: ClassVar[str] = "end"
    time: float
    actor: str
    action: str

    def to_dict(self) -> dict[str, Any]:
        return ended_dict(self.time, self.actor, self.action)


@dataclass(frozen=True, slots=True)
class PickupFailed:
    """``actor``'s pick-up ``action`` ended at ``time`` without lifting the item (no effects)."""

    kind: ClassVar[str] = "pickup_failed"
    time: float
    actor: str
    action: str

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.kind, "time": self.time, "actor": self.actor, "action": self.action}


@dataclass(frozen=True, slots=True)
class Illegal:
    """``actor`` chose the masked-out ``action``; it was turned into a wait (``illegal_action="wait"``)."""

    kind: ClassVar[str] = "illegal"
    time: float
    actor: str
    action: str

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.kind, "time": self.time, "actor": self.actor, "action": self.action}


@dataclass(frozen=True, slots=True)
class Conflict:
    """``actor``'s ``action`` interfered with the robot's new action ``with_`` and became a wait."""

    kind: ClassVar[str] = "conflict"
    time: float
    actor: str
    action: str
    with_: str

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.kind, "time": self.time, "actor": self.actor, "action": self.action,
                "with": self.with_}


@dataclass(frozen=True, slots=True)
class Utterance:
    """The human said ``text`` at ``time``; ``tasks`` (in the episode record only) are its new tasks."""

    kind: ClassVar[str] = "utterance"
    time: float
    text: str
    tasks: tuple[str, ...] | None = None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"type": self.kind, "time": self.time, "text": self.text}
        if self.tasks is not None:
            out["tasks"] = list(self.tasks)
        return out


def started_dict(time: float, actor: str, action: str, end: float) -> dict[str, Any]:
    """``ActionStarted(time, actor, action, end).to_dict()`` without the record (the env's hot path builds
    these two kinds of entry directly: routine starts and ends are not kept in the episode's history)."""
    return {"type": "start", "time": time, "actor": actor, "action": action, "end": end}


def ended_dict(time: float, actor: str, action: str) -> dict[str, Any]:
    """``ActionEnded(time, actor, action).to_dict()`` without the record."""
    return {"type": "end", "time": time, "actor": actor, "action": action}


Event = ActionStarted | ActionEnded | PickupFailed | Illegal | Conflict | Utterance
ActorEvent = ActionStarted | ActionEnded | PickupFailed | Illegal | Conflict
EVENT_TYPES: dict[str, type[Event]] = {c.kind: c for c in (ActionStarted, ActionEnded, PickupFailed, Illegal,
                                                             Conflict, Utterance)}


def event_from_dict(d: Mapping[str, Any]) -> Event:
    """The typed event of one ``info["events"]`` entry (extra keys are ignored)."""
    kind = d.get("type")
    if kind == "utterance":
        tasks = d.get("tasks")
        return Utterance(float(d["time"]), str(d["text"]), None if tasks is None else tuple(tasks))
    if kind == "start":
        return ActionStarted(float(d["time"]), d["actor"], d["action"], float(d.get("end", d["time"])))
    if kind == "conflict":
        return Conflict(float(d["time"]), d["actor"], d["action"], d.get("with", ""))
    cls = EVENT_TYPES.get(str(kind))
    if cls is None:
        raise ValueError(f"unknown event type {kind!r}; event types: {', '.join(EVENT_TYPES)}")
    return cls(float(d["time"]), d["actor"], d["action"])  # type: ignore[call-arg]


def events_of(info: Mapping[str, Any]) -> tuple[Event, ...]:
    """The typed events of one cycle's ``info`` (its ``"events"`` list)."""
    return tuple(event_from_dict(d) for d in info["events"])


def as_dicts(events: Iterable[Event]) -> tuple[dict[str, Any], ...]:
    return tuple(e.to_dict() for e in events)


__all__ = ["EVENT_TYPES", "ActionEnded", "ActionStarted", "ActorEvent", "Conflict", "Event", "Illegal",
           "PickupFailed", "Utterance", "as_dicts", "ended_dict", "event_from_dict", "events_of", "started_dict"]
