"""``household-v0``: the PettingZoo AEC adapter around the event-clock :class:`~dataplan_env.env.episode.Episode`.

Agents ``"robot"`` and ``"human"`` are both external: any policy can drive either.  Every cycle both
are stepped, robot then human; the engine advances after the human's step, so the state (and every
observation) changes only at the end of a cycle and :func:`pettingzoo.utils.conversions.aec_to_parallel`
is exact.

Version history
---------------
* v0: symbolic fidelity, cycle-based event clock, shared reward (+1 per goal task completed,
  ``-time_cost`` per second), pick-up failures and preference interrupts on the human side.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv
from pettingzoo.utils.env_logger import EnvLogger
from pettingzoo.utils.wrappers import OrderEnforcingWrapper
from pettingzoo.utils.wrappers.order_enforcing import AECOrderEnforcingIterable, AECOrderEnforcingIterator

from dataplan_env.env.compiled import AGENTS, Compiled
from dataplan_env.env.config import EnvConfig
from dataplan_env.env.episode import OTHER, Episode
from dataplan_env.env.events import Illegal
from dataplan_env.env.view import EnvView, action_index, action_name
from dataplan_env.errors import BadInputError
from dataplan_env.household import Household
from dataplan_env.plan_channel import SharedPlan
from dataplan_env.policy import Policy
from dataplan_env.sim.base import Executor, Renders


class IllegalActionError(BadInputError, ValueError):
    """An agent chose an action its mask forbids (pass ``illegal_action="wait"`` to turn these into waits)."""


class HouseholdAEC(AECEnv):
    """The raw AEC env; :func:`dataplan_env.make` wraps it in PettingZoo's ``OrderEnforcingWrapper``."""

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array", "ansi", "human"], "name": "household_v0",
                "is_parallelizable": True, "render_fps": 4}

    def __init__(self, compiled: Compiled, config: EnvConfig, *, human: Policy | None = None,
                 render_mode: str | None = None, env_id: str = "household-v0", executor: Executor | None = None,
                 base_household: Household | None = None):
        super().__init__()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"unknown render_mode '{render_mode}'; valid: None, "
                             f"{', '.join(self.metadata['render_modes'])}")
        self.env_id = env_id
        self.config = config
        self.episode = Episode(compiled, config, executor, base_household)
        self.render_mode = render_mode
        self.human_model = human  # used by the Gymnasium robot env and the runner, never by step()
        self.possible_agents = list(AGENTS)
        self.agents = list(AGENTS)
        n = self.episode.observer.obs_size
        self._obs_spaces = {a: spaces.Dict({
            "observation": spaces.Box(0.0, 1.0, (n,), dtype=np.float32),
            "action_mask": spaces.Box(0, 1, (1 + compiled.count[a],), dtype=np.int8)}) for a in AGENTS}
        self._act_spaces = {a: spaces.Discrete(1 + compiled.count[a]) for a in AGENTS}
        self._n_actions = {a: 1 + compiled.count[a] for a in AGENTS}  # Python ints (Discrete.n is numpy's)
        self.state_space = spaces.Box(0.0, 1.0, (len(self._state_index()),), dtype=np.float32)
        self._seeder = np.random.default_rng()
        self._pending: dict[str, int] = {}
        self._extra_events: list[Illegal] = []
        self._renderer: Any = None

    # ------------------------------------------------------------------------------ spaces
    def observation_space(self, agent: str) -> spaces.Dict:
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._act_spaces[agent]

    # ------------------------------------------------------------------------------ AEC API
    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None) -> None:
        if seed is not None:
            self._seeder = np.random.default_rng(seed)
            episode_seed = int(seed)
        else:
            episode_seed = int(self._seeder.integers(2**63 - 1))
        self.np_random_seed = episode_seed
        self.episode.reset(episode_seed)
        self.agents = list(AGENTS)
        self.rewards = dict.fromkeys(AGENTS, 0.0)
        self._cumulative_rewards = dict.fromkeys(AGENTS, 0.0)
        self.terminations = dict.fromkeys(AGENTS, False)
        self.truncations = dict.fromkeys(AGENTS, False)
        self.infos = {a: self.episode.info(a) for a in AGENTS}
        self.agent_selection = "robot"
        self._skip_agent_selection = None
        self._pending = {}
        self._extra_events = []

    def observe(self, agent: str) -> dict[str, np.ndarray]:
        return self.episode.observer.observation(agent)  # Episode.observation without its extra call

    def last(self, observe: bool = True) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """AECEnv.last without its call through :meth:`observe` (read once per agent-step)."""
        agent = self.agent_selection
        return (self.episode.observer.observation(agent) if observe else None, self._cumulative_rewards[agent],
                self.terminations[agent], self.truncations[agent], self.infos[agent])

    def step(self, action: Any) -> None:
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        # the common case (a legal Python int) without _legal's call; anything else gets its checks
        legal = type(action) is int and 0 <= action < self._n_actions[agent] and self.episode.mask(agent).item(action)
        self._pending[agent] = action if legal else self._legal(agent, action)
        rewards, cumulative = self.rewards, self._cumulative_rewards
        cumulative[agent] = 0.0
        # AECEnv's _clear_rewards / _accumulate_rewards, written out for the two agents (per agent-step)
        if agent == "human":
            reward, terminated, truncated = self.episode.advance(self._pending, tuple(self._extra_events))
            self._extra_events = []
            infos = self.episode.observer.infos
            for a in AGENTS:
                rewards[a] = reward
                cumulative[a] += reward
                self.terminations[a] = terminated
                self.truncations[a] = truncated
                self.infos[a] = infos[a]
            self._pending = {}
            self.agent_selection = "robot"
        else:
            for a in AGENTS:
                rewards[a] = 0  # as _clear_rewards sets it (adding it to the cumulative rewards changes nothing)
            self.agent_selection = "human"

    def _legal(self, agent: str, action: Any) -> int:
        if action is None:
            raise IllegalActionError(f"{agent} is not done; give an action index (0 = wait), not None")
        try:
            k = int(action)
        except (TypeError, ValueError):
            raise IllegalActionError(f"{agent}: an action is an integer index, got {action!r}") from None
        if k != action or not 0 <= k < self._n_actions[agent]:
            raise IllegalActionError(f"{agent}: action {action!r} is not in Discrete({self._n_actions[agent]}) "
                                     "(0 = wait)")
        if self.episode.mask(agent).item(k):
            return k
        if self.config.illegal_action == "wait":
            self._extra_events.append(Illegal(self.episode.t, agent, action_name(self.episode, agent, k)))
            return 0
        raise IllegalActionError(self.why_illegal(agent, k) + "; pass illegal_action='wait' to make() to treat "
                                 "illegal actions as wait")

    def why_illegal(self, agent: str, k: int) -> str:
        """A sentence saying why action ``k`` is masked out for ``agent`` now."""
        e, c = self.episode, self.episode.compiled
        name = action_name(e, agent, k)
        r = e.running[agent]
        if r is not None:
            return (f"{agent} is busy with '{e.current_action(agent)}' until t={r.end:g} s and may only wait "
                    f"(action 0), not '{name}'")
        a = c.actions[c.internal(agent, k)]
        facts = c.grounding.facts
        missing = [facts[f] for f in a.pre_pos if not e.truth[f]]
        present = [facts[f] for f in a.pre_neg if e.truth[f]]
        locked = sorted(set(e.locked_objects(OTHER[agent])) & {c.objects[o] for o in c.locks[c.internal(agent, k)]})
        parts = [f"missing {', '.join(missing)}" if missing else "",
                 f"must be false: {', '.join(present)}" if present else "",
                 f"locked by {OTHER[agent]}: {', '.join(locked)}" if locked else ""]
        return f"{agent} cannot start '{name}' at t={e.t:g} s: " + "; ".join(p for p in parts if p)

    def state(self) -> np.ndarray:
        """Global state: facts, time, and both actors' busy flag, remaining fraction and schema one-hot."""
        e = self.episode.observer
        robot, human = e._obs["robot"], e._obs["human"]
        return np.concatenate([robot[: e.i_remaining + 1], human[e.i_busy: e.i_remaining + 1],
                               human[e.i_other: e.i_other_remaining], robot[e.i_other: e.i_other_remaining],
                               robot[e.i_utterance:]]).astype(np.float32)

    def _state_index(self) -> range:
        e = self.episode.observer
        n_schemas = e.i_other_remaining - e.i_other
        return range(e.i_remaining + 1 + 2 + 2 * n_schemas + (e.obs_size - e.i_utterance))

    def render(self) -> np.ndarray | str | None:
        if self.render_mode is None:
            return None
        from dataplan_env import render

        if self.render_mode == "rgb_array":
            executor = self.episode.executor
            if isinstance(executor, Renders):  # sim="mujoco": offscreen MuJoCo frames
                return executor.render()
            if self._renderer is None:
                self._renderer = render.TopDownRenderer(self.episode.household)
            return self._renderer.draw(self.episode)
        text = render.timeline_text(self.episode)
        if self.render_mode == "human":
            print(text)
            return None
        return text

    def close(self) -> None:
        self._renderer = None
        self.episode.executor.close()

    # ------------------------------------------------------------------------------ extras
    def action_index(self, agent: str, name: str) -> int:
        """Action index of a ground action name for ``agent`` (``"wait"`` is 0)."""
        return action_index(self.episode, agent, name)

    def action_name(self, agent: str, index: int) -> str:
        return action_name(self.episode, agent, index)

    def view(self, agent: str) -> EnvView:
        """The handle a policy gets at reset: static description, action vocabulary, shared plan."""
        return EnvView(self.episode, agent)

    def publish_plan(self, plan: SharedPlan) -> None:
        """Publish the robot's joint plan (:class:`~dataplan_env.plan_channel.SharedPlan`) to the human."""
        self.episode.publish_plan(plan)

    def observation_layout(self) -> dict[str, Any]:
        """Where each feature sits in ``observation["observation"]`` (slices into the float32 vector)."""
        e, c = self.episode.observer, self.episode.compiled
        return {
            "facts": slice(0, c.n_facts), "fact_names": c.grounding.facts,
            "time": e.i_time, "time_scale_s": self.config.max_time,
            "busy": e.i_busy, "remaining": e.i_remaining,
            "other_action_schema": slice(e.i_other, e.i_other_remaining), "schema_names": c.schemas,
            "other_remaining": e.i_other_remaining,
            "utterance": slice(e.i_utterance, e.obs_size),
            "utterances": tuple(i.utterance for i in self.config.interrupts),
            "size": e.obs_size,
            "notes": ("facts are 0/1 per fluent of the grounding; time is t / max_time; busy is this agent's "
                      "flag; remaining is the fraction of its current action still to run; the other actor's "
                      "current action is a one-hot over the domain's schemas (all zero when idle) and its "
                      "remaining fraction; utterance has one slot per configured interrupt, 1 for the most "
                      "recent one heard"),
        }

    def __str__(self) -> str:
        return self.env_id


