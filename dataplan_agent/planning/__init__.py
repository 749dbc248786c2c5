"""Joint planning for both actors: tasks -> goal -> Fast Downward -> validated candidates -> schedule.

What is where:

- :mod:`~dataplan_agent.planning.joint`: :func:`plan_joint`, the one entry point (also
  :func:`plan_single_actor` for the scripted humans, task resolution, ``--save``);
- :mod:`~dataplan_agent.planning.joint_plan`: :class:`JointPlan`, the result;
- :mod:`~dataplan_agent.planning.candidates`: the other candidate plans (chained one-task plans, task
  assignments and handoffs for the makespan) and the sub-solver of the chained ones;
- :mod:`~dataplan_agent.planning.assignments`: task assignments (H3's baseline), handoffs, interleaving;
- :mod:`~dataplan_agent.planning.subplans`: the cost-aware one-actor sub-searches, cached, two at a time;
- :mod:`~dataplan_agent.planning.search`: one search of a ground task (SAS encoding, Fast Downward, replay);
- :mod:`~dataplan_agent.planning.schedule`: a sequential plan lifted to a partial order and scheduled;
- :mod:`~dataplan_agent.planning.durations`: the costed operators and the durations table they come
  from (:mod:`dataplan_env.symbolic.durations`, shared with the env);
- :mod:`~dataplan_agent.planning.state`: the one planning-state file a fresh process reads;
- :mod:`~dataplan_agent.planning.problem`: the PDDL problem text (``--save``, the translator).

The Fast Downward driver itself (a separate process) is :mod:`dataplan_agent.fast_downward`.
"""

from dataplan_agent.planning.durations import durations_table
from dataplan_agent.planning.joint import (
    ACTOR_SETS,
    ALIASES,
    DEFAULT_BUDGET_S,
    OBJECTIVES,
    default_planner,
    grounding,
    plan_joint,
    plan_single_actor,
    resolve_tasks,
    save_plan,
)
from dataplan_agent.planning.joint_plan import JointPlan

__all__ = ["ACTOR_SETS", "ALIASES", "DEFAULT_BUDGET_S", "OBJECTIVES", "JointPlan", "default_planner", "durations_table",
           "grounding", "plan_joint", "plan_single_actor", "resolve_tasks", "save_plan"]
