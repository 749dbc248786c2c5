"""Code layout rules, each with a test that it can fail on a tiny synthetic tree:

- no import cycles between the project's modules, counting imports inside functions and under
  ``if TYPE_CHECKING`` (both only hide a cycle) and relative imports;
- modules stay small (at most ``MAX_MODULE_LINES`` lines);
- every project exception derives from the one root, ``dataplan_env.errors.DataplanError``;
- the actors and the speed settings are spelled once, in ``dataplan_env/constants.py``.
"""

from __future__ import annotations

import ast
import builtins
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("dataplan_env", "dataplan_agent", "benchmarks")
MAX_MODULE_LINES = 400
ERROR_ROOT = "DataplanError"
# Known exceptions to the rules (none today): a rule tolerates exactly these and fails once an entry is
# no longer needed, so the lists cannot go stale.
CYCLES_PENDING: list[list[str]] = []
OFF_ROOT_PENDING: set[str] = set()
SPELLED_ONCE = {("robot", "human"): "ACTORS", ("HFAS", "AFHS"): "SETTINGS"}
SPELLING_HOME = "dataplan_env.constants"
SPELLING_PENDING: set[str] = set()

_BUILTIN_EXCEPTIONS = {n for n, v in vars(builtins).items() if isinstance(v, type) and issubclass(v, BaseException)}
_BUILTIN_WARNINGS = {n for n, v in vars(builtins).items() if isinstance(v, type) and issubclass(v, Warning)}


