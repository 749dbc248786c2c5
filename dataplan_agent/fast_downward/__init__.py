"""The Fast Downward driver: Fast Downward (GPL) run only as a separate process, never imported.

What is where:

- :mod:`~dataplan_agent.fast_downward.driver`: :class:`FastDownward`, the search binary on SAS text or the
  official driver on PDDL, with time limits and a result cache;
- :mod:`~dataplan_agent.fast_downward.result`: :class:`PlanResult` and the :class:`PlanStatus` enum;
- :mod:`~dataplan_agent.fast_downward.sas`, :mod:`~dataplan_agent.fast_downward.encoding`,
  :mod:`~dataplan_agent.fast_downward.operator_encoding`: SAS text, binary and multi-valued (mutex groups);
- :mod:`~dataplan_agent.fast_downward.invariants`: the mutex groups from the translator (cached on disk);
- :mod:`~dataplan_agent.fast_downward.aliases`, :mod:`~dataplan_agent.fast_downward.anytime`: the search
  options of ``lama`` / ``lama-first`` and the anytime budget;
- :mod:`~dataplan_agent.fast_downward.process`, :mod:`~dataplan_agent.fast_downward.outcomes`,
  :mod:`~dataplan_agent.fast_downward.install`: running the process, reading its outcome, finding the install.
"""
