"""Bubbles rising from the air stone and motes drifting in the water, instanced billboards
animated on the GPU: each instance's constants are made once (seeded) and the vertex shader
(``shaders/bubble.vert``) places it from the frame block's clock."""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render.cameras import Camera
from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME
from aquarium.render.water.billboards import QUAD_CORNERS, clip_per_metre
from aquarium.tank import Tank

N_BUBBLES = 56
N_MOTES = 140
BUBBLE_RADIUS_M = (0.0012, 0.0032)
BUBBLE_SPEED_M_S = (0.16, 0.26)  # small bubbles rise at ~0.2 m/s
MOTE_RADIUS_M = (0.0005, 0.0012)
MOTE_SINK_M_S = (0.0008, 0.003)


def bubble_constants(n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, 8) float32 per-bubble constants, bubble.vert's ``in_motion`` and ``in_wobble``:
    rise phase, speed (m/s), wobble (m), radius (m); wobble frequency (rad/s), its phase, the
    stream's spread at the top along x and z (m)."""
    out = np.empty((n, 8), dtype=np.float32)
    out[:, 0] = rng.random(n)
    out[:, 1] = rng.uniform(*BUBBLE_SPEED_M_S, n)
    out[:, 2] = rng.uniform(0.001, 0.004, n)
    out[:, 3] = rng.uniform(*BUBBLE_RADIUS_M, n)
    out[:, 4] = rng.uniform(5.0, 11.0, n)
    out[:, 5] = rng.uniform(0.0, 2 * np.pi, n)
    out[:, 6:8] = rng.normal(0.0, 0.012, (n, 2))
    return out


def mote_constants(n: int, tank: Tank, rng: np.random.Generator) -> np.ndarray:
    """(n, 8) float32 per-mote constants: where it floats (m, inside the tank), radius (m);
    three drift phases and the sinking speed (m/s)."""
    out = np.empty((n, 8), dtype=np.float32)
    margin = 0.01
    out[:, 0:3] = rng.uniform(tank.lower + margin, tank.upper - margin, (n, 3))
    out[:, 3] = rng.uniform(*MOTE_RADIUS_M, n)
    out[:, 4:7] = rng.uniform(0.0, 2 * np.pi, (n, 3))
    out[:, 7] = rng.uniform(*MOTE_SINK_M_S, n)
    return out


class BubblePass:
    """Bubbles from ``source`` (3,) m and motes in ``tank``, seeded by ``seed``."""

    def __init__(self, ctx: moderngl.Context, tank: Tank, source: np.ndarray, seed: int = 0):
        self.ctx = ctx
        self.tank = tank
        self.source = np.asarray(source, dtype=np.float64)
        rng = np.random.default_rng([seed, 20261217])
        self.corners = ctx.buffer(QUAD_CORNERS.tobytes())
        self._parts = []
        for defines, constants in (({}, bubble_constants(N_BUBBLES, rng)),
                                   ({"MOTES": 1}, mote_constants(N_MOTES, tank, rng))):
            program = create_program(ctx, "bubble.vert", "bubble.frag", defines=defines,
                                     attributes=("in_corner", "in_motion", "in_wobble"))
            FRAME.bind(program)
            if "u_source" in program:
                program["u_source"] = tuple(self.source)
            instances = ctx.buffer(constants.tobytes())
            vao = ctx.vertex_array(program, [
                (self.corners, "2f", "in_corner"),
                (instances, "4f 4f/i", "in_motion", "in_wobble"),
            ])
            self._parts.append((program, instances, vao, len(constants)))

    def draw(self, camera: Camera) -> None:
        """Blend the bubbles and motes over the target, within ``translucent_writes`` (depth
        tested, not written)."""
        ctx = self.ctx
        scale = tuple(clip_per_metre(camera, self.tank.lower + self.tank.size / 2))
        ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
        ctx.disable(moderngl.CULL_FACE)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        for program, _, vao, count in self._parts:
            program["u_clip_per_metre"] = scale
            vao.render(moderngl.TRIANGLES, instances=count)
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.CULL_FACE)

    def release(self) -> None:
        for program, instances, vao, _ in self._parts:
            for obj in (vao, instances, program):
                obj.release()
        self.corners.release()
