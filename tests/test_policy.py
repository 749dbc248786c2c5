"""The closed-loop DaTAPlan robot: replanning after a failed pick-up, re-anticipating after an utterance,
and the non-adaptive baseline on the same seeds (Fast Downward, the env, the offline anticipator)."""

from __future__ import annotations

import dataclasses

import pytest

import dataplan_env
from dataplan_agent.anticipation import AnticipationResult, make_anticipator
from dataplan_agent.policies.dataplan import DaTAPlanRobot, PolicyRecord
from dataplan_env.env.events import PickupFailed
from dataplan_env.env.runner import EpisodeRecord, run_episode
from dataplan_env.household import load_household
from dataplan_env.humans.plan_following import PlanFollowingHuman

MORNING = "h1-morning-office"  # the offline anticipator predicts exactly this scenario's true tasks
GUESTS = ["clean_room/livingroom/vacuum", "decorate", "serve_food/dinner/pasta", "serve_drink/coke"]


def episode(adapt: bool, *, retry: bool = False, scenario: str = MORNING, **make_kw
            ) -> tuple[EpisodeRecord, PolicyRecord, DaTAPlanRobot]:
    household = load_household("household-1")
    env = dataplan_env.make("household-v0", scenario=scenario, max_time=2400.0, **make_kw)
    robot = DaTAPlanRobot(make_anticipator(household, "offline"), scenario=scenario, adapt=adapt)
    record = run_episode(env, {"robot": robot, "human": PlanFollowingHuman(retry_failed_pickups=retry)}, seed=0)
    return record, robot.record, robot


@pytest.fixture(scope="module")
def failed_pickup() -> dict[bool, tuple[EpisodeRecord, PolicyRecord, DaTAPlanRobot]]:
    # the human gives up a failed pick-up (no retry): only a replan can still reach the goal
    return {adapt: episode(adapt, pickup_failures=1) for adapt in (True, False)}


def test_anticipates_the_scenario_and_plans_once_without_deviations() -> None:
    record, log, _ = episode(True)
    assert set(log.anticipated) == set(record.tasks)  # the offline anticipator gets this scenario right
    assert record.success and log.n_replans == 0 and log.deviations == 0
    assert log.plans[0].reason == "initial" and log.plans[0].status == "solved"
    assert log.planning_s == pytest.approx(log.plans[0].planning_s)


def test_a_failed_pickup_is_replanned_once_and_the_goal_is_reached(failed_pickup) -> None:
    record, log, robot = failed_pickup[True]
    assert record.pickup_failures == 1
    assert record.success
    assert log.n_replans == 1 and [p.reason for p in log.replans] == ["pickup_failed"]
    failed_at = next(e.time for e in record.events if isinstance(e, PickupFailed))
    replan = log.replans[0]
    assert replan.time >= failed_at and replan.revision == 1 and replan.status == "solved"
    assert replan.tasks == log.anticipated  # the same anticipated tasks, from the state after the failure
    assert robot.revision == 1  # the revision published for the plan-following human
    assert log.planning_s == pytest.approx(sum(p.planning_s for p in log.plans))
    # the replan waited for a cycle when nothing ran: no action of either actor spans its time
    assert not [e for e in record.timeline if e.start < replan.time < e.end]


def test_without_adaptation_the_failed_pickup_stalls_the_plan(failed_pickup) -> None:
    # by construction: plans carry no redundant step, so the goal needs the abandoned pick-up, and the
    # non-adaptive robot only executes its own steps of the original plan
    record, log, _ = failed_pickup[False]
    assert record.pickup_failures == 1
    assert not record.success and record.makespan is None
    assert log.n_replans == 0
    adaptive = failed_pickup[True][0]
    assert len(record.completed_tasks) < len(adaptive.completed_tasks)


def test_a_retrying_human_also_gets_a_replan_and_the_goal() -> None:
    record, log, _ = episode(True, retry=True, pickup_failures=1)
    assert record.success and [p.reason for p in log.replans] == ["pickup_failed"]


def test_an_utterance_is_re_anticipated_and_replanned_for() -> None:
    interrupts = [(300.0, "Guests are coming over", GUESTS)]
    record, log, _ = episode(True, retry=True, interrupts=interrupts)
    said = [a for a in log.anticipations if a.utterance is not None]
    assert said[0].utterance == "Guests are coming over" and said[0].time >= 300.0
    assert {"decorate", "serve_drink/coke", "clean_room/livingroom/vacuum"} <= set(said[0].tasks)
    assert not set(said[0].tasks) & {"prepare_clothes/office", "prepare_office_bag", "do_laundry"}
    reasons = [p.reason for p in log.replans]
    assert reasons[0] == "utterance" and log.replans[0].tasks == said[0].tasks
    # later re-anticipations keep the utterance: they correct the guests anticipation, not the morning one
    assert set(reasons[1:]) <= {"wrong_anticipation"} and all(a.utterance for a in said)
    new_done = set(record.completed_tasks) & set(GUESTS)
    assert len(new_done) >= 2

    baseline, base_log, _ = episode(False, retry=True, interrupts=interrupts)
    assert base_log.n_replans == 0 and len(base_log.anticipations) == 1
    # by construction: the baseline only plans for the morning tasks, none of which is a guests task
    assert not set(baseline.completed_tasks) & set(GUESTS)


def test_a_preference_change_scenario_reaches_its_new_goal_only_with_adaptation() -> None:
    record, log, _ = episode(True, retry=True, scenario="h1-guests")
    heard = [a.utterance for a in log.anticipations if a.utterance]
    assert heard and set(heard) == {"Guests are coming over tonight."}
    assert record.success and set(record.tasks) <= set(record.completed_tasks)
    baseline, _, _ = episode(False, retry=True, scenario="h1-guests")
    assert not baseline.success  # the original evening plan never serves coke or decorates


def test_the_record_is_frozen_and_serialisable() -> None:
    _, log, _ = episode(True)
    with pytest.raises(dataclasses.FrozenInstanceError):
        log.deviations = 3  # type: ignore[misc]
    row = log.as_dict()
    assert row["replans"] == 0 and row["anticipated"] == list(log.anticipated)
    assert row["plans"][0]["reason"] == "initial"


class _NoTasks:
    def anticipate(self, prompt, k):
        return AnticipationResult.failure(prompt, "none", "no model")


def test_nothing_anticipated_means_the_robot_waits() -> None:
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"], max_time=60.0)
    robot = DaTAPlanRobot(_NoTasks())
    record = run_episode(env, {"robot": robot, "human": PlanFollowingHuman()}, seed=0)
    assert robot.record.anticipated == () and robot.record.plans == ()
    assert not [e for e in record.timeline if e.actor == "robot"]


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="k must be"):
        DaTAPlanRobot(_NoTasks(), k=0)
    with pytest.raises(TypeError, match="anticipate"):
        DaTAPlanRobot(object())
