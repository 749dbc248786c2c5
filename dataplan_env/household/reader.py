"""The one validation layer for household files: typed reads that name the file, the table and the field.

A household file is untrusted input. Every value the loader takes from it goes through a
:class:`Reader` method that checks its type (a TOML ``5`` where a list of names belongs, a boolean
where a number belongs), its finiteness (``nan``/``inf`` coordinates), its size (the :data:`LIMITS`
below) and, with :meth:`Reader.choice`, that a name refers to something that exists. A failure raises
:class:`~.model.HouseholdError` with one line: ``<file>: <table/entry>: <field> must be ...``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from dataplan_env.household.model import HouseholdError
from dataplan_env.names import did_you_mean

__all__ = ["LIMITS", "HouseholdLimits", "Reader"]


@dataclass(frozen=True)
class HouseholdLimits:
    """The most a household file may contain (a file past a limit is rejected at load, naming it).

    The bundled households use about a quarter of each; the limits keep grounding (operators grow
    with objects x places) and path planning within seconds.
    """

    items: int = 200  # objects + containers
    places: int = 80
    obstacles: int = 50
    doors: int = 16
    routines: int = 20
    scenarios: int = 100
    list_length: int = 64  # any list of names (props, accepts, tasks, requirements, situation keys)
    text_length: int = 2000  # any string [characters]
    coordinate: float = 100.0  # |x|, |y|, sizes and widths [m]

    def table(self, name: str) -> int | None:
        """The limit on the number of ``[[name]]`` entries (``None``: no stated limit)."""
        return {"objects": self.items, "containers": self.items, "places": self.places,
                "obstacles": self.obstacles, "doors": self.doors, "routines": self.routines,
                "scenarios": self.scenarios, "rooms": 4}.get(name)


LIMITS = HouseholdLimits()


def _type_name(kind: type | tuple[type, ...]) -> str:
    names = {"str": "a string", "dict": "a table", "list": "a list", "int": "an integer", "float": "a number",
             "bool": "true or false"}
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(names.get(k.__name__, k.__name__) for k in kinds)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


class Reader:
    """Reads one household file's tables; every error names ``source``, the entry and the field."""

    def __init__(self, source: str, limits: HouseholdLimits = LIMITS):
        self.source = source
        self.limits = limits

    def fail(self, where: str, message: str) -> HouseholdError:
        return HouseholdError(f"{self.source}: {where}: {message}")

    # ------------------------------------------------------------------------------------ structure
    def table(self, value: Any, where: str, allowed: Iterable[str] | None = None) -> Mapping[str, Any]:
        """``value`` as a table whose keys are all in ``allowed`` (if given)."""
        if not isinstance(value, dict):
            raise self.fail(where, f"must be a table, got {_short(value)}")
        if allowed is not None:
            allowed = tuple(allowed)
            for key in value:
                if key not in allowed:
                    raise self.fail(where, f"unknown key '{key}'.{did_you_mean(str(key), allowed)}")
        return value

    def entries(self, data: Mapping[str, Any], name: str, allowed: Iterable[str],
                required: bool = True) -> list[Mapping[str, Any]]:
        """The ``[[name]]`` array of tables, each checked for unknown keys, within its size limit."""
        if name not in data:
            if required:
                raise self.fail("top level", f"missing [[{name}]] entries")
            return []
        value = data[name]
        if not isinstance(value, list):
            raise self.fail("top level", f"'{name}' must be an array of tables [[{name}]], got {_short(value)}")
        limit = self.limits.table(name)
        if limit is not None and len(value) > limit:
            raise self.fail(f"[[{name}]]", f"{len(value)} entries, more than the limit of {limit} "
                                           f"(dataplan_env.household.LIMITS.{_limit_field(name)})")
        allowed = tuple(allowed)
        return [self.table(entry, f"{name}[{n}]", allowed) for n, entry in enumerate(value)]

    # -------------------------------------------------------------------------------------- scalars
    def get(self, table: Mapping[str, Any], key: str, where: str, kind: type | tuple[type, ...],
            default: Any = ...) -> Any:
        """``table[key]`` of type ``kind`` (a missing key gives ``default``, or an error without one)."""
        if key not in table:
            if default is ...:
                raise self.fail(where, f"missing key '{key}'")
            return default
        value = table[key]
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if isinstance(value, bool) and bool not in kinds or not isinstance(value, kinds):
            raise self.fail(where, f"'{key}' must be {_type_name(kind)}, got {_short(value)}")
        if isinstance(value, str) and len(value) > self.limits.text_length:
            raise self.fail(where, f"'{key}' is {len(value)} characters, more than the limit of "
                                   f"{self.limits.text_length}")
        return value

    def text(self, table: Mapping[str, Any], key: str, where: str, default: Any = ...) -> str:
        """A string field."""
        return self.get(table, key, where, str, default)  # type: ignore[no-any-return]

    def number(self, table: Mapping[str, Any], key: str, where: str, default: Any = ...) -> float:
        """A finite number field (an integer or a float, not a boolean, not nan/inf)."""
        value = self.get(table, key, where, (int, float), default)
        return self.finite(value, where, key)

    def finite(self, value: Any, where: str, key: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise self.fail(where, f"'{key}' must be a finite number, got {_short(value)}")
        if abs(value) > self.limits.coordinate:
            raise self.fail(where, f"'{key}' = {value} is beyond the limit of {self.limits.coordinate:g} m")
        return float(value)

    def numbers(self, table: Mapping[str, Any], key: str, where: str, count: int, what: str) -> tuple[float, ...]:
        """A list of exactly ``count`` finite numbers (``what`` describes it: ``"[x, y]"``)."""
        value = self.get(table, key, where, list)
        if len(value) != count:
            words = {2: "two", 3: "three", 4: "four"}.get(count, str(count))
            raise self.fail(where, f"'{key}' must be {words} numbers {what}, got {_short(value)}")
        return tuple(self.finite(v, where, key) for v in value)

    def pair(self, table: Mapping[str, Any], key: str, where: str) -> tuple[float, float]:
        """Two finite numbers ``[x, y]`` [m]."""
        x, y = self.numbers(table, key, where, 2, "[x, y]")
        return x, y

    def names(self, table: Mapping[str, Any], key: str, where: str, *, allow_single: bool = False) -> tuple[str, ...]:
        """A list of strings (missing: empty; with ``allow_single`` a lone string is a list of one)."""
        value = table.get(key, [])
        if allow_single and isinstance(value, str):
            value = [value]
        if not isinstance(value, list):
            raise self.fail(where, f"'{key}' must be a list of strings, got {_short(value)}")
        if len(value) > self.limits.list_length:
            raise self.fail(where, f"'{key}' has {len(value)} entries, more than the limit of "
                                   f"{self.limits.list_length}")
        for v in value:
            if not isinstance(v, str):
                raise self.fail(where, f"'{key}' must be a list of strings; {_short(v)} is not a string")
            if len(v) > self.limits.text_length:
                raise self.fail(where, f"'{key}' has a string of {len(v)} characters, more than the limit "
                                       f"of {self.limits.text_length}")
        return tuple(value)

    def choice(self, value: str, valid: Iterable[str], where: str, what: str) -> str:
        """``value`` if it is one of ``valid``; else an error listing the valid ones."""
        valid = tuple(valid)
        if value not in valid:
            raise self.fail(where, f"unknown {what} '{value}'.{did_you_mean(str(value), valid)}")
        return value

    def choices(self, table: Mapping[str, Any], key: str, valid: Iterable[str], where: str,
                what: str, default: Iterable[str] = ()) -> tuple[str, ...]:
        """A list of names, each one of ``valid`` (missing: ``default``)."""
        if key not in table:
            return tuple(default)
        valid = tuple(valid)
        return tuple(self.choice(v, valid, where, what) for v in self.names(table, key, where))


def _limit_field(table: str) -> str:
    return "items" if table in ("objects", "containers") else table
