"""Plain JSON data from run-time values, for the run log, the viewer and ``--json`` output.

JSON has no NaN or infinity and no arrays: a non-finite number becomes
``null`` (no reading), numpy values become numbers and lists, long sequences
are cut, and anything else is shown as text, so nothing a skill or a plugin
puts on the blackboard or in a guard result can break a log or the browser.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["jsonable"]

_MAX_ITEMS = 2000


def jsonable(value: Any) -> Any:
    """``value`` as plain JSON data (arrays as lists, long sequences cut, unknown objects as text)."""
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, np.generic):
        return jsonable(value.item())
    if isinstance(value, np.ndarray):
        return jsonable(value.ravel()[:_MAX_ITEMS].tolist() if value.size > _MAX_ITEMS else value.tolist())
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in list(value.items())[:_MAX_ITEMS]}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value[:_MAX_ITEMS]]
    if hasattr(value, "model_dump"):
        return jsonable(value.model_dump())
    return str(value)