def project_modules(root: Path, packages: tuple[str, ...]) -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` file under ``root/<package>``."""
    out = {}
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = path
    return out


def _imported_names(path: Path, module: str) -> list[str]:
    """Every module name ``module`` imports anywhere in its file (relative imports resolved)."""
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    names: list[str] = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                stem = package[: len(package) - node.level + 1]
                base = ".".join(stem + ([base] if base else []))
            names += [base] + [f"{base}.{a.name}" for a in node.names]
    return names


def import_graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> the project modules it imports.  A package's ``__init__`` re-exports its modules, so a
    module importing its own enclosing package is no edge (``pkg.mod`` -> ``pkg``)."""
    known = set(modules)
    return {m: {i for i in _imported_names(p, m) if i in known and i != m and not m.startswith(i + ".")}
            for m, p in modules.items()}


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected sets of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def oversized_modules(modules: dict[str, Path], limit: int = MAX_MODULE_LINES) -> dict[str, int]:
    """Module -> its line count, for the modules over ``limit`` lines."""
    sizes = {m: len(p.read_text().splitlines()) for m, p in modules.items()}
    return {m: n for m, n in sizes.items() if n > limit}


def exceptions_off_root(modules: dict[str, Path], root: str = ERROR_ROOT) -> dict[str, str]:
    """Exception class -> its module, for the project's exception classes not derived from ``root``.

    Read from the source (no imports): a class is an exception when its bases reach a builtin exception
    or a name ending in ``Error``/``Exception`` (a third-party one); warnings are not errors.
    """
    bases: dict[str, set[str]] = {}
    where: dict[str, str] = {}
    for module, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef):
                names = {b.id if isinstance(b, ast.Name) else b.attr for b in node.bases
                         if isinstance(b, ast.Name | ast.Attribute)}
                bases.setdefault(node.name, set()).update(names)
                where[node.name] = module

    def reaches(name: str, targets: set[str], seen: frozenset[str] = frozenset()) -> bool:
        if name in targets:
            return True
        return any(reaches(b, targets, seen | {name}) for b in bases.get(name, ()) if b not in seen)

    foreign = {b for names in bases.values() for b in names if b not in bases}  # builtin or third-party
    foreign_exceptions = {b for b in foreign if b in _BUILTIN_EXCEPTIONS or b.endswith(("Error", "Exception"))}
    exceptions = {n for n in bases if reaches(n, foreign_exceptions) and not reaches(n, _BUILTIN_WARNINGS)}
    return {n: where[n] for n in sorted(exceptions) if n != root and not reaches(n, {root})}


def literal_spellings(modules: dict[str, Path]) -> dict[str, list[int]]:
    """Module -> the lines where a tuple or list literal spells out a :data:`SPELLED_ONCE` value."""
    out: dict[str, list[int]] = {}
    for module, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            values = tuple(e.value if isinstance(e, ast.Constant) else e for e in getattr(node, "elts", ()))
            if isinstance(node, ast.Tuple | ast.List) and values in SPELLED_ONCE:
                out.setdefault(module, []).append(node.lineno)
    return out


# --------------------------------------------------------------------------------------- the rules
def test_no_import_cycles() -> None:
    assert import_cycles(import_graph(project_modules(ROOT, PACKAGES))) == CYCLES_PENDING


def test_modules_stay_small() -> None:
    assert oversized_modules(project_modules(ROOT, PACKAGES)) == {}, "split these modules along a concept"


def test_every_project_exception_derives_from_the_root() -> None:
    off = exceptions_off_root(project_modules(ROOT, PACKAGES))
    assert set(off) == OFF_ROOT_PENDING, (
        f"derive these from dataplan_env.errors (BadInputError, ToolError or InternalError): {off}")


def test_actors_and_settings_are_spelled_once() -> None:
    found = literal_spellings(project_modules(ROOT, PACKAGES))
    assert SPELLING_HOME in found  # the rule sees the one spelling
    stray = {m: lines for m, lines in found.items() if m != SPELLING_HOME}
    assert set(stray) == SPELLING_PENDING, f"read these from {SPELLING_HOME} ({', '.join(SPELLED_ONCE.values())}): {stray}"


def test_the_exception_rule_sees_the_known_classes() -> None:
    """The rule reads real classes: the fourteen the error root was introduced for are all exceptions."""
    modules = project_modules(ROOT, PACKAGES)
    every = exceptions_off_root(modules, root="NoSuchRoot")
    assert {"HouseholdError", "TaskError", "NoPathError", "OptionError", "FastDownwardNotFoundError",
            "InvariantError", "MalformedResponseError", "RenderUnavailable", "ModelFilesMissing",
            "EmbodimentMismatch", "OutcomeMismatchError", "IllegalActionError", "BlockedPointError",
            "GroundingLimitError", "BadInputError", "ToolError", "InternalError"} <= set(every)
    assert "TornRowWarning" not in every and "AnticipationFallbackWarning" not in every


# ------------------------------------------------------------------- the rules can fail (synthetic)
def _tree(tmp_path: Path, files: dict[str, str]) -> dict[str, Path]:
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return project_modules(tmp_path, ("pkg",))


@pytest.mark.parametrize("how", [
    "if TYPE_CHECKING:\n    from pkg.b import B\n",
    "def f():\n    from pkg import b\n",
    "from . import b\n",
    "from .b import B\n",
])
def test_cycle_rule_fails_on_a_hidden_cycle(tmp_path: Path, how: str) -> None:
    modules = _tree(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/a.py": "from typing import TYPE_CHECKING\n" + how,
        "pkg/b.py": "import pkg.a\nclass B: ...\n",
        "pkg/c.py": "import pkg.a\n",  # a one-way edge is no cycle
    })
    assert import_cycles(import_graph(modules)) == [["pkg.a", "pkg.b"]]


def test_cycle_rule_ignores_a_module_importing_its_package(tmp_path: Path) -> None:
    modules = _tree(tmp_path, {"pkg/__init__.py": "from pkg.a import A\n", "pkg/a.py": "import pkg\nA = 1\n"})
    assert import_cycles(import_graph(modules)) == []


def test_size_rule_fails_on_a_long_module(tmp_path: Path) -> None:
    modules = _tree(tmp_path, {"pkg/__init__.py": "", "pkg/long.py": "x = 1\n" * (MAX_MODULE_LINES + 1),
                               "pkg/short.py": "x = 1\n" * MAX_MODULE_LINES})
    assert oversized_modules(modules) == {"pkg.long": MAX_MODULE_LINES + 1}


def test_root_rule_fails_on_an_exception_off_the_root(tmp_path: Path) -> None:
    modules = _tree(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/errors.py": "class DataplanError(Exception): ...\nclass BadInputError(DataplanError): ...\n",
        "pkg/a.py": ("import pkg.errors\nfrom pkg.errors import BadInputError\n"
                     "class Fine(BadInputError, ValueError): ...\n"
                     "class AlsoFine(pkg.errors.DataplanError): ...\n"
                     "class FineChild(Fine): ...\n"
                     "class Stray(ValueError): ...\n"
                     "class StrayChild(Stray): ...\n"
                     "class WrapsThirdParty(anthropic.APIError): ...\n"
                     "class JustAWarning(UserWarning): ...\n"
                     "class NotAnException: ...\n"),
    })
    assert exceptions_off_root(modules) == {"Stray": "pkg.a", "StrayChild": "pkg.a", "WrapsThirdParty": "pkg.a"}


def test_spelling_rule_fails_on_a_literal(tmp_path: Path) -> None:
    modules = _tree(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/a.py": ('ACTORS = ("robot", "human")\n'
                     'for s in ["HFAS", "AFHS"]:\n    pass\n'
                     'other = ("human", "robot"), ("HFAS",)\n'
                     'doc = """(\'robot\', \'human\')"""\n'),
    })
    assert literal_spellings(modules) == {"pkg.a": [1, 2]}
