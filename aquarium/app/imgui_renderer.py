"""Dear ImGui's draw data drawn with moderngl, into any framebuffer.

ImGui 1.92 (imgui-bundle 1.93) hands its textures to the renderer through the draw data
(docs/GL-NOTES.md, "Dear ImGui"): every texture whose status is not ``ok`` is to be created
from its pixels, updated in the rectangles it lists, or destroyed, and then marked. The font
atlas is such a texture; it grows (a new texture, the old one destroyed) when new glyph sizes
are needed.

Vertices and indices are read straight from ImGui's own buffers (no copy in Python): 20-byte
vertices (2 float position in display pixels, 2 float uv, 4 unsigned-byte colour) and 32-bit
indices. Each draw command is drawn with its clip rectangle as the scissor box.

Untextured shapes sample the atlas's white pixel, which costs a texture fetch per pixel for
nothing; on a software rasteriser (llvmpipe) that fetch is about half the cost of a panel's
pixels, and the big shapes (window and plot backgrounds) are most of its pixels. So a command
is cut, in order, into runs, and the runs of untextured triangles that cover at least
``MIN_UNTEXTURED_AREA`` are drawn by a variant of the shader without the fetch; the pixels
are the same (white is exactly 1).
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
_UNTEXTURED_FORMAT = "2f 8x 4f1"  # the same vertices, uv skipped
_UNTEXTURED_ATTRIBUTES = (attr.POSITION, attr.COLOUR)
#: ImGui's vertex layout, for reading its vertex buffer in place.
VERTEX_DTYPE = np.dtype([("pos", "<f4", 2), ("uv", "<f4", 2), ("col", "u1", 4)])

#: Display pixels² an untextured run must cover to get a draw of its own: below that the
#: extra draw call costs more than the texture fetches it saves.
MIN_UNTEXTURED_AREA = 16384.0

# What ImGui's reference OpenGL backend blends with: straight alpha for colour, and alpha that
# accumulates coverage (so a panel over a transparent target leaves it opaque where drawn).
_BLEND_FUNC = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA,
               moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)

_COMPONENTS = {imgui.ImTextureFormat.rgba32: 4, imgui.ImTextureFormat.alpha8: 1}


def _view(address: int, count: int, dtype: np.dtype) -> np.ndarray:
    """``count`` items of ``dtype`` at ``address`` (ImGui's memory, valid until its next frame),
    without a copy."""
    if count == 0:
        return np.zeros(0, dtype=dtype)
    return np.frombuffer((ctypes.c_ubyte * (count * dtype.itemsize)).from_address(address),
                         dtype=dtype)


@dataclass
class TextureEvents:
    """How many times textures were created, updated and destroyed (for tests and stats)."""

    created: int = 0
    updated: int = 0
    destroyed: int = 0


def untextured_runs(
    vertices: np.ndarray,
    indices: np.ndarray,
    spans: np.ndarray,
    white_uv: tuple[float, float],
    min_area: float = MIN_UNTEXTURED_AREA,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Cut draw commands into runs of triangles, marking the large untextured ones.

    A triangle is untextured when its three vertices all sit at ``white_uv``. Within each
    command, consecutive untextured triangles form a run; a run covering at least
    ``min_area`` display pixels² is marked, and everything else is merged into textured runs.
    Order is kept, so blending gives the same result.

    Parameters
    ----------
    vertices : (V,) of :data:`VERTEX_DTYPE`, one draw list's vertices.
    indices : (I,) uint32, its triangle indices (I divisible by 3).
    spans : (C, 2) int, each command's first index and index count, in draw order, one
        after the other (ImGui's layout); a command whose texture is not the atlas is given
        with a negative count (it stays textured; the absolute value is its count).
    white_uv : the atlas's white-pixel uv.

    Returns
    -------
    first, count : (R,) int, each run's first index and index count.
    untextured : (R,) bool.
    command : (R,) int, the command (row of ``spans``) each run belongs to.
    """
    spans = np.asarray(spans, dtype=np.int64).reshape(-1, 2)
    first_tri, tri_counts = spans[:, 0] // 3, np.abs(spans[:, 1]) // 3
    whole = (3 * first_tri, 3 * tri_counts, np.zeros(len(spans), dtype=bool),
             np.arange(len(spans)))
    if not len(spans) or not np.isfinite(min_area):
        return whole
    if np.any(first_tri[1:] != first_tri[:-1] + tri_counts[:-1]):
        return whole  # not ImGui's back-to-back layout: draw each command as it is
    begin, end = int(first_tri[0]), int(first_tri[-1] + tri_counts[-1])
    triangles = indices[3 * begin:3 * end].reshape(-1, 3)  # (T, 3), in draw order
    command_ids = np.repeat(np.arange(len(spans)), tri_counts)
    # uv compared as bit patterns, column by column: much faster than the structured field.
    words = vertices.view(np.uint32).reshape(len(vertices), -1)
    white = np.asarray(white_uv, dtype=np.float32).view(np.uint32)
    at_white = (words[:, 2] == white[0]) & (words[:, 3] == white[1])
    plain = at_white[triangles[:, 0]] & at_white[triangles[:, 1]] & at_white[triangles[:, 2]]
    plain &= spans[command_ids, 1] > 0
    command_start = np.zeros(len(plain), dtype=bool)
    command_start[np.cumsum(tri_counts)[:-1]] = True
    command_start[0] = True

    def breaks(flags: np.ndarray) -> np.ndarray:
        out = command_start.copy()
        out[1:] |= flags[1:] != flags[:-1]
        return out

    segment = np.cumsum(breaks(plain)) - 1
    which = np.flatnonzero(plain)
    corners = vertices["pos"][triangles[which]].astype(np.float64)  # (P, 3, 2)
    edge1, edge2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    area = 0.5 * np.abs(edge1[:, 0] * edge2[:, 1] - edge1[:, 1] * edge2[:, 0])
    segment_area = np.bincount(segment[which], weights=area, minlength=segment[-1] + 1)
    big = plain & (segment_area[segment] >= min_area)
    run_start = np.flatnonzero(breaks(big))
    run_end = np.append(run_start[1:], len(big))
    return (3 * (begin + run_start), 3 * (run_end - run_start), big[run_start],
            command_ids[run_start])


class _StreamBuffer:
    """A vertex or index buffer refilled every draw list; grows by doubling."""

    def __init__(self, ctx: moderngl.Context, initial_bytes: int):
        self.ctx = ctx
        self.buffer = ctx.buffer(reserve=initial_bytes, dynamic=True)
        self.generation = 0  # bumped on reallocation: the vertex array must be rebuilt

    def fill(self, address: int, nbytes: int) -> None:
        """Replace the contents with ``nbytes`` bytes at ``address`` (ImGui's own memory)."""
        if nbytes > self.buffer.size:
            size = max(nbytes, 2 * self.buffer.size)
            self.buffer.release()
            self.buffer = self.ctx.buffer(reserve=size, dynamic=True)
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
        self.untextured_program = create_program(ctx, "imgui.vert", "imgui.frag",
                                                 defines={"UNTEXTURED": 1},
                                                 attributes=_UNTEXTURED_ATTRIBUTES)
        self._vertices = _StreamBuffer(ctx, 64 * 1024)
        self._indices = _StreamBuffer(ctx, 32 * 1024)
        self._vao: moderngl.VertexArray | None = None
        self._untextured_vao: moderngl.VertexArray | None = None
        self._vao_generation = (-1, -1)
        self.textures: dict[int, moderngl.Texture] = {}  # ImGui texture id -> texture
        self.texture_events = TextureEvents()
        # math.inf draws everything textured (the plain renderer, for comparison).
        self.min_untextured_area = MIN_UNTEXTURED_AREA
        self.draw_calls = {"textured": 0, "untextured": 0}  # of the last render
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

    def render(self, draw_data, framebuffer: moderngl.Framebuffer, draw_lists=None) -> None:
        """Draw ``draw_data`` (after ``imgui.render()``) into ``framebuffer`` on top of what
        it holds; only ``draw_lists`` (some of ``draw_data.cmd_lists``, in their order) when
        given. The texture requests of ``draw_data`` are carried out either way.

        The framebuffer's pixel size is the draw data's display size times its framebuffer
        scale. Only colour attachment 0 is written (never depth or an ID attachment). The
        enable flags (depth test, face culling, blending), the framebuffer's viewport and
        scissor box and the bound framebuffer are as before afterwards; the blend function is
        left at moderngl's default (moderngl cannot read it back).
        """
        self.update_textures(draw_data.textures)
        self.draw_calls = {"textured": 0, "untextured": 0}
        scale_x, scale_y = draw_data.framebuffer_scale
        width = int(draw_data.display_size.x * scale_x)
        height = int(draw_data.display_size.y * scale_y)
        lists = draw_data.cmd_lists if draw_lists is None else draw_lists
        if width <= 0 or height <= 0 or not any(d.idx_buffer.size() for d in lists):
            return
        pos_x, pos_y = draw_data.display_pos
        for program in (self.program, self.untextured_program):
            program["u_display_pos"] = (pos_x, pos_y)
            program["u_display_size"] = (draw_data.display_size.x, draw_data.display_size.y)
        atlas = imgui.get_io().fonts.tex_data.tex_id  # its white pixel is the one below
        white = imgui.get_io().fonts.tex_uv_white_pixel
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
                for draw_list in lists:
                    self._draw_list(draw_list, framebuffer, (pos_x, pos_y), (scale_x, scale_y),
                                    height, atlas, (white.x, white.y))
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

    def _draw_list(self, draw_list, framebuffer, origin, scale, height: int, atlas: int,
                   white_uv: tuple[float, float]) -> None:
        vertices, indices = draw_list.vtx_buffer, draw_list.idx_buffer
        n_vertices, n_indices = vertices.size(), indices.size()
        self._vertices.fill(vertices.data_address(), n_vertices * imgui.VERTEX_SIZE)
        self._indices.fill(indices.data_address(), n_indices * imgui.INDEX_SIZE)
        textured_vao, untextured_vao = self._vertex_arrays()
        commands = [c for c in draw_list.cmd_buffer
                    if c.user_callback_data is None and c.elem_count > 0]
        # Commands drawn with another texture than the atlas have no white pixel: negative
        # counts keep them textured.
        spans = np.array([(c.idx_offset, c.elem_count if c.get_tex_id() == atlas
                           else -c.elem_count) for c in commands], dtype=np.int64)
        first, count, untextured, command_of = untextured_runs(
            _view(vertices.data_address(), n_vertices, VERTEX_DTYPE),
            _view(indices.data_address(), n_indices, np.dtype("<u4")),
            spans, white_uv, self.min_untextured_area)
        current = -1
        for start, n, plain, index in zip(first.tolist(), count.tolist(), untextured.tolist(),
                                          command_of.tolist(), strict=True):
            if index != current:
                current = index
                command = commands[index]
                # The clip rectangle in framebuffer pixels, y flipped for GL (origin
                # bottom-left).
                x0 = (command.clip_rect.x - origin[0]) * scale[0]
                y0 = (command.clip_rect.y - origin[1]) * scale[1]
                x1 = (command.clip_rect.z - origin[0]) * scale[0]
                y1 = (command.clip_rect.w - origin[1]) * scale[1]
                visible = x1 > x0 and y1 > y0
                if not visible:
                    continue
                framebuffer.scissor = (int(x0), int(height - y1), int(x1 - x0), int(y1 - y0))
                texture = self.textures.get(command.get_tex_id())
                if texture is None:
                    raise RuntimeError(f"ImGui drew with texture id {command.get_tex_id()}, "
                                       "which this renderer did not create")
                texture.use(0)
            if visible:
                vao = untextured_vao if plain else textured_vao
                vao.render(moderngl.TRIANGLES, vertices=n, first=start)
                self.draw_calls["untextured" if plain else "textured"] += 1

    def _vertex_arrays(self) -> tuple[moderngl.VertexArray, moderngl.VertexArray]:
        generation = (self._vertices.generation, self._indices.generation)
        if self._vao is None or self._vao_generation != generation:
            for vao in (self._vao, self._untextured_vao):
                if vao is not None:
                    vao.release()
            self._vao, self._untextured_vao = (
                self.ctx.vertex_array(
                    program,
                    [(self._vertices.buffer, layout, *names)],
                    index_buffer=self._indices.buffer,
                    index_element_size=imgui.INDEX_SIZE,
                )
                for program, layout, names in (
                    (self.program, _VERTEX_FORMAT, _VERTEX_ATTRIBUTES),
                    (self.untextured_program, _UNTEXTURED_FORMAT, _UNTEXTURED_ATTRIBUTES),
                )
            )
            self._vao_generation = generation
        return self._vao, self._untextured_vao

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
        for obj in (self._vao, self._untextured_vao, self._vertices.buffer,
                    self._indices.buffer, self.program, self.untextured_program):
            if obj is not None:
                obj.release()
        self._vao = self._untextured_vao = None
