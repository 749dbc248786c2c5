"""All-pairs travel distances [m] between named points for a disc actor, cached on disk.

Distances are lengths of collision-free paths from :func:`dataplan_env.geometry.plan_path`, closed
under the triangle inequality (if going ``a -> c -> b`` through another query point is shorter than
the path planned for ``a -> b``, that concatenated path, which is also collision-free, is used).  They
are computed once per (floor-plan geometry, points, radius, seed, planner settings, ``CODE_VERSION``)
and stored as JSON under the cache directory; a corrupt or mismatching cache file is recomputed.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path as FsPath
from typing import Any

from dataplan_env.geometry.planning import (
    CLEARANCE,
    DEFAULT_RESTARTS,
    DEFAULT_TIME_LIMIT_S,
    BlockedPointError,
    NoPathError,
    check_point,
    derive_seed,
    plan_path,
)
from dataplan_env.geometry.shapes import FloorPlan

log = logging.getLogger(__name__)

# Bump whenever a change in the planning code can change distances: it invalidates every cache file.
CODE_VERSION = "geometry-2"

Point = tuple[float, float]


def default_cache_dir() -> FsPath:
    """``$DATAPLAN_CACHE_DIR``, else ``$XDG_CACHE_HOME/dataplan``, else ``~/.cache/dataplan``."""
    env = os.environ.get("DATAPLAN_CACHE_DIR")
    if env:
        return FsPath(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (FsPath(xdg).expanduser() if xdg else FsPath.home() / ".cache") / "dataplan"


def cache_key(plan: FloorPlan, points: Mapping[str, Point], radius: float, seed: int,
              time_limit_s: float = DEFAULT_TIME_LIMIT_S, restarts: int = DEFAULT_RESTARTS) -> str:
    """sha256 hex digest of everything the distances depend on."""
    payload = {
        "version": CODE_VERSION,
        "plan": plan.to_dict(),
        "points": sorted([str(n), float(p[0]), float(p[1])] for n, p in points.items()),
        "radius": float(radius),
        "seed": int(seed),
        "time_limit_s": float(time_limit_s),
        "restarts": int(restarts),
        "clearance": CLEARANCE,
    }
    blob = json.dumps(payload, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(blob.encode()).hexdigest()


def cache_file(cache_dir: FsPath, key: str) -> FsPath:
    """Where the distances for ``key`` are stored."""
    return cache_dir / f"travel-{key}.json"


def _load(path: FsPath, key: str, names: list[str]) -> list[list[float]] | None:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    except OSError as e:
        log.warning("cannot read travel-distance cache %s (%s); recomputing", path, e)
        return None
    try:
        data = json.loads(text)
        if data["key"] != key or data["version"] != CODE_VERSION or data["names"] != names:
            raise ValueError("key, version or names do not match")
        matrix = data["matrix"]
        n = len(names)
        if len(matrix) != n or any(len(row) != n for row in matrix):
            raise ValueError("matrix has the wrong shape")
        out = [[float(v) for v in row] for row in matrix]
        if any(not (math.isfinite(v) and v >= 0) for row in out for v in row):
            raise ValueError("matrix holds a negative or non-finite distance")
        return out
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        log.warning("ignoring corrupt travel-distance cache %s (%s); recomputing", path, e)
        return None


def _store(path: FsPath, key: str, names: list[str], matrix: list[list[float]], meta: dict[str, Any]) -> None:
    data = {"version": CODE_VERSION, "key": key, **meta, "names": names, "matrix": matrix}
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(data, f, allow_nan=False)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            try:
                os.unlink(tmp)
            except OSError:
                pass
            raise
    except OSError as e:
        log.warning("cannot write travel-distance cache %s (%s); set DATAPLAN_CACHE_DIR to a writable folder",
                    path, e)


def _compute(plan: FloorPlan, names: list[str], pts: dict[str, Point], radius: float, seed: int,
             time_limit_s: float, restarts: int, what: str) -> list[list[float]]:
    n = len(names)
    d = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            a, b = names[i], names[j]
            try:
                path = plan_path(plan, pts[a], pts[b], radius, derive_seed(seed, a, b),
                                 time_limit_s=time_limit_s, restarts=restarts)
            except NoPathError as e:
                raise NoPathError(f"{what} '{a}' -> {what} '{b}': {e}") from None
            d[i][j] = d[j][i] = path.length
    # Triangle closure (Floyd-Warshall): concatenations of valid paths are valid paths.
    for k in range(n):
        dk = d[k]
        for i in range(n):
            dik = d[i][k]
            di = d[i]
            for j in range(n):
                di[j] = min(di[j], dik + dk[j])
    return d


def travel_distances(
    plan: FloorPlan,
    points: Mapping[str, Point],
    radius: float,
    seed: int,
    cache_dir: str | os.PathLike[str] | None = None,
    *,
    use_cache: bool = True,
    time_limit_s: float = DEFAULT_TIME_LIMIT_S,
    restarts: int = DEFAULT_RESTARTS,
    what: str = "point",
) -> dict[tuple[str, str], float]:
    """Travel distance [m] for a disc actor of ``radius`` [m] between every ordered pair of ``points``.

    ``points`` maps names to positions [m].  The result has every ordered pair ``(a, b)`` (symmetric,
    0 on the diagonal).  Deterministic for ``seed`` and independent of the order of ``points``.
    Cached as JSON in ``cache_dir`` (default :func:`default_cache_dir`) unless ``use_cache`` is False.
    ``what`` names the points in errors (e.g. ``"approach point of place"``).

    Raises :class:`BlockedPointError` listing every point that is not free, and :class:`NoPathError`
    naming the pair when no path is found within ``time_limit_s`` [s] plus the longer retry.
    """
    radius = float(radius)
    names = sorted(str(n) for n in points)
    pts = {str(n): (float(p[0]), float(p[1])) for n, p in points.items()}
    problems: list[str] = []
    for name in names:
        try:
            check_point(plan, pts[name], radius, name, what)
        except BlockedPointError as e:
            problems.append(str(e))
    if problems:
        raise BlockedPointError("\n".join(problems))

    key = cache_key(plan, pts, radius, seed, time_limit_s, restarts)
    path = cache_file(FsPath(cache_dir) if cache_dir is not None else default_cache_dir(), key)
    matrix = _load(path, key, names) if use_cache else None
    if matrix is None:
        matrix = _compute(plan, names, pts, radius, int(seed), time_limit_s, restarts, what)
        if use_cache:
            _store(path, key, names, matrix, {"radius": radius, "seed": int(seed)})
    return {(a, b): matrix[i][j] for i, a in enumerate(names) for j, b in enumerate(names)}
