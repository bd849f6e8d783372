"""Keeping fish out of the scenery by clearing their swimmable boxes of it.

The scenery (:func:`aquarium.render.scenery.layout.keep_out_boxes`) lies low on the floor and
along the back glass, so instead of steering round obstacles the scheduler shrinks each fish's
box (the tank minus the wall margin) until it keeps the same margin from every keep-out box:
the guarantee that keeps G inside the box (:mod:`aquarium.motion.scheduler_tank`) then keeps it
out of the scenery too. A box is cleared of a keep-out box by moving the one face of the six
that loses the least volume: a low rock raises the floor, a plant by the back glass moves the
back wall forwards.
"""

from __future__ import annotations

import numpy as np


def clear_of_boxes(
    lower: np.ndarray, upper: np.ndarray, boxes: np.ndarray, clearance: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The boxes ``lower``, ``upper`` (n, 3) m shrunk until each keeps ``clearance`` (n,) m
    from every keep-out box of ``boxes`` (m, 2, 3) (lower and upper corners). Returns new
    (n, 3) arrays; a box may come out empty (lower >= upper somewhere), which the caller
    reports."""
    lower, upper = np.array(lower, dtype=np.float64), np.array(upper, dtype=np.float64)
    pad = np.asarray(clearance, dtype=np.float64)[:, None]
    rows = np.arange(len(lower))
    for box_lower, box_upper in np.asarray(boxes, dtype=np.float64).reshape(-1, 2, 3):
        lo, hi = box_lower - pad, box_upper + pad  # (n, 3): where G must not be
        if not (overlap := np.all((lo < upper) & (hi > lower), axis=1)).any():
            continue
        size = upper - lower
        # Moving the lower face of axis a up to hi[a] keeps upper[a] - hi[a] of that axis,
        # moving the upper face down to lo[a] keeps lo[a] - lower[a]; the rest is unchanged.
        kept = np.concatenate([upper - hi, lo - lower], axis=1) / np.tile(size, 2)
        choice = np.argmax(kept, axis=1)
        axis = choice % 3
        raise_lower = overlap & (choice < 3)
        drop_upper = overlap & (choice >= 3)
        lower[rows[raise_lower], axis[raise_lower]] = hi[raise_lower, axis[raise_lower]]
        upper[rows[drop_upper], axis[drop_upper]] = lo[drop_upper, axis[drop_upper]]
    return lower, upper
