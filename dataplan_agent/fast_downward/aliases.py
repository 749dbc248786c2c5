"""The search options that Fast Downward's driver aliases expand to, as command-line strings.

Re-exported by :mod:`dataplan_agent.fast_downward.driver`.
"""

from __future__ import annotations

__all__ = ["ALIASES", "LAMA_FIRST_OPTIONS", "LAMA_OPTIONS", "POLICY_BUDGET_S"]

POLICY_BUDGET_S = 0.2
"""CPU seconds a robot policy's anytime search may spend improving a plan (its own budget, per call).

CPU rather than wall seconds, so a loaded machine changes the plans less; planning takes no episode
time.  An anytime search stopped by a clock still depends on the machine: ``alias="lama-first"`` (one
greedy search) makes episodes bit-for-bit reproducible.  Here (a module without imports) so that the
command line can name it in its help without importing the policies."""

# --- Search options -------------------------------------------------------------------------------
# Copied from Fast Downward 26.6's driver/aliases.py (the up-fast-downward 1.0.0 wheel) with spaces and
# newlines removed, exactly as the driver's set_options_for_alias() passes them to the search binary.
# They are command-line arguments for a separate process, not imported code.

LAMA_FIRST_OPTIONS: tuple[str, ...] = (
    "--search",
    ("let(hlm,eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),pref=false),"
    "cost_type=one),let(hff,eval_modify_costs(ff(),cost_type=one),"
    "lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,reopen_closed=false)))"),
)
"""``--alias lama-first``: greedy search with FF + landmark-sum, unit costs; stops at the first plan."""

LAMA_OPTIONS: tuple[str, ...] = (
    "--search",
    "--if-unit-cost",
    ("let(hlm,landmark_sum(lm_reasonable_orders_hps(lm_rhw()),pref=false),let(hff,ff(),"
    "iterated([lazy_greedy([hff,hlm],preferred=[hff,hlm]),"
    "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=5),"
    "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=3),"
    "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=2),"
    "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=1)],repeat_last=true)))"),
    "--if-non-unit-cost",
    ("let(hlm1,eval_modify_costs(landmark_sum(lm_reasonable_orders_hps(lm_rhw()),pref=false),cost_type=one),"
    "let(hff1,eval_modify_costs(ff(),cost_type=one),"
    "let(hlm2,eval_modify_costs(landmark_sum(lm_reasonable_orders_hps(lm_rhw()),pref=false),"
    "cost_type=plusone),"
    "let(hff2,eval_modify_costs(ff(),cost_type=plusone),"
    "iterated([lazy_greedy([hff1,hlm1],preferred=[hff1,hlm1],cost_type=one,reopen_closed=false),"
    "lazy_greedy([hff2,hlm2],preferred=[hff2,hlm2],reopen_closed=false),"
    "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=5),"
    "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=3),"
    "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=2),"
    "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=1)],repeat_last=true)))))"),
    "--always",
)
"""``--alias lama``: anytime LAMA-2011 without preferred landmarks; writes ``sas_plan.1``, ``.2``, ...
each cheaper than the last, and runs until it proves the last one optimal or the time limit hits."""

ALIASES: dict[str, tuple[str, ...]] = {"lama-first": LAMA_FIRST_OPTIONS, "lama": LAMA_OPTIONS}
