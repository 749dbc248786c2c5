"""High-level tasks: the catalogue, goal mapping and free-text resolution."""

from dataplan_env.tasks.catalogue import (
    TaskError,
    TaskInstance,
    default_instance,
    family_ids,
    instance_by_id,
    instances,
)
from dataplan_env.tasks.goals import Goal, goal_for

__all__ = ["Goal", "TaskError", "TaskInstance", "default_instance", "family_ids", "goal_for",
           "instance_by_id", "instances"]
