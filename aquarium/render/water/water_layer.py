"""The water's additions to a scene, each drawn only under its :class:`SceneFeatures` flag and
built on first use (a scene that never shows them compiles nothing for them):

the surface seen from below, bubbles and motes, light shafts, all drawn each frame after the
opaque scene (they move with the clock) and before the fins.

Caustics are not a pass: every lit shader calls ``caustics.glsl``; the scene binds the
texture (:attr:`WaterLayer.caustics`).
"""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render.cameras import Camera
from aquarium.render.features import SceneFeatures
from aquarium.render.water.bubbles import BubblePass
from aquarium.render.water.caustics import CausticsTexture
from aquarium.render.water.shafts import ShaftPass
from aquarium.render.water.surface import SurfacePass
from aquarium.tank import Tank


class WaterLayer:
    """Caustic texture, surface, shafts, bubbles and motes for one scene.

    Parameters
    ----------
    ctx : the GL context.
    tank : the tank.
    light_direction : (3,) towards the light (the shafts follow it).
    air_stone : (3,) m, where the bubbles rise from.
    seed : seeds the shafts', bubbles' and motes' constants.
    """

    def __init__(self, ctx: moderngl.Context, tank: Tank, light_direction, air_stone,
                 seed: int = 0):
        self.ctx = ctx
        self.tank = tank
        self.light_direction = np.asarray(light_direction, dtype=np.float64)
        self.air_stone = np.asarray(air_stone, dtype=np.float64)
        self.seed = seed
        self.caustics = CausticsTexture(ctx)
        self._surface: SurfacePass | None = None
        self._shafts: ShaftPass | None = None
        self._bubbles: BubblePass | None = None

    def use_textures(self, features: SceneFeatures) -> None:
        """Bind the caustic texture if anything drawn this frame samples it."""
        if features.caustics or features.surface:
            self.caustics.use()

    def draws(self, features: SceneFeatures) -> bool:
        """Whether :meth:`draw` draws anything for ``features``."""
        return features.surface or features.bubbles or features.shafts

    def draw(self, features: SceneFeatures, camera: Camera) -> None:
        """After the opaque scene, before the fins, within ``translucent_writes``: the surface
        seen from below (opaque, but it ripples with the clock, so a still camera's cached
        tank does not hold it), then bubbles and motes, then the shafts (added light)."""
        if features.surface:
            if self._surface is None:
                self._surface = SurfacePass(self.ctx, self.tank)
            self._surface.draw()
        if features.bubbles:
            if self._bubbles is None:
                self._bubbles = BubblePass(self.ctx, self.tank, self.air_stone, self.seed)
            self._bubbles.draw(camera)
        if features.shafts:
            if self._shafts is None:
                self._shafts = ShaftPass(self.ctx, self.tank, self.light_direction, self.seed)
            self._shafts.draw()

    def release(self) -> None:
        for part in (self._surface, self._shafts, self._bubbles, self.caustics):
            if part is not None:
                part.release()
