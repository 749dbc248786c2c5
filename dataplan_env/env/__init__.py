"""The household env: the event-clock engine (``core``), its AEC adapter (``aec``), ids and ``make``
(``registry``) and the episode runner (``runner``).  Importing this package is cheap."""

from dataplan_env.env.registry import ENV_IDS, MAKE_KWARGS, env_id_for, make, make_raw

__all__ = ["ENV_IDS", "MAKE_KWARGS", "env_id_for", "make", "make_raw"]
