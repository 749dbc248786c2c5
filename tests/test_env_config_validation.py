"""`dataplan_env.make` options: NumPy scalars accepted, wrong types rejected with one clear line."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import dataplan_env
from dataplan_env.env.config import EnvConfig, Interrupt
from dataplan_env.env.runner import EpisodeRecord, run_episode


@pytest.mark.parametrize(
    ("options", "field", "value"),
    [
        ({"pickup_failures": np.int64(2)}, "pickup_failures", 2),
        ({"max_cycles": np.int32(7)}, "max_cycles", 7),
        ({"pickup_failure_prob": np.float32(0.5)}, "pickup_failure_prob", 0.5),
        ({"max_time": np.float64(900.0)}, "max_time", 900.0),
        ({"time_cost": np.float32(0.25)}, "time_cost", 0.25),
        ({"tasks": ("serve_drink/juice",)}, "tasks", ("serve_drink/juice",)),
        ({"tasks": [np.str_("serve_drink/juice")]}, "tasks", ("serve_drink/juice",)),
    ],
)
def test_numpy_scalars_and_sequences_are_accepted_as_plain_values(options: dict[str, Any], field: str,
                                                                   value: object) -> None:
    config = EnvConfig(**options)
    got = getattr(config, field)
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize(
    ("options", "needle"),
    [
        ({"tasks": {"serve_drink/juice": 1}}, "tasks must be a non-empty list of task ids"),
        ({"tasks": {"serve_drink/juice"}}, "tasks must be a non-empty list"),
        ({"tasks": 5}, "tasks must be a non-empty list"),
        ({"tasks": ["serve_drink/juice", 5]}, "5 is not one"),
        ({"tasks": [None]}, "None is not one"),
        ({"max_cycles": True}, "max_cycles must be an integer >= 1 or None, got True"),
        ({"max_cycles": 2.5}, "max_cycles must be an integer"),
        ({"pickup_failures": True}, "pickup_failures must be an integer >= 0, got True"),
        ({"pickup_failures": -1}, "pickup_failures must be an integer >= 0"),
        ({"pickup_failure_prob": math.nan}, "pickup_failure_prob must be a probability"),
        ({"pickup_failure_prob": True}, "pickup_failure_prob must be a probability"),
        ({"max_time": True}, "max_time must be a positive number of seconds"),
        ({"max_time": math.inf}, "max_time must be a positive number"),
        ({"wait_s": "1"}, "wait_s must be a positive number"),
        ({"time_cost": True}, "time_cost must be a finite number"),
        ({"interrupts": 5}, "interrupts must be a list of (time_s, utterance, [task ids])"),
        ({"interrupts": "10:hi"}, "interrupts must be a list"),
        ({"interrupts": [(10, "hi", {"decorate": 1})]}, "'tasks' must be a non-empty list of task ids"),
        ({"interrupts": [(True, "hi", ["decorate"])]}, "interrupt time_s must be a number of seconds"),
        ({"interrupts": [(10, "hi", [5])]}, "5 is not one"),
        ({"interrupts": [(3600, "Guests", ["decorate"])]}, "at or after max_time 3600 s"),
        ({"interrupts": [(100, "Guests", ["decorate"])], "max_time": 50}, "move it before max_time"),
        ({"starts": 5}, "starts must be a mapping {actor: place}"),
        ({"starts": {"robot": 5}}, "the start of 'robot' must be a place name"),
        ({"starts": ["robot"]}, "starts must be a mapping"),
        ({"setting": 5}, "setting must be a string"),
        ({"scenario": ["h1-guests"]}, "scenario must be a scenario id"),
    ],
)
def test_bad_options_raise_one_clear_value_error(options: dict[str, Any], needle: str) -> None:
    with pytest.raises(ValueError) as info:
        EnvConfig(**options)
    assert needle in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("options", "needle"),
    [
        ({"tasks": {"serve_drink/juice": 1}}, "tasks must be a non-empty list"),
        ({"max_cycles": True}, "max_cycles must be an integer"),
        ({"setting": 5}, "unknown speed setting '5'"),
        ({"starts": {"robot": 5}}, "'robot' must be a place name"),
        ({"interrupts": [(5000.0, "Guests are coming over", ["decorate"])]}, "at or after max_time"),
        ({"scenario": "h1-guests", "max_time": 600}, "at or after max_time 600 s"),
    ],
)
def test_make_rejects_bad_options_before_building_the_env(options: dict[str, Any], needle: str) -> None:
    with pytest.raises(ValueError, match=None) as info:
        dataplan_env.make("household-v0", **options)
    assert needle in str(info.value)


def test_make_accepts_numpy_pickup_failures_and_runs() -> None:
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"], pickup_failures=np.int64(2))
    assert env.unwrapped.episode.config.pickup_failures == 2


def test_interrupt_coerce_from_mapping_and_tuple() -> None:
    a = Interrupt.coerce({"time_s": np.float32(5), "utterance": "hi", "tasks": ["decorate"]})
    b = Interrupt.coerce((5, "hi", ("decorate",)))
    assert a == b and isinstance(a.time_s, float)


def test_an_episode_is_a_success_exactly_when_it_has_a_makespan() -> None:
    from dataplan_agent.policies.open_loop import OpenLoopRobot
    from dataplan_env.humans import make_human

    def run(**options: Any) -> tuple[EpisodeRecord, bool]:
        env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"], **options)
        policies = {"robot": OpenLoopRobot(["serve_drink/juice"]), "human": make_human("plan-following")}
        return run_episode(env, policies, seed=0), env.unwrapped.episode.all_done

    done, _ = run()
    assert done.success and done.makespan is not None
    # cut by max_cycles when the tasks are done but a preference change is still to come: not a success
    cut, all_done = run(max_cycles=done.cycles, interrupts=[(3000.0, "Guests are coming over", ["decorate"])])
    assert all_done and cut.completed_tasks == ("serve_drink/juice",)
    assert not cut.success and cut.makespan is None
    with pytest.raises(ValueError, match="inconsistent episode record"):
        EpisodeRecord(success=True, makespan=None, sum_cost=0.0, both_busy_s=0.0, human_pickups=0,
                      pickup_failures=0, events=(), timeline=(), time=0.0, cycles=0, tasks=(),
                      completed_tasks=(), episode_return=0.0)


@pytest.mark.parametrize("options", [{"wait_s": 1e-9}, {"max_time": 1e300}, {"max_time": 2e6, "wait_s": 1.0}])
def test_a_horizon_of_too_many_clock_ticks_is_rejected(options: dict[str, Any]) -> None:
    # a waiting episode would take forever (and a huge clock stops advancing in floating point)
    with pytest.raises(ValueError, match="clock ticks"):
        EnvConfig(**options)
    assert EnvConfig(max_time=1e6, wait_s=1.0).max_time == 1e6


def test_interrupts_of_the_wrong_type_beside_a_scenario_are_one_option_error() -> None:
    from dataplan_env.env.config import OptionError

    with pytest.raises(OptionError, match="interrupts must be a list"):
        dataplan_env.make("household-v0", scenario="h1-guests", interrupts=5)
