"""DaTAPlan: the robot policy (anticipate -> plan jointly -> act, monitor, adapt), planners, CLI."""

import logging

# Library code logs; applications decide where it goes (no last-resort handler printing twice).
logging.getLogger(__name__).addHandler(logging.NullHandler())
