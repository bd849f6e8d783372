"""Where a click in the water puts a control point (paper 5.1): on the placement plane.

The plane is horizontal (constant y) in the perspective and top views and vertical (constant
z) in the front view, so a click always means one point: where the click's ray meets it. A
point outside the swimmable box is refused with a message, never moved to fit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.tank import Tank

GRID_SPACING_M = 0.05


@dataclass(frozen=True)
class PlacementPlane:
    """The plane ``world[axis] = value``: axis 1 (y, horizontal) or 2 (z, vertical)."""

    axis: int
    value: float

    @classmethod
    def for_view(cls, mode: str, plane_y: float, plane_z: float) -> PlacementPlane:
        return cls(2, plane_z) if mode == "front" else cls(1, plane_y)

    def intersect(self, origin: np.ndarray, direction: np.ndarray) -> np.ndarray | None:
        """(3,) where the ray (origin (3,), unit direction (3,), m) meets the plane ahead of
        its origin; None when it runs parallel to it or meets it behind."""
        along = float(direction[self.axis])
        if abs(along) < 1e-9:
            return None
        t = (self.value - float(origin[self.axis])) / along
        if t < 0:
            return None
        return np.asarray(origin, dtype=np.float64) + t * np.asarray(direction, dtype=np.float64)

    def grid(self, tank: Tank, spacing: float = GRID_SPACING_M) -> np.ndarray:
        """(L, 2, 3) line segments of a grid on the plane, clipped to the tank."""
        lower, upper = tank.lower, tank.upper
        spans = [a for a in range(3) if a != self.axis]  # the two axes the plane spans
        lines = []
        for along, across in (spans, spans[::-1]):
            start = np.ceil(lower[across] / spacing) * spacing
            for value in np.arange(start, upper[across] + 1e-9, spacing):
                a, b = np.zeros(3), np.zeros(3)
                a[self.axis] = b[self.axis] = self.value
                a[across] = b[across] = value
                a[along], b[along] = lower[along], upper[along]
                lines.append((a, b))
        return np.asarray(lines, dtype=np.float64).reshape(-1, 2, 3)


def refusal(
    point: np.ndarray, lower: np.ndarray, upper: np.ndarray, scenery: bool = False
) -> str | None:
    """Why ``point`` (3,) m cannot be a control point for a fish whose G must stay in
    [lower, upper] (3,) m (cleared of the ``scenery`` when true), or None when it can."""
    names = "xyz"
    for axis in range(3):
        v = point[axis]
        if v < lower[axis] or v > upper[axis]:
            side = "below" if v < lower[axis] else "above"
            limit = lower[axis] if v < lower[axis] else upper[axis]
            return (f"point refused: {names[axis]} = {v:+.3f} m is {side} the swimmable space "
                    f"({names[axis]} {lower[axis]:+.3f} to {upper[axis]:+.3f} m; the fish keeps "
                    f"its distance from the glass{' and the scenery' if scenery else ''}), "
                    f"limit {limit:+.3f} m")
    return None
