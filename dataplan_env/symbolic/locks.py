"""Which objects an action holds exclusively while it runs (the env's locks)."""

from __future__ import annotations

from collections.abc import Callable

from dataplan_env.symbolic.ground import GroundAction


def lockable_objects(action: GroundAction, is_place: Callable[[str], bool]) -> frozenset[str]:
    """Its arguments except the actor, places and rooms: items, containers, tools."""
    return frozenset(a for a in action.args[1:] if not is_place(a))
