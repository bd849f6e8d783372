"""The fish's size and cross-section profiles (paper 3.2.3): what the extractor calibrates.

Body stations ``s`` run along the body in fractions of the body length ``L``: ``s = 0`` is the
snout, ``s = 1`` is skeleton joint 7, the caudal peduncle (the base of the tail fin). ``L`` is
measured from the snout to joint 7; the caudal fin extends beyond joint 7 (by about a quarter
of ``L``) and is not part of ``L``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Carp proportions (fractions of L): body height and width at the widest station.
CARP_HEIGHT = 0.28
CARP_WIDTH = 0.14
# The range of FishShape's snout powers: from blunter than an ellipse to a spear.
SNOUT_POWERS = (0.25, 1.5)


@dataclass(frozen=True)
class FishShape:
    """Size and profile of one fish body.

    Attributes
    ----------
    length : body length L in metres, snout to joint 7 (the caudal fin is extra).
    max_width : full width (left to right) at the widest station, metres; default 0.14 L.
    max_height : full height (belly to back) at the tallest station, metres; default 0.28 L.
    widest_at, tallest_at : stations (fractions of L) of the widest and tallest cross-sections.
    peduncle_width, peduncle_height : width and height at joint 7 as fractions of the maxima.
    snout_width, snout_height : how the width and height grow from the snout to their peak
        (:func:`profile`'s ``power``): 0.5 a quarter ellipse (a round snout, the carp), more
        a pointed one.

    ``length``, ``max_width`` and ``max_height`` scale the profiles; the calibration step of the
    extractor fits exactly these three.
    """

    length: float = 0.2
    max_width: float | None = None
    max_height: float | None = None
    widest_at: float = 0.33
    tallest_at: float = 0.38
    peduncle_width: float = 0.22
    peduncle_height: float = 0.36
    snout_width: float = 0.5
    snout_height: float = 0.5

    def __post_init__(self) -> None:
        if not self.length > 0:
            raise ValueError(f"FishShape.length must be positive, got {self.length}")
        if self.max_width is None:
            object.__setattr__(self, "max_width", CARP_WIDTH * self.length)
        if self.max_height is None:
            object.__setattr__(self, "max_height", CARP_HEIGHT * self.length)
        if not (self.max_width > 0 and self.max_height > 0):
            raise ValueError("FishShape.max_width and max_height must be positive")
        for name in ("widest_at", "tallest_at"):
            if not 0.05 <= getattr(self, name) <= 0.8:
                raise ValueError(f"FishShape.{name} must lie in [0.05, 0.8]")
        for name in ("snout_width", "snout_height"):
            if not SNOUT_POWERS[0] <= getattr(self, name) <= SNOUT_POWERS[1]:
                raise ValueError(f"FishShape.{name} must lie in {list(SNOUT_POWERS)}")

    def width(self, s: np.ndarray) -> np.ndarray:
        """Full body width (m) at stations ``s`` (...,) in [0, 1]."""
        return self.max_width * profile(s, self.widest_at, self.peduncle_width, self.snout_width)

    def height(self, s: np.ndarray) -> np.ndarray:
        """Full body height (m) at stations ``s`` (...,) in [0, 1]."""
        return self.max_height * profile(
            s, self.tallest_at, self.peduncle_height, self.snout_height
        )

    def volume(self) -> float:
        """Volume (m³) of the body with elliptic sections: π/4 ∫ width · height ds · L."""
        s = np.linspace(0.0, 1.0, 4001)
        area = np.pi / 4 * self.width(s) * self.height(s)
        return float(np.trapezoid(area, s) * self.length)


def profile(s: np.ndarray, peak: float, end: float, power: float = 0.5) -> np.ndarray:
    """A smooth normalised profile (...,): 0 at the snout, 1 at ``peak``, ``end`` at s = 1.

    Ahead of the peak it is ``(1 - ((peak - s) / peak)²) ** power``: with ``power`` 0.5 a
    quarter ellipse, so the snout is round (vertical tangent at s = 0), with more a pointed
    snout (a zebrafish seen from the side); it meets the peak with zero slope either way.
    Behind the peak a raised cosine tapers to the peduncle with zero slope at both ends, so
    the body meets the tail smoothly.
    """
    s = np.clip(np.asarray(s, dtype=np.float64), 0.0, 1.0)
    front = np.clip(1.0 - ((peak - s) / peak) ** 2, 0.0, 1.0) ** power
    phase = np.clip((s - peak) / (1.0 - peak), 0.0, 1.0)
    rear = end + (1.0 - end) * 0.5 * (1.0 + np.cos(np.pi * phase))
    return np.where(s <= peak, front, rear)
