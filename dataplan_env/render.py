"""Rendering without MuJoCo: a top-down picture of the house (``rgb_array``) and a text timeline (``ansi``).

The picture shows rooms, doors, furniture, where every object is (on a place, in a container or in
a hand), both actors (moving ones interpolated along their move), what they carry, their current
actions and the clock.  Drawing uses Pillow only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dataplan_env.constants import ACTORS
from dataplan_env.env.events import Utterance
from dataplan_env.household import Household
from dataplan_env.layout import approach_points

if TYPE_CHECKING:
    from dataplan_env.env.episode import Episode

SCALE = 70  # pixels per metre
HEADER, FOOTER, MARGIN = 44, 46, 10  # pixels
ROOM_COLOURS = {"kitchen": (250, 240, 215), "livingroom": (225, 240, 225), "bathroom": (220, 232, 248),
                "storeroom": (238, 230, 240)}
ACTOR_COLOURS = {"robot": (40, 90, 200), "human": (220, 110, 30)}
WALL, TEXT, PLACE, OBSTACLE = (70, 70, 70), (25, 25, 25), (205, 180, 140), (170, 170, 170)


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except (TypeError, OSError):  # Pillow without FreeType: the fixed bitmap font
        return ImageFont.load_default()


def item_locations(facts: tuple[str, ...]) -> dict[str, tuple[str, str]]:
    """item -> (relation, where): ("on", place), ("in", container) or ("holding", actor)."""
    out: dict[str, tuple[str, str]] = {}
    for f in facts:
        parts = f[1:-1].split(" ")
        if parts[0] in ("on", "in") and len(parts) == 3:
            out[parts[1]] = (parts[0], parts[2])
        elif parts[0] == "holding":
            out[parts[2]] = ("holding", parts[1])
    return out


def item_contents(where: dict[str, tuple[str, str]]) -> dict[str, list[str]]:
    """container -> the items directly inside it, from :func:`item_locations`."""
    contents: dict[str, list[str]] = {}
    for item, (rel, holder) in where.items():
        if rel == "in":
            contents.setdefault(holder, []).append(item)
    return contents


def item_label(item: str, contents: dict[str, list[str]], depth: int = 0) -> str:
    """``item`` with what is inside it, nested containers too: ``tray[plate_1[egg],bowl_1]``."""
    inside = contents.get(item) if depth < 8 else None  # the domain cannot nest in a cycle; guard anyway
    return f"{item}[{','.join(item_label(i, contents, depth + 1) for i in inside)}]" if inside else item


def actor_places(facts: tuple[str, ...]) -> dict[str, str]:
    return {p[1]: p[2] for p in (f[1:-1].split(" ") for f in facts) if p[0] == "at" and len(p) == 3}


class TopDownRenderer:
    """Draws one household; create once per env (it caches the static parts)."""

    def __init__(self, household: Household):
        from PIL import Image, ImageDraw

        self.household = household
        w, h = household.size
        self.width, self.height = int(w * SCALE) + 2 * MARGIN, int(h * SCALE) + HEADER + FOOTER + 2 * MARGIN
        self.points = {a: approach_points(household, spec.radius, a) for a, spec in household.actors.items()}
        self.small, self.font, self.big = _font(10), _font(12), _font(15)
        base = Image.new("RGB", (self.width, self.height), (255, 255, 255))
        d = ImageDraw.Draw(base)
        for room in household.rooms:
            d.rectangle(self._box(room.bounds), fill=ROOM_COLOURS.get(room.name, (240, 240, 240)), outline=WALL,
                        width=3)
            x, y = self._xy((room.bounds[0] + room.bounds[2]) / 2, (room.bounds[1] + room.bounds[3]) / 2)
            d.text((x, y), room.name, fill=(150, 150, 150), font=_font(22), anchor="mm")
        for door in household.doors:
            (cx, cy), half = door.center, door.width / 2
            vertical = any(abs(cx - r.bounds[i]) < 1e-6 for r in household.rooms for i in (0, 2))
            seg = ((cx, cy - half), (cx, cy + half)) if vertical else ((cx - half, cy), (cx + half, cy))
            d.line([self._xy(*seg[0]), self._xy(*seg[1])], fill=(255, 255, 255), width=5)
        for o in household.obstacles:
            d.rectangle(self._box(_bounds(o.center, o.size)), fill=OBSTACLE)
        for p in household.places:
            d.rectangle(self._box(_bounds(p.center, p.size)), fill=PLACE, outline=(120, 95, 60))
        self.base = base

    def _xy(self, x: float, y: float) -> tuple[float, float]:
        return MARGIN + x * SCALE, HEADER + MARGIN + (self.household.size[1] - y) * SCALE

    def _box(self, b: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        x0, y1 = self._xy(b[0], b[1])
        x1, y0 = self._xy(b[2], b[3])
        return x0, y0, x1, y1

    def actor_position(self, episode: Episode, actor: str, at: dict[str, str]) -> tuple[float, float]:
        """[m] the actor's approach point, or a point along its move when it is moving."""
        pts = self.points[actor]
        r = episode.running[actor]
        if r is not None:
            action = episode.compiled.actions[r.action]
            if action.schema == "move":
                frac = min(max((episode.t - r.start) / max(r.end - r.start, 1e-9), 0.0), 1.0)
                (x0, y0), (x1, y1) = pts[action.args[1]], pts[action.args[2]]
                return x0 + frac * (x1 - x0), y0 + frac * (y1 - y0)
        return pts.get(at.get(actor, ""), (0.0, 0.0))

    def draw(self, episode: Episode) -> np.ndarray:
        from PIL import ImageDraw

        img = self.base.copy()
        d = ImageDraw.Draw(img)
        facts = episode.fluents()
        where = item_locations(facts)
        contents = item_contents(where)

        def label(item: str) -> str:
            return item_label(item, contents)

        on_place: dict[str, list[str]] = {}
        for item, (rel, holder) in where.items():
            if rel == "on":
                on_place.setdefault(holder, []).append(label(item))
        state = {p[1:-1] for p in facts}
        for p in self.household.places:
            x0, y0, _, _ = self._box(_bounds(p.center, p.size))
            tags = [t for t in ("opened", "switched-on", "on-fire") if f"{t} {p.name}" in state]
            title = p.name + (f" ({', '.join(tags)})" if tags else "")
            d.text((x0 + 2, y0 + 1), title, fill=(200, 0, 0) if "on-fire" in tags else TEXT, font=self.small)
            listed = on_place.get(p.name, ())
            top = y0 + 12
            if top + 10 * len(listed) > self.height - FOOTER - MARGIN:  # no room below: list upwards
                top = y0 - 10 * len(listed) - 1
            for n, text in enumerate(listed):
                d.text((x0 + 4, top + 10 * n), "· " + text, fill=(60, 60, 140), font=self.small)
        at = actor_places(facts)
        for actor in ACTORS:
            x, y = self._xy(*self.actor_position(episode, actor, at))
            radius = self.household.actors[actor].radius * SCALE
            d.ellipse((x - radius, y - radius, x + radius, y + radius), fill=ACTOR_COLOURS[actor], outline=WALL)
            d.text((x - 4, y - 7), actor[0].upper(), fill=(255, 255, 255), font=self.font)
            carried = [label(i) for i, (rel, holder) in where.items() if rel == "holding" and holder == actor]
            if carried:
                d.text((x + radius + 2, y - 6), "holds " + ", ".join(carried), fill=ACTOR_COLOURS[actor],
                       font=self.font)
        done = len([t for t in episode.tasks if t in episode.completed])
        d.text((MARGIN, 6), f"t = {episode.t:7.1f} s   cycle {episode.cycle}   tasks done {done}/{len(episode.tasks)}",
               fill=TEXT, font=self.big)
        if episode.utterance:
            d.text((MARGIN, 25), f'human: "{episode.utterance}"', fill=(160, 40, 40), font=self.font)
        for n, actor in enumerate(ACTORS):
            r = episode.running[actor]
            text = "idle" if r is None else (f"{episode.current_action(actor)}  "
                                             f"[{r.start:.1f} -> {r.end:.1f} s]")
            d.text((MARGIN, self.height - FOOTER + 4 + 20 * n), f"{actor}: {text}", fill=ACTOR_COLOURS[actor],
                   font=self.font)
        return np.asarray(img, dtype=np.uint8).copy()


