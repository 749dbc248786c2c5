"""Deterministic path shortening for a disc actor (metres).

- :func:`tighten`: greedy shortcuts, midpoint insertion and pulling vertices towards the chord of their
  neighbours, which makes a valid polyline taut around the (rounded) obstacle corners.
- :class:`CornerHubs`: a small roadmap of points around every obstacle corner whose shortest
  straight-sight route is an extra candidate for :func:`~dataplan_env.geometry.plan_path`; it covers
  routes that RRTConnect's sampling bias rarely finds (e.g. the narrow side of a table).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable, Sequence
from functools import lru_cache

from dataplan_env.geometry.collision import CollisionModel, collision_model
from dataplan_env.geometry.shapes import FloorPlan

Point = tuple[float, float]


def polyline_length(points: Sequence[Point]) -> float:
    """Length [m] of a polyline."""
    return sum(math.dist(a, b) for a, b in itertools.pairwise(points))


SegmentOk = Callable[[Point, Point], bool]

SCREEN_ROUNDS = 2  # tightening rounds applied to every candidate before the best is fully tightened
EXHAUSTIVE_UP_TO = 12  # vertices up to which the shortcut pass tries every pair
HUB_OFFSET = 0.02  # [m] how far beyond the actor radius the corner hubs sit


class CornerHubs:
    """Deterministic corner roadmap: three hubs around each solid corner (where they are free).

    The hubs are the vertices of a polygon just outside the rounded corner of the obstacle grown by
    the actor radius: the two tangent points and the 45-degree vertex.

    Supplies one extra candidate path per query (shortest hub-to-hub route in straight sight), which
    covers homotopy classes that RRTConnect's sampling bias rarely finds (e.g. the narrow side of a
    table).  Only collision-free edges are used, so its paths are valid; tightening then makes them taut.
    """

    def __init__(self, model: CollisionModel):
        self.model = model
        rho = model.radius + HUB_OFFSET
        diag = rho / math.cos(math.pi / 8) / math.sqrt(2.0)  # 45-degree vertex of a polygon around the arc
        hubs: list[Point] = []
        seen: set[Point] = set()
        for sol in model.solids:
            for cx, sx in ((sol.xmin, -1.0), (sol.xmax, 1.0)):
                for cy, sy in ((sol.ymin, -1.0), (sol.ymax, 1.0)):
                    for dx, dy in ((sx * rho, 0.0), (sx * diag, sy * diag), (0.0, sy * rho)):
                        p = (round(cx + dx, 9), round(cy + dy, 9))
                        if p not in seen and model.point_free(*p):
                            seen.add(p)
                            hubs.append(p)
        self.hubs = hubs
        self.adj: list[list[tuple[int, float]]] = [[] for _ in hubs]
        for i, p in enumerate(hubs):
            for j in range(i + 1, len(hubs)):
                q = hubs[j]
                if model.segment_free(p[0], p[1], q[0], q[1]):
                    d = math.dist(p, q)
                    self.adj[i].append((j, d))
                    self.adj[j].append((i, d))
        self._sight: dict[Point, list[tuple[int, float]]] = {}

    def _visible(self, p: Point) -> list[tuple[int, float]]:
        out = self._sight.get(p)
        if out is None:
            seg = self.model.segment_free
            out = [(i, math.dist(p, h)) for i, h in enumerate(self.hubs) if seg(p[0], p[1], h[0], h[1])]
            if len(self._sight) > 4096:
                self._sight.clear()
            self._sight[p] = out
        return out

    def path(self, start: Point, goal: Point) -> list[Point] | None:
        """Shortest start -> hubs -> goal polyline [m], or None if the hubs do not connect them."""
        n = len(self.hubs)
        goal_links = dict(self._visible(goal))
        if not goal_links:
            return None
        dist = [math.inf] * (n + 1)  # index n is the goal
        prev = [-1] * (n + 1)
        heap: list[tuple[float, int]] = []
        for i, d in self._visible(start):
            dist[i] = d
            heap.append((d, i))
        heapq.heapify(heap)
        while heap:
            d, u = heapq.heappop(heap)
            if d > dist[u]:
                continue
            if u == n:
                break
            edges = self.adj[u] + ([(n, goal_links[u])] if u in goal_links else [])
            for v, w in edges:
                if d + w < dist[v]:
                    dist[v], prev[v] = d + w, u
                    heapq.heappush(heap, (d + w, v))
        if not math.isfinite(dist[n]):
            return None
        chain, u = [], prev[n]
        while u != -1:
            chain.append(self.hubs[u])
            u = prev[u]
        return [start, *reversed(chain), goal]


@lru_cache(maxsize=16)
def corner_hubs(plan: FloorPlan, radius: float) -> CornerHubs:
    """The cached :class:`CornerHubs` of ``plan`` for effective radius ``radius`` [m]."""
    return CornerHubs(collision_model(plan, radius))


def _reduce(pts: list[Point], ok: SegmentOk, exhaustive: bool = True) -> list[Point]:
    """Greedy shortcutting: from each kept vertex jump to the farthest vertex in straight sight.

    ``exhaustive`` scans from the far end (O(n^2) tests, best shortcuts); otherwise the jump goes to
    the last vertex of the run that is in sight (O(n) tests), which suits long, nearly taut polylines.
    """
    out = [pts[0]]
    i, n = 0, len(pts)
    while i < n - 1:
        if exhaustive:
            j = n - 1
            while j > i + 1 and not ok(pts[i], pts[j]):
                j -= 1
        else:
            j = i + 1
            while j + 1 < n and ok(pts[i], pts[j + 1]):
                j += 1
        out.append(pts[j])
        i = j
    return out


def _pull(pts: list[Point], ok: SegmentOk, steps: int = 7) -> list[Point]:
    """Move each interior vertex towards the chord of its neighbours as far as stays collision-free.

    Along that direction the path length is non-increasing, so every accepted move shortens the path.
    """
    pts = list(pts)
    for i in range(1, len(pts) - 1):
        (ax, ay), (vx, vy), (bx, by) = pts[i - 1], pts[i], pts[i + 1]
        ux, uy = bx - ax, by - ay
        L2 = ux * ux + uy * uy
        t = 0.5 if L2 == 0 else max(0.0, min(1.0, ((vx - ax) * ux + (vy - ay) * uy) / L2))
        wx, wy = ax + t * ux, ay + t * uy
        if math.hypot(wx - vx, wy - vy) < 1e-6:
            continue
        a, b = pts[i - 1], pts[i + 1]
        if ok(a, (wx, wy)) and ok((wx, wy), b):
            pts[i] = (wx, wy)
            continue
        lo, hi = 0.0, 1.0
        for _ in range(steps):
            mid = (lo + hi) / 2
            q = (vx + mid * (wx - vx), vy + mid * (wy - vy))
            if ok(a, q) and ok(q, b):
                lo = mid
            else:
                hi = mid
        if lo > 0:
            pts[i] = (vx + lo * (wx - vx), vy + lo * (wy - vy))
    return pts


def _subdivide(pts: list[Point]) -> list[Point]:
    """Insert the midpoint of every segment."""
    out = [pts[0]]
    for (ax, ay), b in itertools.pairwise(pts):
        out.append(((ax + b[0]) / 2, (ay + b[1]) / 2))
        out.append(b)
    return out


def tighten(pts: Sequence[Point], ok: SegmentOk, rounds: int = 6, tol: float = 1e-3,
            max_vertices: int = 96) -> list[Point]:
    """Deterministically shorten a valid polyline (every segment ``ok``) towards a taut path [m].

    Alternates greedy shortcuts, midpoint insertion and vertex pulling until a round gains less than
    ``tol`` [m], ``rounds`` rounds were run or the polyline has ``max_vertices`` vertices (vertices
    accumulate along the rounded corners).  Each intermediate polyline stays valid.
    """
    best = _reduce(list(pts), ok)
    best_len = polyline_length(best)
    for _ in range(rounds):
        if len(best) > max_vertices:
            break
        cand = _reduce(_pull(_subdivide(best), ok), ok, exhaustive=len(best) <= EXHAUSTIVE_UP_TO)
        cand_len = polyline_length(cand)
        if cand_len < best_len - tol:
            best, best_len = cand, cand_len
        else:
            if cand_len < best_len:
                best, best_len = cand, cand_len
            break
    return best
