"""Which fish is under the cursor: the scene drawn once more into an integer ID target, one
pixel read back (docs/GL-NOTES.md, Input).

Exact against the body as drawn (the same poses, camera and levels of detail), not a bounding
box. Drawn only when a click asks, so the frames in between keep the scene's cached tank.
"""

from __future__ import annotations

import numpy as np

from aquarium.render.cameras import Camera
from aquarium.render.context import RenderTarget
from aquarium.render.scene import Scene


class Picker:
    """An ID render target kept at the window's framebuffer size."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self._target: RenderTarget | None = None

    def pick(self, camera: Camera, poses: np.ndarray, lengths: np.ndarray,
             pixel: tuple[float, float]) -> int | None:
        """The index of the fish at framebuffer pixel (col, row) (origin top-left) among
        ``poses`` (K, 9) radians of ``lengths`` (K,) m seen by ``camera``; None for none or
        outside the image."""
        w, h = camera.size
        col, row = int(np.floor(pixel[0])), int(np.floor(pixel[1]))
        if not (0 <= col < w and 0 <= row < h) or not len(poses):
            return None
        if self._target is None or self._target.size != (w, h):
            self.release()
            self._target = RenderTarget(self.scene.ctx, (w, h), ids=True)
        self.scene.render(self._target, camera, poses, lengths)
        raw = self._target.framebuffer.read(viewport=(col, h - 1 - row, 1, 1), components=1,
                                            attachment=1, dtype="i4")
        value = int(np.frombuffer(raw, dtype=np.int32)[0])
        return value - 1 if value > 0 else None

    def release(self) -> None:
        if self._target is not None:
            self._target.release()
            self._target = None
