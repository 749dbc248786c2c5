"""All-pairs travel distances [m] between named points for a disc actor, cached on disk.

Distances are lengths of collision-free paths from :func:`dataplan_env.geometry.plan_path`, closed
under the triangle inequality (if going ``a -> c -> b`` through another query point is shorter than
the path planned for ``a -> b``, that concatenated path, which is also collision-free, is used).  They
are computed once per (floor-plan geometry, points, radius, seed, planner settings, ``CODE_VERSION``)
and stored as JSON under the cache directory together with the polyline behind every distance (so a
body can follow exactly the path its travel cost came from) and a sha256 digest of that content; an
unreadable, corrupt, edited or mismatching cache file is reported (a warning naming its path) and
recomputed.
"""

from __future__ import annotations

import hashlib
import itertools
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
from dataplan_env.paths import cache_dir as user_cache_dir
from dataplan_env.progress import first_run_notice

log = logging.getLogger(__name__)

# Bump whenever a change in the planning code can change distances: it invalidates every cache file.
CODE_VERSION = "geometry-2"

Point = tuple[float, float]


def default_cache_dir() -> FsPath:
    """The cache folder, :func:`dataplan_env.paths.cache_dir`."""
    return user_cache_dir()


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


FORMAT = 2  # file layout: matrix + path polylines + content digest (older files are recomputed)


def _digest(names: list[str], matrix: list[list[float]], paths: list[list[list[float]]]) -> str:
    """sha256 of the stored content, so a file edited or damaged after writing is detected on read."""
    blob = json.dumps([names, matrix, paths], separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(blob.encode()).hexdigest()


def _pair_index(n: int, i: int, j: int) -> int:
    """Index of the unordered pair ``i < j`` in the upper-triangle order used for stored paths."""
    return i * n - i * (i + 1) // 2 + (j - i - 1)


def _check_paths(paths: Any, n: int, matrix: list[list[float]]) -> list[list[list[float]]]:
    if not isinstance(paths, list) or len(paths) != n * (n - 1) // 2:
        raise ValueError("paths have the wrong count")
    out = []
    for k, poly in enumerate(paths):
        pts = [[float(x), float(y)] for x, y in poly]
        if len(pts) < 2 or any(not (math.isfinite(x) and math.isfinite(y)) for x, y in pts):
            raise ValueError(f"path {k} is not a finite polyline")
        out.append(pts)
    for i in range(n):
        for j in range(i + 1, n):
            pts = out[_pair_index(n, i, j)]
            length = sum(math.dist(a, b) for a, b in itertools.pairwise(pts))
            if abs(length - matrix[i][j]) > 1e-6 * max(1.0, matrix[i][j]):
                raise ValueError(f"path {i}-{j} is {length:.6f} m long but the distance is {matrix[i][j]:.6f} m")
    return out


def _load(path: FsPath, key: str, names: list[str]) -> tuple[list[list[float]], list[list[list[float]]]] | None:
    """The cached (matrix, paths), or None (with a warning naming ``path``) when absent or invalid."""
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError) as e:
        log.warning("cannot read travel-distance cache %s (%s); recomputing", path, e)
        return None
    try:
        data = json.loads(text)
        if data["key"] != key or data["version"] != CODE_VERSION or data["names"] != names:
            raise ValueError("key, version or names do not match")
        if data.get("format") != FORMAT:
            raise ValueError(f"format {data.get('format')!r} is not {FORMAT} (no stored paths)")
        matrix = data["matrix"]
        n = len(names)
        if len(matrix) != n or any(len(row) != n for row in matrix):
            raise ValueError("matrix has the wrong shape")
        out = [[float(v) for v in row] for row in matrix]
        if any(not (math.isfinite(v) and v >= 0) for row in out for v in row):
            raise ValueError("matrix holds a negative or non-finite distance")
        paths = _check_paths(data["paths"], n, out)
        if data.get("digest") != _digest(names, out, paths):
            raise ValueError("content digest does not match (the file was changed after it was written)")
        return out, paths
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        log.warning("ignoring invalid travel-distance cache %s (%s); recomputing", path, e)
        return None


