"""Semantics of household-v0: make() validation, masks, locks, the event clock, rewards, termination,
truncation, illegal actions, interrupts and pick-up failures."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import dataplan_env
from dataplan_env.costs import cost_model_for
from dataplan_env.env.aec import IllegalActionError
from dataplan_env.env.events import Utterance
from dataplan_env.env.runner import run_episode
from dataplan_env.household import HouseholdError, load_household
from dataplan_env.humans.plan_following import PlanFollowingHuman
from dataplan_env.humans.random import RandomHuman
from dataplan_env.plan_channel import PlanStep, SharedPlan
from dataplan_env.symbolic.replay import applicable
from dataplan_env.tasks import TaskError

H1 = load_household("household-1")


def seconds(action: str) -> float:
    schema, *args = action.split(" ")
    return cost_model_for(H1, "HFAS").tenths(schema, tuple(args)) / 10  # the env runs on tenths / 10


def cycle(env, robot: str = "wait", human: str = "wait") -> None:
    raw = env.unwrapped
    assert env.agent_selection == "robot"
    env.step(raw.action_index("robot", robot))
    env.step(raw.action_index("human", human))


def legal(env, agent: str, action: str) -> bool:
    return bool(env.unwrapped.episode.mask(agent)[env.unwrapped.action_index(agent, action)])


# ------------------------------------------------------------------------------------------- make()
def test_make_defaults_give_a_sensible_episode() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    raw = env.unwrapped
    assert env.agents == ["robot", "human"]
    assert raw.config.tasks == ("prepare_food/breakfast/boiled_eggs", "serve_drink/juice")
    assert raw.config.setting == "HFAS" and raw.config.max_time == 3600.0
    assert env.infos["human"]["tasks"] == raw.config.tasks
    assert "tasks" not in env.infos["robot"]  # the robot never sees the true tasks


def test_unknown_env_id_lists_the_valid_ones() -> None:
    with pytest.raises(ValueError, match="household-v0"):
        dataplan_env.make("household-v1")


def test_unknown_keyword_lists_the_valid_ones() -> None:
    with pytest.raises(TypeError) as info:
        dataplan_env.make("household-v0", max_tiem=10)
    assert "max_tiem" in str(info.value) and "max_time" in str(info.value)


@pytest.mark.parametrize("kwargs, error, text", [
    ({"setting": "FAST"}, HouseholdError, "HFAS"),
    ({"illegal_action": "ignore"}, ValueError, "raise, wait"),
    ({"sim": "mujoco", "mode": "fast"}, ValueError, "kinematic, hybrid"),
    ({"sim": "unity"}, ValueError, "symbolic"),
    ({"tasks": ["make_tea"]}, TaskError, "serve_drink/juice"),
    ({"human": "lazy"}, ValueError, "plan-following"),
    ({"max_time": -1}, ValueError, "max_time"),
    ({"pickup_failure_prob": 2.0}, ValueError, "pickup_failure_prob"),
    ({"interrupts": [(5.0, "hello")]}, ValueError, "interrupt"),
    ({"starts": {"robot": "garage"}}, HouseholdError, "fridge"),
    ({"scenario": "h1-nope"}, HouseholdError, "Valid choices"),
    ({"render_mode": "window"}, ValueError, "rgb_array"),
])
def test_bad_keywords_raise_naming_the_fix(kwargs: dict, error: type, text: str) -> None:
    with pytest.raises(error, match=text):
        dataplan_env.make("household-v0", **kwargs)


def test_scenario_sets_situation_tasks_and_interrupt() -> None:
    env = dataplan_env.make("household-2-v0", scenario="h2-guests")
    env.reset(seed=0)
    raw = env.unwrapped
    assert raw.config.tasks == ("throw_leftovers", "wash_dishes", "store_remaining_food", "charge_devices")
    (interrupt,) = raw.config.interrupts
    assert interrupt.time_s == 1800.0 and "Guests" in interrupt.utterance
    assert "(leftover pasta)" in raw.episode.compiled.grounding.statics  # the h2-evening situation
    with pytest.raises(ValueError, match="not both"):
        dataplan_env.make("household-2-v0", scenario="h2-guests", tasks=["decorate"])


def test_import_is_light() -> None:
    code = "import dataplan_env, sys; print('pettingzoo' in sys.modules, 'gymnasium' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]


# ------------------------------------------------------------------------------------ spaces, masks
def test_action_space_is_wait_plus_the_actors_ground_actions_in_order() -> None:
    env = dataplan_env.make("household-v0")
    raw = env.unwrapped
    g = raw.episode.compiled.grounding
    for agent in ("robot", "human"):
        mine = [a.name for a in g.actions if a.actor == agent]
        assert env.action_space(agent).n == 1 + len(mine)
        assert raw.action_name(agent, 0) == "wait" and raw.action_index(agent, "wait") == 0
        for k in (1, 2, len(mine) // 2, len(mine)):
            assert raw.action_name(agent, k) == mine[k - 1]
            assert raw.action_index(agent, mine[k - 1]) == k
    with pytest.raises(KeyError, match="human action"):
        raw.action_index("robot", "pick human phone sofa h2 h1")


def test_mask_is_exactly_the_applicable_actions() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    e = env.unwrapped.episode
    state = frozenset(np.flatnonzero(e.truth).tolist())
    for agent in ("robot", "human"):
        obs = env.unwrapped.observe(agent)
        assert obs["action_mask"].dtype == np.int8
        actions = [a for a in e.compiled.grounding.actions if a.actor == agent]
        expected = [1] + [int(applicable(a, state)) for a in actions]
        assert obs["action_mask"].tolist() == expected


def test_observations_never_alias_the_engine() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    first = env.unwrapped.observe("robot")
    first["observation"][:] = 0.5
    first["action_mask"][:] = 0
    again = env.unwrapped.observe("robot")
    assert again["action_mask"][0] == 1 and not np.all(again["observation"] == 0.5)


def test_observation_layout_describes_the_vector() -> None:
    env = dataplan_env.make("household-v0", interrupts=[(5.0, "guests are coming over", ["decorate"])])
    env.reset(seed=0)
    raw = env.unwrapped
    layout = raw.observation_layout()
    obs = raw.observe("human")["observation"]
    assert layout["size"] == obs.shape[0] == raw.observation_space("human")["observation"].shape[0]
    facts = {f for f, v in zip(layout["fact_names"], obs[layout["facts"]], strict=True) if v}
    assert facts == set(env.infos["human"]["facts"])
    cycle(env, robot="move robot charging_point fridge")
    obs = raw.observe("human")["observation"]
    onehot = obs[layout["other_action_schema"]]
    assert onehot.sum() == 1 and layout["schema_names"][int(onehot.argmax())] == "move"
    assert 0 < obs[layout["other_remaining"]] < 1 and obs[layout["busy"]] == 0
    assert raw.observe("robot")["observation"][layout["busy"]] == 1


# ------------------------------------------------------------------------------------ event clock
def test_effects_apply_at_completion_and_the_clock_jumps_to_it() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    move_r, move_h = "move robot charging_point fridge", "move human sofa sink"
    cycle(env, robot=move_r, human=move_h)
    first = min(seconds(move_r), seconds(move_h))
    assert env.infos["robot"]["time"] == first
    assert "(at human sink)" in env.infos["robot"]["facts"]  # the human's move ended first
    assert "(at robot fridge)" not in env.infos["robot"]["facts"]  # the robot's is still running
    assert "(at robot charging_point)" in env.infos["robot"]["facts"]
    assert env.infos["human"]["current_actions"] == {"robot": move_r, "human": None}
    assert env.unwrapped.observe("robot")["action_mask"].sum() == 1  # busy: only wait
    cycle(env)
    assert env.infos["robot"]["time"] == seconds(move_r)
    assert "(at robot fridge)" in env.infos["robot"]["facts"]
    assert [e["type"] for e in env.infos["robot"]["events"]] == ["end"]


def test_waiting_with_nothing_running_ticks_wait_s() -> None:
    env = dataplan_env.make("household-v0", wait_s=2.5)
    env.reset(seed=0)
    cycle(env)
    cycle(env)
    assert env.infos["robot"]["time"] == 5.0
    assert env.rewards["robot"] == pytest.approx(-0.001 * 2.5)


def test_same_cycle_conflict_the_robot_wins() -> None:
    env = dataplan_env.make("household-v0", starts={"robot": "sofa", "human": "sofa"})
    env.reset(seed=0)
    assert legal(env, "human", "pick human phone sofa h2 h1") and legal(env, "robot", "pick robot phone sofa h2 h1")
    cycle(env, robot="pick robot phone sofa h2 h1", human="pick human phone sofa h2 h1")
    (conflict,) = [e for e in env.infos["human"]["events"] if e["type"] == "conflict"]
    assert conflict["action"] == "pick human phone sofa h2 h1" and conflict["with"] == "pick robot phone sofa h2 h1"
    assert env.infos["robot"]["time"] == seconds("pick robot phone sofa h2 h1")  # the human's became a wait
    assert "(holding robot phone)" in env.infos["robot"]["facts"]
    assert env.unwrapped.episode.locked_objects("robot") == ()  # released at completion


def test_objects_locked_by_the_other_actor_are_masked() -> None:
    # an interrupt at 1 s ends a cycle while the robot's 5.6 s pick still runs
    env = dataplan_env.make("household-v0", starts={"robot": "sofa", "human": "sofa"},
                            interrupts=[(1.0, "hello", ["serve_drink/juice"])])
    env.reset(seed=0)
    cycle(env, robot="pick robot phone sofa h2 h1")
    assert env.infos["robot"]["time"] == 1.0
    assert env.unwrapped.episode.locked_objects("robot") == ("phone",)
    assert "(on phone sofa)" in env.infos["human"]["facts"]  # the preconditions hold ...
    assert not legal(env, "human", "pick human phone sofa h2 h1")  # ... but the phone is locked
    env.step(0)
    with pytest.raises(IllegalActionError, match="locked by robot: phone"):
        env.step(env.unwrapped.action_index("human", "pick human phone sofa h2 h1"))


# --------------------------------------------------------------------------- rewards and episode end
CASUAL = ["move human sofa closet", "open human closet", "pick human casual_clothes closet h2 h1",
          "move human closet ironing_board", "place human casual_clothes ironing_board h2 h1"]


def test_reward_termination_and_completed_tasks() -> None:
    env = dataplan_env.make("household-v0", tasks=["prepare_clothes/casual"], time_cost=0.01)
    env.reset(seed=0)
    total = 0.0
    for n, action in enumerate(CASUAL):
        assert not env.terminations["robot"]
        cycle(env, human=action)
        total += env.rewards["robot"]
        assert env.rewards["robot"] == env.rewards["human"]
        done = n == len(CASUAL) - 1
        assert env.terminations == {"robot": done, "human": done}
    end = sum(seconds(a) for a in CASUAL)
    assert env.infos["robot"]["time"] == pytest.approx(end)
    assert total == pytest.approx(1.0 - 0.01 * end)
    assert env.infos["robot"]["completed_tasks"] == ("prepare_clothes/casual",)
    assert env.unwrapped.episode.goal_time == pytest.approx(end)
    env.step(None)
    env.step(None)
    assert env.agents == []


def test_truncation_at_max_time_and_max_cycles() -> None:
    env = dataplan_env.make("household-v0", max_time=3.0)
    env.reset(seed=0)
    for _ in range(3):
        assert not env.truncations["robot"]
        cycle(env)
    assert env.truncations == {"robot": True, "human": True} and env.infos["robot"]["time"] == 3.0
    env = dataplan_env.make("household-v0", max_time=10.0)
    env.reset(seed=0)
    cycle(env, robot="move robot charging_point fridge")  # 30 s of travel: cut at max_time
    assert env.truncations["robot"] and env.infos["robot"]["time"] == 10.0
    assert env.unwrapped.episode.timeline[-1].outcome == "cut"
    env = dataplan_env.make("household-v0", max_cycles=2)
    env.reset(seed=0)
    cycle(env)
    assert not env.truncations["robot"]
    cycle(env)
    assert env.truncations["human"]


# ---------------------------------------------------------------------------------- illegal actions
def test_illegal_action_raises_a_clear_error() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    with pytest.raises(IllegalActionError, match=r"missing \(at robot fridge\)"):
        env.step(env.unwrapped.action_index("robot", "pick robot egg fridge h2 h1"))
    with pytest.raises(IllegalActionError, match="Discrete"):
        env.step(10**6)
    with pytest.raises(IllegalActionError, match="not None"):
        env.step(None)


def test_illegal_action_option_treats_it_as_wait() -> None:
    env = dataplan_env.make("household-v0", illegal_action="wait")
    env.reset(seed=0)
    env.step(env.unwrapped.action_index("robot", "pick robot egg fridge h2 h1"))
    env.step(0)
    assert env.infos["robot"]["time"] == 1.0  # both waited
    (event,) = env.infos["robot"]["events"]
    assert event == {"type": "illegal", "time": 0.0, "actor": "robot", "action": "pick robot egg fridge h2 h1"}
    with pytest.raises(IllegalActionError):
        env.step(10**6)  # out of range is never a wait


def test_a_busy_actor_may_only_wait() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    cycle(env, robot="move robot charging_point fridge", human="move human sofa sink")
    with pytest.raises(IllegalActionError, match="busy"):
        env.step(env.unwrapped.action_index("robot", "move robot charging_point sofa"))


# ------------------------------------------------------------------------------------- interrupts
def test_interrupt_emits_its_utterance_at_its_time_and_changes_the_tasks() -> None:
    text = "guests are coming over"
    env = dataplan_env.make("household-v0", interrupts=[(10.0, text, ["decorate"])])
    env.reset(seed=0)
    cycle(env, robot="move robot charging_point fridge")  # a 30 s move: the clock stops at 10 s
    info_r, info_h = env.infos["robot"], env.infos["human"]
    assert info_r["time"] == 10.0
    assert {"type": "utterance", "time": 10.0, "text": text} in info_r["events"]
    assert info_r["utterance"] == info_h["utterance"] == text
    assert info_h["tasks"] == ("decorate",) and "tasks" not in info_r
    assert all("decorate" not in str(e) for e in info_r["events"])
    slot = env.unwrapped.observation_layout()["utterance"]
    assert env.unwrapped.observe("robot")["observation"][slot].tolist() == [1.0]
    history = env.unwrapped.episode.history
    assert history[-1] == Utterance(10.0, text, ("decorate",))  # the record (not the robot) keeps the new tasks


def test_interrupt_tasks_become_the_goal() -> None:
    env = dataplan_env.make("household-v0", tasks=["decorate"],
                            interrupts=[(1.0, "I am working from home today", ["prepare_clothes/casual"])])
    env.reset(seed=0)
    cycle(env)
    for action in CASUAL:
        cycle(env, human=action)
    assert env.terminations["robot"]
    assert env.infos["robot"]["completed_tasks"] == ("prepare_clothes/casual",)


# ----------------------------------------------------------------------------------- pick-up failures
def test_scheduled_pickup_failures_take_time_without_effect() -> None:
    env = dataplan_env.make("household-v0", pickup_failures=2, starts={"human": "closet"})
    env.reset(seed=0)
    cycle(env, human="open human closet")
    pick = "pick human casual_clothes closet h2 h1"
    for attempt in range(3):
        cycle(env, human=pick)
        holding = "(holding human casual_clothes)" in env.infos["human"]["facts"]
        failed = [e for e in env.infos["human"]["events"] if e["type"] == "pickup_failed"]
        assert holding == (attempt == 2) and len(failed) == (attempt < 2)
        assert env.infos["human"]["time"] == pytest.approx(seconds("open human closet")
                                                           + seconds(pick) * (attempt + 1))
    e = env.unwrapped.episode
    assert e.human_pickups == 3 and e.pickup_failures == 2


def test_robot_pickups_never_fail() -> None:
    env = dataplan_env.make("household-v0", pickup_failures=5, starts={"robot": "sofa"})
    env.reset(seed=0)
    cycle(env, robot="pick robot phone sofa h2 h1")
    assert "(holding robot phone)" in env.infos["robot"]["facts"]


def test_probabilistic_pickup_failures_are_reproducible_for_a_seed() -> None:
    def failures(seed: int) -> list[float]:
        env = dataplan_env.make("household-v0", pickup_failure_prob=0.5, starts={"human": "closet"},
                                tasks=["prepare_clothes/casual"])
        env.reset(seed=seed)
        cycle(env, human="open human closet")
        out = []
        for _ in range(12):
            if env.terminations["robot"]:
                break
            if "(holding human casual_clothes)" in env.infos["human"]["facts"]:
                cycle(env, human="place human casual_clothes closet h2 h1")
            else:
                cycle(env, human="pick human casual_clothes closet h2 h1")
            out += [e["time"] for e in env.infos["human"]["events"] if e["type"] == "pickup_failed"]
        return out

    assert failures(3) == failures(3)
    assert len({tuple(failures(s)) for s in range(6)}) > 1


def test_plan_following_human_skips_planned_pickups() -> None:
    steps = tuple(PlanStep(n, "human", a, (n - 1,) if n else ()) for n, a in enumerate(CASUAL))
    plan = SharedPlan(steps)
    human = PlanFollowingHuman(skip_pickups=1, plan=plan)
    env = dataplan_env.make("household-v0", tasks=["prepare_clothes/casual"], max_time=120.0)
    record = run_episode(env, {"human": human}, seed=0)
    assert human.skipped == ["pick human casual_clothes closet h2 h1"]
    assert not record.success and record.human_pickups == 0


def test_runner_is_deterministic_for_a_seed() -> None:
    def run(seed: int):
        env = dataplan_env.make("household-v0", max_time=300.0, pickup_failure_prob=0.3)
        return run_episode(env, {"robot": RandomHuman(), "human": RandomHuman()}, seed=seed)

    a, b, c = run(7), run(7), run(8)
    assert a.timeline == b.timeline and a.events == b.events
    assert a.timeline != c.timeline


def test_human_may_be_an_object() -> None:
    human = RandomHuman()
    env = dataplan_env.make("household-v0", human=human)
    assert env.unwrapped.human_model is human
    with pytest.raises(TypeError, match="reset"):
        dataplan_env.make("household-v0", human=object())
