"""The issue's examples of bad household files, through `dataplan plan`: one line naming file, table and
field, exit code 2, quickly (before any geometry, grounding or planning)."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from dataplan_agent.cli import main
from dataplan_env import paths

SOURCE = Path(paths.household_path("household-1")).read_text(encoding="utf-8")


def _edit(pattern: str, replacement: str) -> str:
    text, n = re.subn(pattern, replacement, SOURCE, count=1, flags=re.MULTILINE)
    assert n == 1, pattern
    return text


CASES = {
    "props": (_edit(r'^props = \["boilable".*$', "props = 5"), ["objects[0] 'egg'", "'props' must be a list"]),
    "accepts": (_edit(r'^(\[\[places\]\]\nname = "fridge"\n)', r'\1accepts = 7\n'),
                ["places[0] 'fridge'", "'accepts' must be a list"]),
    "no-id": (_edit(r'^id = "h1-morning-office"\n', ""), ["scenarios[0]", "missing key 'id'"]),
    "just_done": (_edit(r'^just_done = "prepare_food/breakfast/toast"$', "just_done = 42"),
                  ["scenarios[0] 'h1-morning-office'", "'just_done' must be a list of strings, got 42"]),
    "nan": (_edit(r"^center = \[4\.0, 6\.2\]$", "center = [nan, 7.6]"), ["doors[0]", "'center' must be a finite"]),
    "bool": (_edit(r"^width = 1\.0$", "width = true"), ["doors[0]", "'width' must be a number, got true"]),
    "20000-objects": (SOURCE + "".join(f'\n[[objects]]\nname = "thing_{i}"\ntype = "tool"\non = "countertop"\n'
                                       for i in range(20_000)),
                      ["[[objects]]", "limit of 200", "LIMITS.items"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_household_file_is_one_line_through_the_cli(case: str, tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    text, needles = CASES[case]
    house = tmp_path / "my-house.toml"
    house.write_text(text, encoding="utf-8")
    t0 = time.perf_counter()
    code = main(["plan", "--household", str(house), "--tasks", "serve_drink/juice", "--time-limit", "30"])
    elapsed = time.perf_counter() - t0
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith("dataplan: error: my-house.toml: ")
    for needle in needles:
        assert needle in err, (needle, err)
    assert elapsed < 10.0  # rejected at load, not after grounding 20,000 objects
