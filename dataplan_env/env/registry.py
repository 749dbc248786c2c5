"""Env ids and :func:`make`.  Importing this module is cheap; PettingZoo is imported by ``make``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from dataplan_env.constants import DEFAULT_CLEARANCE, DEFAULT_SETTING
from dataplan_env.names import did_you_mean

if TYPE_CHECKING:
    from dataplan_env.env.aec import HouseholdAEC
    from dataplan_env.household import Household

ENV_IDS: Mapping[str, str] = {"household-v0": "household-1", "household-2-v0": "household-2"}
"""Env id -> household name."""

GYM_MAX_EPISODE_STEPS = 500
"""Gymnasium's step limit on every registered id (a real episode takes tens of steps; a policy that only
waits would otherwise run ``max_time / wait_s`` = 3,600 of them)."""
GYM_IDS: Mapping[str, dict[str, Any]] = {
    "dataplan_env/HouseholdRobot-v0": {},  # the Dict observation {observation, action_mask}
    "dataplan_env/HouseholdRobotFlat-v0": {"observation": "flat"},  # a Box with the goal; action_masks()
}
"""The single-agent robot ids Gymnasium knows (each ``dataplan_env.wrappers:HouseholdRobotEnv`` with these
keywords and :data:`GYM_MAX_EPISODE_STEPS`); registered by ``import dataplan_env`` in either import order."""


def register_gymnasium() -> None:
    """Register :data:`GYM_IDS` with Gymnasium (idempotent; the entry point is imported by ``gym.make``)."""
    import gymnasium

    for env_id, kwargs in GYM_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="dataplan_env.wrappers:HouseholdRobotEnv",
                               max_episode_steps=GYM_MAX_EPISODE_STEPS, kwargs=dict(kwargs))


MAKE_KWARGS: Mapping[str, str] = {
    "household": "a household name, the path of your own household .toml, or a Household value "
                 "(default: the id's house)",
    "tasks": "goal task instance ids (default: boiled eggs for breakfast and a glass of juice)",
    "scenario": "a scenario id from the household file's [[scenarios]] (instead of tasks)",
    "setting": "speed setting: 'HFAS' (human fast, agent slow; default) or 'AFHS'",
    "human": "human model for the Gymnasium robot env and the runner: a registered name or an object",
    "sim": "'symbolic' (default) or 'mujoco' (the embodiment: Fetch robot and CMU human, mink IK)",
    "mode": "sim='mujoco': 'kinematic' (default, poses along the motions) or 'hybrid' (items simulated)",
    "failure_source": "'episode' (default: injected failures, physics must agree) or 'physics' (physics decides)",
    "camera": "sim='mujoco' rgb_array camera: 'overview' (default, top-down) or 'follow' (behind the robot)",
    "avoidance": "True: the robot keeps its distance (its own standing slots, waits, detours; both sims); "
                 "'watch': separations measured only; default False",
    "clearance": f"avoidance clearance [m] between the actors' centres (default {DEFAULT_CLEARANCE:g})",
    "render_mode": "None, 'rgb_array', 'ansi' or 'human' (prints the ansi text)",
    "max_time": "truncation time [s] (default 3600)",
    "max_cycles": "truncation after this many cycles (default None)",
    "pickup_failures": "the human's first K pick-up attempts fail (default 0)",
    "pickup_failure_prob": "each human pick-up attempt fails with this probability (default 0)",
    "pickup_failure_at": "these human pick-up attempts fail, 1 = the first (default none)",
    "interrupts": "[(time_s, utterance, [task ids]), ...] preference changes",
    "illegal_action": "'raise' (default) or 'wait'",
    "time_cost": "reward per second elapsed, subtracted (default 0.001)",
    "starts": "{actor: place} start places (default: the household file's)",
    "wait_s": "clock tick [s] when both actors wait and nothing runs (default 1)",
}


def household_for(env_id: str) -> str:
    if env_id not in ENV_IDS:
        raise ValueError(f"unknown env id '{env_id}'.{did_you_mean(env_id, ENV_IDS)}")
    return ENV_IDS[env_id]


def env_id_for(household: str) -> str:
    """The env id of a household name (``"household-1"`` -> ``"household-v0"``)."""
    for env_id, name in ENV_IDS.items():
        if name == household:
            return env_id
    raise ValueError(f"no env id for household '{household}'.{did_you_mean(household, ENV_IDS.values())}")


def default_tasks(household: Household, wanted: tuple[str, ...]) -> tuple[str, ...]:
    """``wanted`` where the household offers them, otherwise the same family's default instance."""
    from dataplan_env.tasks.catalogue import default_instance, instances

    offered = {i.instance for i in instances(household)}
    return tuple(t if t in offered else default_instance(household, t.split("/", 1)[0]).instance for t in wanted)