def _bounds(center: tuple[float, float], size: tuple[float, float]) -> tuple[float, float, float, float]:
    (cx, cy), (w, h) = center, size
    return cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2


def timeline_text(episode: Episode, last: int = 20) -> str:
    """The ``ansi`` render: clock, current actions, the last ``last`` executed actions and the events."""
    done = [t for t in episode.tasks if t in episode.completed]
    header = (f"{episode.household.name}  t = {episode.t:.1f} s  cycle {episode.cycle}  "
              f"tasks {len(done)}/{len(episode.tasks)} done: {', '.join(episode.tasks)}")
    lines = [header]
    for actor in ACTORS:
        r = episode.running[actor]
        now = "idle" if r is None else f"{episode.current_action(actor)} [{r.start:.1f} -> {r.end:.1f} s]"
        lines.append(f"  {actor:5s} now: {now}")
    if episode.utterance:
        lines.append(f'  human said: "{episode.utterance}"')
    lines.append("  timeline:")
    for e in episode.timeline[-last:]:
        lines.append(f"    {e.start:8.1f} - {e.end:8.1f} s  {e.actor:5s}  {e.action}"
                     + ("" if e.outcome == "done" else f"  ({e.outcome})"))
    for ev in episode.history[-5:]:
        who, what = ("", ev.text) if isinstance(ev, Utterance) else (ev.actor, ev.action)
        lines.append(f"  event {ev.kind} at {ev.time:.1f} s: {who} {what}".rstrip())
    return "\n".join(lines)
