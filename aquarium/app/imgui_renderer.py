"""Dear ImGui's draw data drawn with moderngl, into any framebuffer.

ImGui 1.92 (imgui-bundle 1.93) hands its textures to the renderer through the draw data
(docs/GL-NOTES.md, "Dear ImGui"): every texture whose status is not ``ok`` is to be created
from its pixels, updated in the rectangles it lists, or destroyed, and then marked. The font
atlas is such a texture; it grows (a new texture, the old one destroyed) when new glyph sizes
are needed.

Vertices and indices are read straight from ImGui's own buffers (no copy in Python): 20-byte
vertices (2 float position in display pixels, 2 float uv, 4 unsigned-byte colour) and 32-bit
indices. Each draw command is one indexed draw with its clip rectangle as the scissor box.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass

import moderngl
import numpy as np

# isort: off
# imgui_bundle before glfw anywhere in the app: it points glfw at its own GLFW (docs/GL-NOTES.md).
from imgui_bundle import imgui
# isort: on

from aquarium.render import attributes as attr
from aquarium.render.context import translucent_writes
from aquarium.render.shaders import create_program

_VERTEX_FORMAT = "2f 2f 4f1"  # position, uv, colour: imgui.VERTEX_SIZE bytes
_VERTEX_ATTRIBUTES = (attr.POSITION, attr.UV, attr.COLOUR)

# What ImGui's reference OpenGL backend blends with: straight alpha for colour, and alpha that
# accumulates coverage (so a panel over a transparent target leaves it opaque where drawn).
_BLEND_FUNC = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA,
               moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)

_COMPONENTS = {imgui.ImTextureFormat.rgba32: 4, imgui.ImTextureFormat.alpha8: 1}


@dataclass
class TextureEvents:
    """How many times textures were created, updated and destroyed (for tests and stats)."""

    created: int = 0
    updated: int = 0
    destroyed: int = 0


class _StreamBuffer:
    """A vertex or index buffer refilled every draw list; grows by doubling."""

    def __init__(self, ctx: moderngl.Context, initial_bytes: int):
        self.ctx = ctx
        self.buffer = ctx.buffer(reserve=initial_bytes, dynamic=True)
        self.generation = 0  # bumped on reallocation: the vertex array must be rebuilt

    def fill(self, address: int, nbytes: int) -> None:
        """Replace the contents with ``nbytes`` bytes at ``address`` (ImGui's own memory)."""
        if nbytes > self.buffer.size:
            self.buffer.release()
            self.buffer = self.ctx.buffer(reserve=max(nbytes, 2 * self.buffer.size),
                                          dynamic=True)
            self.generation += 1
        else:
            # A fresh store, so the write never waits for a draw still reading the old one.
            self.buffer.orphan()
        self.buffer.write((ctypes.c_ubyte * nbytes).from_address(address))


class ImGuiRenderer:
    """Draws ``imgui.get_draw_data()`` with moderngl; owns ImGui's textures on the GPU.

    Create it once the ImGui context exists (it declares to ImGui that the renderer handles
    textures); draw each frame after ``imgui.render()`` with :meth:`render`; :meth:`release`
    before destroying the context or the GL context.

    Parameters
    ----------
    ctx : the GL context ImGui draws with (the window's, or an offscreen one).
    """

    def __init__(self, ctx: moderngl.Context):
        if imgui.get_current_context() is None:
            raise RuntimeError("ImGuiRenderer needs an ImGui context: call imgui.create_context()")
        self.ctx = ctx
        self.program = create_program(ctx, "imgui.vert", "imgui.frag",
                                      attributes=_VERTEX_ATTRIBUTES)
        self.program["u_texture"] = 0
        self._vertices = _StreamBuffer(ctx, 64 * 1024)
        self._indices = _StreamBuffer(ctx, 32 * 1024)
        self._vao: moderngl.VertexArray | None = None
        self._vao_generation = (-1, -1)
        self.textures: dict[int, moderngl.Texture] = {}  # ImGui texture id -> texture
        self.texture_events = TextureEvents()
        io = imgui.get_io()
        io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        platform = imgui.get_platform_io()
        # GL_MAX_TEXTURE_SIZE (moderngl has no query for it; GL 3.3 guarantees 1024, Mesa
        # llvmpipe and desktop GPUs give 8192 or more).
        max_size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 1024))
        platform.renderer_texture_max_width = max_size
        platform.renderer_texture_max_height = max_size

    # -- textures --------------------------------------------------------------------------

    def update_textures(self, textures) -> None:
        """Carry out the requests of ``textures`` (``draw_data.textures``): create, update the
        listed rectangles of, or destroy each one whose status is not ``ok``."""
        for tex in textures:
            status = tex.status
            if status == imgui.ImTextureStatus.want_create:
                self._create(tex)
            elif status == imgui.ImTextureStatus.want_updates:
                self._update(tex)
            elif status == imgui.ImTextureStatus.want_destroy and tex.unused_frames > 0:
                # Destroyed only once no frame still being drawn uses it (ImGui counts).
                self._destroy(tex)

    def _create(self, tex) -> None:
        components = _COMPONENTS[tex.format]
        pixels = tex.get_pixels_array()  # (height * width * bytes_per_pixel,) uint8, top row first
        texture = self.ctx.texture((tex.width, tex.height), components, pixels.tobytes())
        # Bilinear: ImGui's anti-aliased lines sample between baked texels.
        texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        texture.repeat_x = texture.repeat_y = False
        if components == 1:
            texture.swizzle = "111R"  # alpha-only atlas: white with coverage as alpha
        self.textures[texture.glo] = texture
        tex.set_tex_id(texture.glo)
        tex.set_status(imgui.ImTextureStatus.ok)
        self.texture_events.created += 1

    def _update(self, tex) -> None:
        texture = self.textures[tex.tex_id]
        pixels = tex.get_pixels_array().reshape(tex.height, tex.width, -1)
        for rect in tex.updates:
            block = pixels[rect.y:rect.y + rect.h, rect.x:rect.x + rect.w]
            texture.write(np.ascontiguousarray(block), viewport=(rect.x, rect.y, rect.w, rect.h))
        tex.set_status(imgui.ImTextureStatus.ok)
        self.texture_events.updated += 1

    def _destroy(self, tex) -> None:
        texture = self.textures.pop(tex.tex_id, None)
        if texture is not None:
            texture.release()
        tex.set_tex_id(0)
        tex.set_status(imgui.ImTextureStatus.destroyed)
        self.texture_events.destroyed += 1

    # -- drawing ---------------------------------------------------------------------------

    def render(self, draw_data, framebuffer: moderngl.Framebuffer) -> None:
        """Draw ``draw_data`` (after ``imgui.render()``) into ``framebuffer`` on top of what
        it holds.

        The framebuffer's pixel size is the draw data's display size times its framebuffer
        scale. Only colour attachment 0 is written (never depth or an ID attachment). The
        enable flags (depth test, face culling, blending), the framebuffer's viewport and
        scissor box and the bound framebuffer are as before afterwards; the blend function is
        left at moderngl's default (moderngl cannot read it back).
        """
        self.update_textures(draw_data.textures)
        scale_x, scale_y = draw_data.framebuffer_scale
        width = int(draw_data.display_size.x * scale_x)
        height = int(draw_data.display_size.y * scale_y)
        if width <= 0 or height <= 0 or draw_data.total_idx_count == 0:
            return
        pos_x, pos_y = draw_data.display_pos
        self.program["u_display_pos"] = (pos_x, pos_y)
        self.program["u_display_size"] = (draw_data.display_size.x, draw_data.display_size.y)
        saved_viewport, saved_scissor = framebuffer.viewport, framebuffer.scissor
        scissor_was_full = saved_scissor == (0, 0, *framebuffer.size)
        previous = self.ctx.fbo
        # The scope sets the enable flags to blending alone and puts back the caller's flags
        # and framebuffer binding when it ends.
        scope = self.ctx.scope(framebuffer, enable_only=moderngl.BLEND)
        try:
            with scope, translucent_writes(framebuffer, ids=False):
                self.ctx.blend_func = _BLEND_FUNC
                self.ctx.blend_equation = moderngl.FUNC_ADD
                framebuffer.viewport = (0, 0, width, height)
                for draw_list in draw_data.cmd_lists:
                    self._draw_list(draw_list, framebuffer, (pos_x, pos_y), (scale_x, scale_y),
                                    height)
        finally:
            scope.release()
            self.ctx.blend_func = moderngl.DEFAULT_BLENDING
            framebuffer.viewport = saved_viewport
            framebuffer.scissor = None if scissor_was_full else saved_scissor
            # The scope restored the GL binding but not moderngl's record of it (ctx.fbo);
            # binding the caller's framebuffer again makes both agree and re-applies its
            # viewport and scissor.
            if previous is not None:
                previous.use()
            else:
                self.ctx.fbo = None

    def _draw_list(self, draw_list, framebuffer, origin, scale, height: int) -> None:
        vertices, indices = draw_list.vtx_buffer, draw_list.idx_buffer
        self._vertices.fill(vertices.data_address(), vertices.size() * imgui.VERTEX_SIZE)
        self._indices.fill(indices.data_address(), indices.size() * imgui.INDEX_SIZE)
        vao = self._vertex_array()
        for command in draw_list.cmd_buffer:
            if command.user_callback_data is not None or command.elem_count == 0:
                continue
            # The clip rectangle in framebuffer pixels, y flipped for GL (origin bottom-left).
            x0 = (command.clip_rect.x - origin[0]) * scale[0]
            y0 = (command.clip_rect.y - origin[1]) * scale[1]
            x1 = (command.clip_rect.z - origin[0]) * scale[0]
            y1 = (command.clip_rect.w - origin[1]) * scale[1]
            if x1 <= x0 or y1 <= y0:
                continue
            framebuffer.scissor = (int(x0), int(height - y1), int(x1 - x0), int(y1 - y0))
            texture = self.textures.get(command.get_tex_id())
            if texture is None:
                raise RuntimeError(f"ImGui drew with texture id {command.get_tex_id()}, "
                                   "which this renderer did not create")
            texture.use(0)
            vao.render(moderngl.TRIANGLES, vertices=command.elem_count,
                       first=command.idx_offset)

    def _vertex_array(self) -> moderngl.VertexArray:
        generation = (self._vertices.generation, self._indices.generation)
        if self._vao is None or self._vao_generation != generation:
            if self._vao is not None:
                self._vao.release()
            self._vao = self.ctx.vertex_array(
                self.program,
                [(self._vertices.buffer, _VERTEX_FORMAT, *_VERTEX_ATTRIBUTES)],
                index_buffer=self._indices.buffer,
                index_element_size=imgui.INDEX_SIZE,
            )
            self._vao_generation = generation
        return self._vao

    def release(self) -> None:
        """Free the GL objects and every texture; ImGui is told the textures are gone."""
        if imgui.get_current_context() is not None:
            for tex in imgui.get_platform_io().textures:
                if tex.tex_id in self.textures:
                    self._destroy(tex)
            imgui.get_io().backend_flags &= ~imgui.BackendFlags_.renderer_has_textures
        for texture in self.textures.values():
            texture.release()
        self.textures.clear()
        for obj in (self._vao, self._vertices.buffer, self._indices.buffer, self.program):
            if obj is not None:
                obj.release()
        self._vao = None
