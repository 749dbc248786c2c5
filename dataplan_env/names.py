"""Error-message help for names: every unknown name is answered with the valid ones."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def did_you_mean(name: object, valid: Iterable[object], label: str = "Valid choices") -> str:
    """`` Did you mean 'x'? Valid choices: a, b, c.`` (leading space; append it to a message).

    Any value is accepted for ``name`` (a wrong type is compared by its text), so building the message
    for a bad input never raises.
    """
    options = sorted(str(v) for v in valid)
    close = difflib.get_close_matches(str(name), options, n=1)
    hint = f" Did you mean '{close[0]}'?" if close else ""
    return f"{hint} {label}: {', '.join(options)}."
