"""What a policy may know about the env besides its observation and info: the static description,
the action vocabulary, durations and the shared-plan channel.  Never the human's true tasks."""

from __future__ import annotations

from dataplan_env.constants import ACTORS, HUMAN
from dataplan_env.env.episode import Episode
from dataplan_env.household import Household
from dataplan_env.plan_channel import SharedPlan


class EnvView:
    """A read-only handle for one agent's policy (``env.unwrapped.view(agent)``)."""

    def __init__(self, episode: Episode, agent: str):
        if agent not in episode.compiled.offset:
            raise KeyError(f"unknown agent '{agent}'; agents: robot, human")
        self._episode = episode
        self.agent = agent

    @property
    def household(self) -> Household:
        """The household the episode runs in (with a scenario's situation applied)."""
        return self._episode.household

    @property
    def base_household(self) -> Household:
        """The household the env was made from (before a scenario's situation was applied)."""
        return self._episode.base_household

    @property
    def household_name(self) -> str:
        return self._episode.household.name

    @property
    def setting(self) -> str:
        return self._episode.config.setting

    @property
    def max_time(self) -> float:
        """[s]"""
        return self._episode.config.max_time

    @property
    def n_actions(self) -> int:
        """Size of this agent's Discrete action space (wait included)."""
        return 1 + self._episode.compiled.count[self.agent]

    def action_index(self, name: str) -> int:
        """The action index of a ground action name (``"pick robot egg fridge h2 h1"``); ``"wait"`` is 0."""
        return action_index(self._episode, self.agent, name)

    def action_name(self, index: int) -> str:
        return action_name(self._episode, self.agent, index)

    def duration(self, index: int) -> float:
        """[s] of an action index (0 for wait)."""
        if index == 0:
            return 0.0
        c = self._episode.compiled
        return float(c.duration[c.internal(self.agent, index)])

    def fluents(self) -> tuple[str, ...]:
        """The true facts now (the same list as ``info["facts"]``)."""
        return self._episode.fluents()

    def tasks_holding(self) -> tuple[str, ...]:
        """The human's true tasks whose goal holds now (for the human's policy only: the robot never sees
        the true tasks).  ``info["completed_tasks"]`` keeps a task once done; this drops one undone since."""
        if self.agent != HUMAN:
            raise PermissionError("the human's true tasks are not the robot's to see; use info['completed_tasks']")
        e = self._episode
        return tuple(task for task, options in e._goal if any(bool(e.truth[ids].all()) for ids in options))

    @property
    def shared_plan(self) -> SharedPlan | None:
        return self._episode.shared_plan

    def publish_plan(self, plan: SharedPlan) -> None:
        self._episode.publish_plan(plan)


def action_index(episode: Episode, agent: str, name: str) -> int:
    key = name.strip().strip("()").lower()
    if key == "wait":
        return 0
    names = episode.compiled.names[agent]
    if key not in names:
        actor = key.split(" ")[1] if " " in key else "?"
        hint = f" (it is a {actor} action)" if actor in ACTORS and actor != agent else ""
        raise KeyError(f"'{name}' is not an action of {agent}{hint}; actions are 'wait' and ground actions "
                       f"such as '{next(iter(names))}'")
    return names[key]


def action_name(episode: Episode, agent: str, index: int) -> str:
    n = episode.compiled.count[agent]
    if not 0 <= int(index) <= n:
        raise IndexError(f"{agent} action index {index} out of range 0..{n} (0 = wait)")
    return "wait" if index == 0 else episode.compiled.actions[episode.compiled.internal(agent, int(index))].name
