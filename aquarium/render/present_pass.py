"""Copying a finished picture into a window: one full-screen triangle that fetches each texel.

On llvmpipe ``glBlitFramebuffer`` from an RGBA8 texture into a window's back buffer (another
pixel format) takes a general path, about 1.7 times the cost of this pass (docs/GL-NOTES.md);
on a GPU the two are alike. No depth, no blending: the picture replaces what was there.
"""

from __future__ import annotations

import moderngl

from aquarium.render.shaders import create_program

IMAGE_UNIT = 0


class PresentPass:
    """Draws a texture 1:1 into a framebuffer of the same size."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.program = create_program(ctx, "present.vert", "present.frag")
        self.program["u_image"] = IMAGE_UNIT
        self._vao = ctx.vertex_array(self.program, [])

    def draw(
        self,
        image: moderngl.Texture,
        framebuffer: moderngl.Framebuffer,
        region: tuple[int, int, int, int] | None = None,
    ) -> None:
        """Copy ``image`` into ``framebuffer`` (bound afterwards, with no scissor box), pixel
        for pixel; only inside ``region`` (x, y, width, height, GL pixels) when given."""
        ctx = self.ctx
        framebuffer.scissor = region
        framebuffer.use()
        ctx.viewport = (0, 0, *image.size)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        image.use(IMAGE_UNIT)
        self._vao.render(moderngl.TRIANGLES, vertices=3)
        if region is not None:
            framebuffer.scissor = None
            framebuffer.use()

    def release(self) -> None:
        self._vao.release()
        self.program.release()
