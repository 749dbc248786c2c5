"""Robot policies (each implements :class:`dataplan_env.policy.Policy`).

- :class:`~dataplan_agent.policies.open_loop.OpenLoopRobot`: plans jointly once for given tasks and
  executes its part (no monitoring);
- :class:`~dataplan_agent.policies.dataplan.DaTAPlanRobot`: anticipates the human's tasks, plans jointly,
  monitors the human, replans and re-anticipates (``adapt=False``: no monitoring);
- :class:`~dataplan_agent.policies.late_replanning.LateReplanningRobot`: the paper's non-adaptive
  baseline of H4, replanning only once its plan is stuck or over.
"""

from dataplan_agent.policies.dataplan import DaTAPlanRobot
from dataplan_agent.policies.late_replanning import LateReplanningRobot
from dataplan_agent.policies.open_loop import OpenLoopRobot

__all__ = ["DaTAPlanRobot", "LateReplanningRobot", "OpenLoopRobot"]
