"""Light shafts from the surface: a few soft bands added along the light, turned to face the
camera; the clock sways them (``shaders/shaft.vert``). Cheap fill: a handful of narrow quads."""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME
from aquarium.tank import Tank

N_SHAFTS = 6
HALF_WIDTH_M = (0.015, 0.04)
STRENGTH = 0.16  # the light a shaft adds at its brightest, as a fraction of the light colour
# Rows of corners along the shaft: the water's fading is per vertex.
ROWS = 8


def shaft_corners(rows: int = ROWS) -> np.ndarray:
    """(6 * rows, 2) float32 triangles of a strip, x along 0..1, y across -1..1."""
    x = np.linspace(0.0, 1.0, rows + 1)
    quads = [[(a, -1), (b, -1), (b, 1), (a, -1), (b, 1), (a, 1)]
             for a, b in zip(x[:-1], x[1:], strict=True)]
    return np.asarray(quads, dtype=np.float32).reshape(-1, 2)


def shaft_constants(n: int, tank: Tank, light_direction: np.ndarray,
                    rng: np.random.Generator) -> np.ndarray:
    """(n, 4) float32: where each shaft leaves the surface (x, z m), half-width (m), phase.
    Each is placed by where it reaches the floor, inside it, so that none leaves the tank
    through the glass on the way down."""
    light = np.asarray(light_direction, dtype=np.float64)
    light = light / np.linalg.norm(light)
    shift = light[[0, 2]] / max(light[1], 0.2) * tank.height  # floor -> surface
    low = tank.lower[[0, 2]] + 0.05 + np.maximum(-shift, 0.0)
    high = tank.upper[[0, 2]] - 0.05 - np.maximum(shift, 0.0)
    # Spread along x in even bins, so shafts do not bunch up.
    bins = (np.arange(n) + rng.uniform(0.15, 0.85, n)) / n
    floor_x = low[0] + bins * (high[0] - low[0])
    floor_z = rng.uniform(low[1], high[1], n)
    out = np.empty((n, 4), dtype=np.float32)
    out[:, 0] = floor_x + shift[0]
    out[:, 1] = floor_z + shift[1]
    out[:, 2] = rng.uniform(*HALF_WIDTH_M, n)
    out[:, 3] = rng.uniform(0.0, 2 * np.pi, n)
    return out


class ShaftPass:
    """``N_SHAFTS`` shafts in ``tank`` for the light from ``light_direction``, seeded."""

    def __init__(self, ctx: moderngl.Context, tank: Tank, light_direction, seed: int = 0):
        self.ctx = ctx
        rng = np.random.default_rng([seed, 20261218])
        self.program = create_program(ctx, "shaft.vert", "shaft.frag",
                                      attributes=("in_corner", "in_shaft"))
        FRAME.bind(self.program)
        self.program["u_strength"] = STRENGTH
        self.corners = ctx.buffer(shaft_corners().tobytes())
        self.instances = ctx.buffer(
            shaft_constants(N_SHAFTS, tank, light_direction, rng).tobytes())
        self.vao = ctx.vertex_array(self.program, [
            (self.corners, "2f", "in_corner"), (self.instances, "4f/i", "in_shaft")])

    def draw(self) -> None:
        """Add the shafts' light to the target, within ``translucent_writes`` (depth tested,
        not written)."""
        ctx = self.ctx
        ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
        ctx.disable(moderngl.CULL_FACE)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        self.vao.render(moderngl.TRIANGLES, instances=N_SHAFTS)
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.CULL_FACE)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA

    def release(self) -> None:
        for obj in (self.vao, self.instances, self.corners, self.program):
            obj.release()
