"""The household env: the symbolic episode on an event clock (``episode``), what agents observe
(``observer``), the static tables (``compiled``), the AEC adapter (``aec``), ids and ``make``
(``registry``) and the episode runner (``runner``).  The executor that acts actions out lives in
:mod:`dataplan_env.sim`.  Importing this package is cheap."""

from dataplan_env.env.registry import ENV_IDS, MAKE_KWARGS, env_id_for, make, make_raw

__all__ = ["ENV_IDS", "MAKE_KWARGS", "env_id_for", "make", "make_raw"]
