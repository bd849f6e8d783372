"""Where the scenery stands: a pure function of the tank and a seed (no GL here).

Everything sits low along the floor or close to the back glass (the back glass is at
``z = tank.lower[2]``, DESIGN.md), so the fish's swimmable box only has to be cleared of it.
"""

from __future__ import annotations

import numpy as np

from aquarium.tank import Tank

# The air stone lies on the floor near the back left corner, this fraction of the half width
# and half depth away from the centre.
AIR_STONE_X_FRACTION = -0.80
AIR_STONE_Z_FRACTION = -0.62
AIR_STONE_RADIUS_M = 0.018  # a squat cylinder 3.6 cm across
AIR_STONE_HEIGHT_M = 0.016


def air_stone_position(tank: Tank) -> np.ndarray:
    """(3,) float64: the middle of the air stone's top face (m); bubbles rise from here."""
    return np.array([
        AIR_STONE_X_FRACTION * tank.width / 2,
        AIR_STONE_HEIGHT_M,
        AIR_STONE_Z_FRACTION * tank.depth / 2,
    ])