def _store(path: FsPath, key: str, names: list[str], matrix: list[list[float]], paths: list[list[list[float]]],
           meta: dict[str, Any]) -> None:
    data = {"version": CODE_VERSION, "format": FORMAT, "key": key, **meta, "names": names, "matrix": matrix,
            "paths": paths, "digest": _digest(names, matrix, paths)}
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
             time_limit_s: float, restarts: int, what: str) -> tuple[list[list[float]], list[list[list[float]]]]:
    """Distances closed under the triangle inequality, and the polyline realising each (upper triangle)."""
    n = len(names)
    d = [[0.0] * n for _ in range(n)]
    direct: dict[tuple[int, int], tuple[Point, ...]] = {}
    for i in range(n):
        for j in range(i + 1, n):
            a, b = names[i], names[j]
            try:
                path = plan_path(plan, pts[a], pts[b], radius, derive_seed(seed, a, b),
                                 time_limit_s=time_limit_s, restarts=restarts)
            except NoPathError as e:
                raise NoPathError(f"{what} '{a}' -> {what} '{b}': {e}") from None
            d[i][j] = d[j][i] = path.length
            direct[(i, j)] = path.points
            direct[(j, i)] = tuple(reversed(path.points))
    # Triangle closure (Floyd-Warshall): concatenations of valid paths are valid paths.  ``via[i][j]`` is
    # the intermediate point of the shortest route, or -1 for the directly planned path.
    via = [[-1] * n for _ in range(n)]
    for k in range(n):
        dk = d[k]
        for i in range(n):
            dik = d[i][k]
            di = d[i]
            for j in range(n):
                if dik + dk[j] < di[j]:
                    di[j] = dik + dk[j]
                    via[i][j] = k

    def route(i: int, j: int) -> list[Point]:
        k = via[i][j]
        if k < 0:
            return list(direct[(i, j)])
        return route(i, k)[:-1] + route(k, j)

    paths = []
    for i in range(n):
        for j in range(i + 1, n):
            poly = route(i, j)
            paths.append([[float(x), float(y)] for x, y in poly])
    return d, paths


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
    names, pts = _checked(plan, points, radius, what)
    matrix, _ = _table(plan, names, pts, radius, seed, cache_dir, use_cache, time_limit_s, restarts, what)
    return {(a, b): matrix[i][j] for i, a in enumerate(names) for j, b in enumerate(names)}


def _table(plan: FloorPlan, names: list[str], pts: dict[str, Point], radius: float, seed: int,
           cache_dir: str | os.PathLike[str] | None, use_cache: bool, time_limit_s: float, restarts: int,
           what: str = "point") -> tuple[list[list[float]], list[list[list[float]]]]:
    key = cache_key(plan, pts, radius, seed, time_limit_s, restarts)
    path = cache_file(FsPath(cache_dir) if cache_dir is not None else default_cache_dir(), key)
    memo = (str(path), _mtime(path))
    if use_cache and memo in _READ:  # the same file read before in this process, unchanged since
        return _READ[memo]
    loaded = _load(path, key, names) if use_cache else None
    if loaded is None:
        with first_run_notice("computing the travel distances with OMPL"):
            loaded = _compute(plan, names, pts, radius, int(seed), time_limit_s, restarts, what)
        if use_cache:
            _store(path, key, names, *loaded, {"radius": radius, "seed": int(seed)})
    if use_cache:
        _READ[(str(path), _mtime(path))] = loaded
    return loaded


_READ: dict[tuple[str, int], tuple[list[list[float]], list[list[list[float]]]]] = {}


def _mtime(path: FsPath) -> int:
    try:
        return path.stat().st_mtime_ns
    except OSError:
        return -1


def _checked(plan: FloorPlan, points: Mapping[str, Point], radius: float, what: str
             ) -> tuple[list[str], dict[str, Point]]:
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
    return names, pts


def travel_paths(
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
) -> dict[tuple[str, str], tuple[Point, ...]]:
    """The polyline [m] behind every distance of :func:`travel_distances` (same arguments, same cache).

    ``paths[(a, b)]`` runs from point ``a`` to point ``b``; its length is ``travel_distances(...)[(a, b)]``
    (to 1e-6 relative), so a body moving along it covers exactly the distance the cost came from.
    ``(a, a)`` is the single point ``a`` twice.
    """
    radius = float(radius)
    names, pts = _checked(plan, points, radius, what)
    _, paths = _table(plan, names, pts, radius, seed, cache_dir, use_cache, time_limit_s, restarts, what)
    n = len(names)
    out: dict[tuple[str, str], tuple[Point, ...]] = {}
    for i, a in enumerate(names):
        out[(a, a)] = (pts[a], pts[a])
        for j in range(i + 1, n):
            poly = tuple((p[0], p[1]) for p in paths[_pair_index(n, i, j)])
            out[(a, names[j])] = poly
            out[(names[j], a)] = tuple(reversed(poly))
    return out