class OrderEnforcing(OrderEnforcingWrapper):
    """PettingZoo's ``OrderEnforcingWrapper`` with ``last()`` delegated to the env in one call.

    The inherited ``last()`` reads six attributes through the wrapper's ``__getattr__``; this is the
    same check (reset first) and the same result, about 10 % faster per agent-step; ``agents`` and
    ``agent_selection`` are read directly, ``step()`` skips one delegating call and ``agent_iter()``'s
    iterator makes its checks in one call, for the same reason.
    """

    def agent_iter(self, max_iter: int = 2**63) -> AECOrderEnforcingIterable[str, Any, Any]:
        if not self._has_reset:
            EnvLogger.error_agent_iter_before_reset()
        return _Iterable(self, max_iter)

    def last(self, observe: bool = True) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        if not self._has_reset:
            EnvLogger.error_observe_before_reset()
        return self.env.last(observe)

    def step(self, action: Any) -> None:  # OrderEnforcingWrapper.step without BaseWrapper.step's extra call
        if not self._has_reset:
            EnvLogger.error_step_before_reset()
        elif not self.env.agents:
            self._has_updated = True
            EnvLogger.warn_step_after_terminated_truncated()
        else:
            self._has_updated = True
            self.env.step(action)

    # read twice per agent-step (by step() and the agent iterator): skip the wrapper's __getattr__ chain,
    # with its check (an AttributeError here falls back to that __getattr__, which raises its own)
    @property
    def agents(self) -> list[str]:
        if not self._has_reset:
            raise AttributeError("agents cannot be accessed before reset")
        return self.env.agents  # type: ignore[no-any-return]

    @property
    def agent_selection(self) -> str:
        if not self._has_reset:
            raise AttributeError("agent_selection cannot be accessed before reset")
        return self.env.agent_selection  # type: ignore[no-any-return]


class _Iterable(AECOrderEnforcingIterable[str, Any, Any]):
    def __iter__(self) -> AECOrderEnforcingIterator[str, Any, Any]:
        return _Iterator(self.env, self.max_iter)


class _Iterator(AECOrderEnforcingIterator[str, Any, Any]):
    """PettingZoo's order-enforcing iterator, its two ``__next__`` layers (AECIterator's, then the
    update check) in one: the same checks in the same order."""

    def __next__(self) -> str:
        env = self.env
        if not env.agents or self.iters_til_term <= 0:
            raise StopIteration
        self.iters_til_term -= 1
        agent = env.agent_selection
        assert env._has_updated, "need to call step() or reset() in a loop over `agent_iter`"  # type: ignore[attr-defined]
        env._has_updated = False  # type: ignore[attr-defined]
        return agent  # type: ignore[no-any-return]
