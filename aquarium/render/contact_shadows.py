"""Soft contact shadows on the floor under each fish (``shaders/contact_shadow.*``): one
blurred ellipse per fish, instanced from the ring frames the fish pass has uploaded, so the
only per-frame upload is the list of fish present."""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render.fish_pass import FRAMES_UNIT, FishPass
from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME
from aquarium.render.water.billboards import QUAD_CORNERS


class ContactShadowPass:
    """Draws the shadows of the fish prepared by ``fish`` (a :class:`FishPass`)."""

    def __init__(self, ctx: moderngl.Context, fish: FishPass):
        self.ctx = ctx
        self.fish = fish
        self.program = create_program(ctx, "contact_shadow.vert", "contact_shadow.frag",
                                      attributes=("in_corner", "in_fish"))
        FRAME.bind(self.program)
        self.program["u_frames"] = FRAMES_UNIT
        net = fish.model.net
        self.program["u_last_ring"] = net.n_rings - 1
        self.program["u_widest_ring"] = int(np.argmax(net.half_width))
        self.corners = ctx.buffer(QUAD_CORNERS.tobytes())
        self.capacity = 0
        self.rows: moderngl.Buffer | None = None
        self.vao: moderngl.VertexArray | None = None

    def draw(self) -> None:
        """Darken the floor under every fish present in the fish pass's last frame: after the
        opaque scene, within ``translucent_writes`` (depth tested, not written)."""
        present = self.fish.present_rows
        if not len(present):
            return
        if len(present) > self.capacity:
            self._grow(len(present))
        self.rows.write(present)
        ctx = self.ctx
        self.fish.frames.use(FRAMES_UNIT)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
        ctx.disable(moderngl.CULL_FACE)
        ctx.blend_func = moderngl.ZERO, moderngl.ONE_MINUS_SRC_ALPHA
        self.vao.render(moderngl.TRIANGLES, instances=len(present))
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.CULL_FACE)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA

    def _grow(self, n: int) -> None:
        for obj in (self.vao, self.rows):
            if obj is not None:
                obj.release()
        self.capacity = max(16, 1 << int(np.ceil(np.log2(n))))
        self.rows = self.ctx.buffer(reserve=4 * self.capacity, dynamic=True)
        self.vao = self.ctx.vertex_array(self.program, [
            (self.corners, "2f", "in_corner"), (self.rows, "1i/i", "in_fish")])

    def release(self) -> None:
        for obj in (self.vao, self.rows, self.corners, self.program):
            if obj is not None:
                obj.release()
