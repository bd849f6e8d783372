"""Bodies kept inside the glass: fish whose planned bodies cross a face of the tank are pushed in.

The tank rule keeps G ``WALL_MARGIN_BODY_LENGTHS`` (0.3 body lengths) off the glass, but G sits
2/7 of the body behind the snout and the base of the tail fin 5/7 behind G: a fish that turns
away from a wall swings its tail through the glass (30 fish of 0.2 m in the default tank over
900 frames: the tail base outside in 7.7 % of fish-frames, by up to 7 cm). Bounding the whole
body in the rule instead keeps fish further from the walls than their source swam.

So each frame, as the collision response parts two fish
(:mod:`aquarium.motion.collision_response`), the glass parts a fish from itself: the ends of
each fish's capsules (snout, joint 4 and the base of the tail fin) over the response's planned
frames are tested against the tank shrunk by the body's half-width (a body is through the glass
where its centreline comes nearer than ``HALF_WIDTH_BL``, as two bodies overlap where their
centrelines come nearer than two), and the fish is pushed in at the rate that clears the
deepest excess by its frame, at most ``GLASS_STEPS`` of the library's largest steps a frame.
At the tail fin's base, 0.015 body lengths wide each side, that half-width leaves room for a
push's lag; and ahead of time the push is as fast as where the body is through, since a tail
swings out at up to about a step a frame (docs/DESIGN.md has what gentler choices left
through the glass). The scheduler clamps the push as it does the others (the tank rule's
guarantee holds) and applies it before the pushes between fish, which then see it.
"""

from __future__ import annotations

import numpy as np

from aquarium.motion.body_clearance import HALF_WIDTH_BL
from aquarium.motion.collision_response import GLASS_STEPS, limited
from aquarium.tank import Tank


def glass_pushes(caps: np.ndarray, valid: np.ndarray, body_length: np.ndarray,
                 step: np.ndarray, tank: Tank) -> tuple[np.ndarray, np.ndarray]:
    """Shifts (n, 3) m that take n fish's bodies off the glass, and where each is through it now
    (n,) bool.

    ``caps`` (n, H, 3, 3) m are the fish's capsule ends over their next H planned frames (the
    one shown first), ``valid`` (n, H) where the plan knows the frame; ``body_length`` (n,) m,
    ``step`` (n,) m the library's largest step at each fish's scale.
    """
    skin = HALF_WIDTH_BL * body_length[:, None, None]  # (n, 1, 1)
    points = caps[:, :, 0], caps[:, :, 1], caps[:, :, 2]  # (n, H, 3) each
    # Elementwise over the three ends (numpy reduces a short axis slowly).
    lowest = np.minimum(np.minimum(points[0], points[1]), points[2])
    highest = np.maximum(np.maximum(points[0], points[1]), points[2])
    below = np.maximum(tank.lower + skin - lowest, 0.0)  # (n, H, 3) m under each lower face
    above = np.maximum(highest - (tank.upper - skin), 0.0)
    below[~valid] = 0.0
    above[~valid] = 0.0
    # Clearing the excess at frame m by then takes excess / (m + 1) a frame from now.
    frames = np.arange(1, caps.shape[1] + 1)[None, :, None]
    shift = (below / frames).max(axis=1) - (above / frames).max(axis=1)
    through = np.any((below[:, 0] > 0) | (above[:, 0] > 0), axis=1)
    return limited(shift, GLASS_STEPS * step), through
