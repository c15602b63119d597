"""Track profile: grade (piecewise constant) and curvature (transition - arc - transition) against position."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Curve:
    start_m: float
    radius_m: float            # signed: the sign is the direction; resistance uses |1/R|
    transition_m: float
    arc_m: float


@dataclass(frozen=True)
class Track:
    grade_start_m: np.ndarray = field(default_factory=lambda: np.array([0.0]))
    grade_percent: np.ndarray = field(default_factory=lambda: np.array([0.0]))   # rise positive
    curves: tuple[Curve, ...] = ()

    def grade_at(self, position_m: np.ndarray) -> np.ndarray:
        """Grade in percent at each position; level before the first point, last value beyond the end."""
        idx = np.searchsorted(self.grade_start_m, position_m, side="right") - 1
        g = self.grade_percent[np.clip(idx, 0, None)]
        return np.where(idx < 0, 0.0, g)

    def curve_table(self) -> np.ndarray:
        """Rows [start, transition, arc, radius] for the compiled dynamics."""
        rows = [(c.start_m, c.transition_m, c.arc_m, c.radius_m) for c in self.curves]
        return np.array(rows, dtype=np.float64).reshape(len(rows), 4)
