"""What the billboard passes (bubbles, motes) share: a quad of corners and the clip-space size
of a metre for the camera."""

from __future__ import annotations

import numpy as np

from aquarium.render.cameras import Camera

# Two triangles, counter-clockwise, corners -1..1.
QUAD_CORNERS = np.array([[-1, -1], [1, -1], [1, 1], [-1, -1], [1, 1], [-1, 1]], dtype=np.float32)


def clip_per_metre(camera: Camera, point: np.ndarray) -> np.ndarray:
    """(2,) clip-space units per metre of a billboard drawn at ``point`` (3,) m.

    A clip-space offset is divided by the point's w, as the distance shrinks a world length:
    pixels per metre times w is the same everywhere in a perspective view (the focal length in
    pixels) and w = 1 in an orthographic one, so one value serves every billboard."""
    clip = camera.view_projection @ np.append(point, 1.0)
    scale = float(camera.pixels_per_metre(point[None])[0]) * clip[3]
    return 2.0 * scale / np.asarray(camera.size, dtype=np.float64)
