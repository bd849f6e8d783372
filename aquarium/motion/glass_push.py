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
from numba import boolean, njit

from aquarium.motion.body_clearance import HALF_WIDTH_BL
from aquarium.motion.capsule_geometry import F1, F4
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
    shift, through = _glass_excess(caps, valid, HALF_WIDTH_BL * body_length,
                                   np.asarray(tank.lower, dtype=np.float64),
                                   np.asarray(tank.upper, dtype=np.float64))
    return limited(shift, GLASS_STEPS * step), through


@njit((F4, boolean[:, ::1], F1, F1, F1), cache=True)
def _glass_excess(caps, valid, skin, lower, upper):
    """The rate (n, 3) m a frame that clears each fish's deepest excess past the tank's faces
    (shrunk by its ``skin`` (n,) m) by the frame it happens (an excess m frames on, in frame m
    + 1 counting from 1, clears at excess / (m + 1) a frame): up off the lower faces, less
    down off the upper ones; and whether the fish is through a face now (n,) bool. Compiled
    (numba): numpy's dozen passes over (n, H, 3) arrays were most of this pass's time."""
    n, horizon = valid.shape
    shift = np.zeros((n, 3))
    through = np.zeros(n, dtype=np.bool_)
    for f in range(n):
        for axis in range(3):
            rise = fall = 0.0
            for t in range(horizon):
                if not valid[f, t]:
                    continue
                lowest = min(min(caps[f, t, 0, axis], caps[f, t, 1, axis]), caps[f, t, 2, axis])
                highest = max(max(caps[f, t, 0, axis], caps[f, t, 1, axis]), caps[f, t, 2, axis])
                below = max((lower[axis] + skin[f]) - lowest, 0.0)
                above = max(highest - (upper[axis] - skin[f]), 0.0)
                rise = max(rise, below / (t + 1))
                fall = max(fall, above / (t + 1))
                if t == 0 and (below > 0 or above > 0):
                    through[f] = True
            shift[f, axis] = rise - fall
    return shift, through
