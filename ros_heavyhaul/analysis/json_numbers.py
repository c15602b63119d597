"""Numbers as the run report's JSON holds them."""

from __future__ import annotations

import math
from typing import Any


def json_number(x: Any) -> Any:
    """A finite float, or None (JSON null) for None, NaN and infinities (typed Any: the report's sections mix
    numbers, flags and lists in one mapping)."""
    if x is None:
        return None
    x = float(x)
    return None if math.isnan(x) or math.isinf(x) else x
