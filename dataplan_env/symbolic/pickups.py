"""What counts as a pick-up: the one rule the episode, the human models, the planner's monitor and the
MuJoCo embodiment share.

A *pick-up* lifts an item into a free hand from where it lies: the schemas in :data:`PICKUP_SCHEMAS`.
Only pick-ups are subject to the human-side outcome model (a failed pick-up takes its time and has no
effect), and only a pick-up may end ``pickup_failed`` in an embodiment.  Other actions that put an item
into a hand (``unload-washer``) are grasped the same way by a body but never fail.
"""

from __future__ import annotations

PICKUP_SCHEMAS = ("pick", "take-out")  # actions that lift an item into the hand (subject to failure)


def is_pickup(action: str) -> bool:
    """Whether the ground action (its name, ``"pick human egg fridge h2 h1"``, or a bare schema) is a pick-up."""
    return action.split(" ", 1)[0] in PICKUP_SCHEMAS


__all__ = ["PICKUP_SCHEMAS", "is_pickup"]