def make_raw(env_id: str = "household-v0", **kwargs: Any) -> HouseholdAEC:
    """The unwrapped AEC env (see :func:`make` for the keywords)."""
    from dataplan_env.costs import check_setting
    from dataplan_env.env.aec import HouseholdAEC
    from dataplan_env.env.compiled import compiled_for
    from dataplan_env.env.config import EnvConfig
    from dataplan_env.household import resolve_household
    from dataplan_env.humans.base import make_human
    from dataplan_env.sim import make_executor

    unknown = sorted(set(kwargs) - set(MAKE_KWARGS))
    if unknown:
        hint = did_you_mean(unknown[0], MAKE_KWARGS)
        raise TypeError(f"make('{env_id}') got unknown keyword argument(s) {', '.join(unknown)}.{hint}")
    custom = kwargs.pop("household", None)
    # the household is resolved once, here; every later layer receives this value, never a name
    base = resolve_household(custom if custom is not None else household_for(env_id))
    human = make_human(kwargs.pop("human", "plan-following"))
    render_mode = kwargs.pop("render_mode", None)
    check_setting(kwargs.get("setting", DEFAULT_SETTING))
    situated = _apply_scenario(base, kwargs)
    config = EnvConfig(household=base.name, **kwargs)
    # two bodies need room: the robot's own slots, in both sims (the MuJoCo arm reaches an item off its slot
    # with a reach shift, sim/mujoco/arm_plan.py)
    if config.avoidance is True and not situated.spacing:
        from dataplan_env.household.standing import spaced

        situated = spaced(situated, config.clearance)
    compiled = compiled_for(situated, config.setting)
    return HouseholdAEC(compiled, config, human=human, render_mode=render_mode, env_id=env_id,
                        executor=make_executor(compiled, config), base_household=base)


def _apply_scenario(base: Household, kwargs: dict[str, Any]) -> Household:
    """Fill ``kwargs``' tasks and interrupts from ``scenario=`` (or the default tasks); the household
    the episode runs in (the scenario's situation applied)."""
    from dataplan_env.env.config import DEFAULT_TASKS
    from dataplan_env.env.scenario import scenario_setup
    from dataplan_env.situation import situated_household

    household = base
    scenario = kwargs.get("scenario")
    if scenario is not None:
        if "tasks" in kwargs:
            raise ValueError("give tasks=... or scenario=..., not both (a scenario sets the tasks)")
        setup = scenario_setup(base, scenario)
        kwargs["tasks"] = setup.tasks
        extra = kwargs.get("interrupts", ())
        # a value that is not a list is left for EnvConfig to reject with its own message
        kwargs["interrupts"] = tuple(setup.interrupts) + tuple(extra) if isinstance(extra, list | tuple) else extra
        if setup.situation:
            household = situated_household(base, dict(setup.situation))
    if "tasks" not in kwargs:
        kwargs["tasks"] = default_tasks(base, DEFAULT_TASKS)
    if isinstance(kwargs["tasks"], str):
        kwargs["tasks"] = (kwargs["tasks"],)
    return household


def make(env_id: str = "household-v0", **kwargs: Any) -> Any:
    """``dataplan_env.make("household-v0", **kwargs)``: the PettingZoo AEC env, order-enforced.

    Keywords (all optional; unknown ones raise ``TypeError`` listing these): household, tasks, scenario, setting,
    human, sim, render_mode, max_time, max_cycles, pickup_failures, pickup_failure_prob, pickup_failure_at,
    interrupts,
    illegal_action, time_cost, starts, wait_s.  See :data:`MAKE_KWARGS`.
    """
    from dataplan_env.env.aec import OrderEnforcing

    return OrderEnforcing(make_raw(env_id, **kwargs))
