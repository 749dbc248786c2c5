"""Error-message help for names: every unknown name is answered with the valid ones."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def did_you_mean(name: str, valid: Iterable[str], label: str = "Valid choices") -> str:
    """`` Did you mean 'x'? Valid choices: a, b, c.`` (leading space; append it to a message)."""
    options = sorted(valid)
    close = difflib.get_close_matches(name, options, n=1)
    hint = f" Did you mean '{close[0]}'?" if close else ""
    return f"{hint} {label}: {', '.join(options)}."
