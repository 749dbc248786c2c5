"""2-D floor-plan geometry and travel distances for disc actors (units: metres [m], seconds [s]).

Independent of the household loader: build a :class:`FloorPlan` from :class:`Room`, :class:`Door` and
:class:`Box` values, then

- :func:`wall_segments` / :func:`walls`: room edges minus door gaps (doors are validated);
- :func:`approach_point`: where an actor of a given radius stands to use a place;
- :func:`is_free` / :func:`blockers`: disc-vs-walls/boxes tests;
- :func:`plan_path`: collision-free path (straight line, else seeded OMPL RRTConnect + simplification);
- :func:`travel_distances`: all-pairs distances between named points, cached on disk.
"""

from dataplan_env.geometry.collision import blockers, is_free
from dataplan_env.geometry.distances import CODE_VERSION, default_cache_dir, travel_distances, travel_paths
from dataplan_env.geometry.planning import BlockedPointError, NoPathError, Path, plan_path, plan_path_around
from dataplan_env.geometry.shapes import FACINGS, Box, Door, FloorPlan, Rect, Room, approach_point
from dataplan_env.geometry.walls import Wall, wall_segments, walls

__all__ = [
    "CODE_VERSION", "FACINGS", "BlockedPointError", "Box", "Door", "FloorPlan", "NoPathError", "Path", "Rect",
    "Room", "Wall", "approach_point", "blockers", "default_cache_dir", "is_free", "plan_path", "plan_path_around",
    "travel_distances", "travel_paths", "wall_segments", "walls",
]
