"""Serial, process and Ray executors write the same trials.csv rows (timing columns aside), in the same order."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from dataplan_agent.bench import h3, h4
from dataplan_agent.bench.runner import RunOptions, run_units
from dataplan_agent.cli import main
from dataplan_env.household import load_household

# a generous planner budget: on a loaded machine a 5 s search limit can expire in one run and not in the
# other, and a timed-out plan is a different (honest) row; lama-first needs about 0.2 s here and, unlike
# H3's default anytime search with its CPU budget, gives the same plans in every run
H3_ARGS = ["--households", "household-1", "household-2", "--trials", "1", "--settings", "AFHS",
           "--robot-rooms", "kitchen", "--human-rooms", "storeroom", "bathroom", "--no-progress",
           "--time-limit", "60", "--alias", "lama-first"]


def rows_without_timing(path: Path, timing: tuple[str, ...]) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return [{k: v for k, v in r.items() if k not in timing} for r in csv.DictReader(handle)]


def _square(x: int) -> list[int]:
    return [x * x]


def test_run_units_keeps_submission_order_in_processes() -> None:
    got = list(run_units(_square, list(range(7)), RunOptions(executor="processes", jobs=2, progress=False)))
    assert got == [[x * x] for x in range(7)]


def test_processes_give_the_serial_rows(tmp_path: Path) -> None:
    for name, extra in (("serial", ["--executor", "serial"]), ("processes", ["--jobs", "2"])):
        assert main(["bench", "h3", "--out", str(tmp_path / name), *H3_ARGS, *extra, "--json"]) == 0
    serial = rows_without_timing(tmp_path / "serial" / "trials.csv", h3.TIMING_COLUMNS)
    assert len(serial) == 2 * 1 * 2 * 2  # households x trials x human rooms x objectives
    assert {r["household"] for r in serial} == {"household-1", "household-2"}
    assert serial == rows_without_timing(tmp_path / "processes" / "trials.csv", h3.TIMING_COLUMNS)


def test_ray_gives_the_serial_rows(tmp_path: Path) -> None:
    ray = pytest.importorskip("ray")
    config = h4.H4Config((load_household("household-1"),), goals=(("do_laundry",), ("serve_drink/juice", "do_laundry")),
                         errors=(1, 2), time_limit_s=60.0)
    h4.run_h4(config, tmp_path / "serial", RunOptions(executor="serial", progress=False))
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,  # the local instance the runner uses
             _node_ip_address="127.0.0.1")
    try:
        h4.run_h4(config, tmp_path / "ray", RunOptions(executor="ray", jobs=2, progress=False))
    finally:
        ray.shutdown()
    serial = rows_without_timing(tmp_path / "serial" / "trials.csv", h4.TIMING_COLUMNS)
    assert len(serial) == 4
    assert serial == rows_without_timing(tmp_path / "ray" / "trials.csv", h4.TIMING_COLUMNS)


@pytest.mark.parametrize(("argv", "message"), [
    (["--executor", "spark"], "invalid choice: 'spark'"),
    (["--jobs", "0"], "jobs must be a positive integer"),
    (["--ray-address", "127.0.0.1:6379"], "--ray-address needs --executor ray"),
    (["--executor", "ray", "--ray-address", "127.0.0.1:9"], "cannot reach the Ray cluster at 127.0.0.1:9"),
])
def test_bad_run_options_are_one_line_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str],
                                             message: str) -> None:
    code = None
    try:
        code = main(["bench", "h3", "--out", str(tmp_path), "--trials", "1", *argv])
    except SystemExit as exit_:  # argparse's own errors
        code = int(exit_.code or 0)
    assert code == 2
    assert message in capsys.readouterr().err
