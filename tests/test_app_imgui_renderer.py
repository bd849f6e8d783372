"""The moderngl ImGui renderer on the EGL path, no window: pixels read back land where ImGui
put them, nothing else is touched, textures follow ImGui 1.92's protocol, GL state survives."""

import math

import numpy as np
import pytest

# isort: off
from imgui_bundle import imgui
# isort: on

import moderngl

from aquarium.app.imgui_renderer import (
    MIN_UNTEXTURED_AREA,
    VERTEX_DTYPE,
    ImGuiRenderer,
    untextured_runs,
)
from aquarium.render.context import RenderTarget

SIZE = (320, 240)
CLEAR = (0.1, 0.1, 0.1)
CLEAR_BYTES = (26, 26, 26)  # round(0.1 * 255)
PANEL_POS, PANEL_SIZE = (40, 30), (200, 150)
PANEL_RGB = (0.2, 0.4, 0.6)
PANEL_BYTES = (51, 102, 153)
RED_RECT = ((60, 50), (100, 80))  # display pixels, [min, max)


def u32(rgba):
    return imgui.color_convert_float4_to_u32(rgba)


@pytest.fixture
def target(ctx):
    target = RenderTarget(ctx, SIZE, ids=True)
    yield target
    target.release()


def panel_frame(display=SIZE, scale=(1.0, 1.0), content=None):
    """One ImGui frame: an undecorated panel of PANEL_RGB with a red rectangle in it."""
    io = imgui.get_io()
    io.display_size = display
    io.display_framebuffer_scale = scale
    imgui.new_frame()
    imgui.set_next_window_pos(PANEL_POS)
    imgui.set_next_window_size(PANEL_SIZE)
    imgui.push_style_color(imgui.Col_.window_bg, (*PANEL_RGB, 1.0))
    imgui.push_style_var(imgui.StyleVar_.window_border_size, 0.0)
    imgui.begin("Panel", None, imgui.WindowFlags_.no_decoration)
    imgui.get_window_draw_list().add_rect_filled(*RED_RECT, u32((1, 0, 0, 1)))
    if content is not None:
        content(imgui.get_window_draw_list())
    imgui.end()
    imgui.pop_style_var()
    imgui.pop_style_color()
    imgui.render()
    return imgui.get_draw_data()


def draw(ui, target, draw_data):
    target.clear(CLEAR)
    ui.render(draw_data, target.framebuffer)
    return target.read_rgb()


def box(image, lo, hi):
    (x0, y0), (x1, y1) = lo, hi
    return image[y0:y1, x0:x1].reshape(-1, 3)


def test_the_panel_and_its_rectangle_land_where_imgui_put_them(ui, target):
    image = draw(ui, target, panel_frame())
    (px, py), (pw, ph) = PANEL_POS, PANEL_SIZE
    panel = np.zeros(image.shape[:2], dtype=bool)
    panel[py:py + ph, px:px + pw] = True
    red = np.zeros_like(panel)
    red[RED_RECT[0][1]:RED_RECT[1][1], RED_RECT[0][0]:RED_RECT[1][0]] = True
    assert (image[~panel] == CLEAR_BYTES).all()  # nothing outside the panel is touched
    assert (image[red] == (255, 0, 0)).all()
    assert (image[panel & ~red] == PANEL_BYTES).all()


def test_the_framebuffer_scale_maps_display_pixels_to_framebuffer_pixels(ui, target):
    # A display of half the framebuffer's size at scale 2 must fill the same pixels as
    # the full-size display at scale 1 (rectangles on even pixel edges).
    expected = draw(ui, target, panel_frame()).copy()
    imgui.get_io().display_size = (SIZE[0] / 2, SIZE[1] / 2)

    def halved():
        io = imgui.get_io()
        io.display_size = (SIZE[0] / 2, SIZE[1] / 2)
        io.display_framebuffer_scale = (2.0, 2.0)
        imgui.new_frame()
        imgui.set_next_window_pos((PANEL_POS[0] / 2, PANEL_POS[1] / 2))
        imgui.set_next_window_size((PANEL_SIZE[0] / 2, PANEL_SIZE[1] / 2))
        imgui.push_style_color(imgui.Col_.window_bg, (*PANEL_RGB, 1.0))
        imgui.push_style_var(imgui.StyleVar_.window_border_size, 0.0)
        imgui.begin("Panel", None, imgui.WindowFlags_.no_decoration)
        (x0, y0), (x1, y1) = RED_RECT
        imgui.get_window_draw_list().add_rect_filled((x0 / 2, y0 / 2), (x1 / 2, y1 / 2),
                                                     u32((1, 0, 0, 1)))
        imgui.end()
        imgui.pop_style_var()
        imgui.pop_style_color()
        imgui.render()
        return imgui.get_draw_data()

    assert np.array_equal(draw(ui, target, halved()), expected)


def test_clip_rectangles_become_scissor_boxes_flipped_for_gl(ui, target):
    clip = ((150, 100), (170, 130))  # display pixels, y down

    def clipped(draw_list):
        draw_list.push_clip_rect(*clip, True)
        draw_list.add_rect_filled((120, 60), (220, 170), u32((0, 1, 0, 1)))
        draw_list.pop_clip_rect()

    image = draw(ui, target, panel_frame(content=clipped))
    assert (box(image, *clip) == (0, 255, 0)).all()
    # Inside the large rectangle but outside the clip: the panel, untouched.
    assert (box(image, (120, 60), (220, 100)) == PANEL_BYTES).all()
    assert (box(image, (120, 130), (220, 170)) == PANEL_BYTES).all()
    assert (box(image, (120, 100), (150, 130)) == PANEL_BYTES).all()


def test_translucent_colours_blend_over_the_panel(ui, target):
    alpha = 0.5

    def veil(draw_list):
        draw_list.add_rect_filled((120, 100), (160, 140), u32((1, 1, 1, alpha)))

    image = draw(ui, target, panel_frame(content=veil))
    a = round(alpha * 255) / 255  # ImGui stores colours as bytes
    expected = a * 255 + (1 - a) * np.asarray(PANEL_BYTES)
    assert np.abs(box(image, (120, 100), (160, 140)) - expected).max() <= 1.0


def test_draw_lists_larger_than_the_first_buffers_are_drawn_whole(ui, target):
    # 40 x 30 cells of 4 vertices and 6 indices each: 4800 vertices (96 kB), past the renderer's
    # first 64 kB vertex buffer, in one draw list.
    lo, cell = (60, 50), 4

    def checker(draw_list):
        for row in range(30):
            for col in range(40):
                colour = (1, 1, 0, 1) if (row + col) % 2 else (0, 1, 1, 1)
                x, y = lo[0] + col * cell, lo[1] + row * cell
                draw_list.add_rect_filled((x, y), (x + cell, y + cell), u32(colour))

    data = panel_frame(content=checker)
    assert data.total_vtx_count * imgui.VERTEX_SIZE > 64 * 1024
    image = draw(ui, target, data)
    for row in range(30):
        for col in range(40):
            expected = (255, 255, 0) if (row + col) % 2 else (0, 255, 255)
            x, y = lo[0] + col * cell, lo[1] + row * cell
            assert (box(image, (x, y), (x + cell, y + cell)) == expected).all()


def test_ids_and_depth_are_not_written(ui, target, ctx):
    target.clear(CLEAR)
    marker = np.full(SIZE[::-1], 7, dtype=np.int32)
    target.ids.write(marker.tobytes())
    ui.render(panel_frame(), target.framebuffer)
    assert (target.read_ids() == 7).all()
    # Depth is still the cleared far plane: a probe at the far side of the range passes.
    depth = np.frombuffer(target.framebuffer.read(components=1, attachment=-1,
                                                   dtype="f4"), dtype=np.float32)
    assert (depth == 1.0).all()


def test_the_font_atlas_is_created_once_and_drawn_text_is_visible(ui, target):
    for _ in range(4):
        data = panel_frame()
        draw(ui, target, data)
    assert ui.texture_events.created == 1
    (atlas,) = list(data.textures)
    assert atlas.status == imgui.ImTextureStatus.ok and atlas.tex_id in ui.textures


def test_new_glyphs_update_the_atlas_and_the_gpu_copy_matches_imgui_pixels(ui, target):
    for size in (20.0, 26.0, 33.0):
        def text(draw_list, size=size):
            imgui.push_font(None, size)
            imgui.text("Koi 42")
            imgui.pop_font()

        data = panel_frame(content=text)
        image = draw(ui, target, data)
    assert ui.texture_events.updated >= 1
    (atlas,) = [t for t in data.textures if t.status == imgui.ImTextureStatus.ok]
    gpu = np.frombuffer(ui.textures[atlas.tex_id].read(), dtype=np.uint8)
    assert np.array_equal(gpu, atlas.get_pixels_array())
    # The text at the panel's top left shows white glyph pixels on the panel colour.
    assert (box(image, (48, 38), (200, 48)) > 230).all(axis=1).any()


def test_a_grown_atlas_replaces_the_texture_and_the_old_one_is_destroyed(ui, target):
    size = 14.0
    while ui.texture_events.created < 2 and size < 200:
        size += 3.0

        def text(draw_list, size=size):
            imgui.push_font(None, size)
            imgui.text("Koi 0123456789 ABCDEFGHIJ")
            imgui.pop_font()

        draw(ui, target, panel_frame(content=text))
    assert ui.texture_events.created == 2
    for _ in range(3):  # ImGui asks for the destruction once no frame uses the old one
        data = panel_frame()
        draw(ui, target, data)
    assert ui.texture_events.destroyed == 1
    live = {t.tex_id for t in data.textures if t.status == imgui.ImTextureStatus.ok}
    assert set(ui.textures) == live and len(live) == 1


def test_release_frees_every_texture_and_a_new_renderer_creates_them_again(ctx):
    context = imgui.create_context()
    imgui.get_io().set_ini_filename("")
    target = RenderTarget(ctx, SIZE)
    try:
        renderer = ImGuiRenderer(ctx)
        expected = draw(renderer, target, panel_frame()).copy()
        renderer.release()
        assert renderer.textures == {}
        assert renderer.texture_events.destroyed == renderer.texture_events.created == 1
        assert not imgui.get_io().backend_flags & imgui.BackendFlags_.renderer_has_textures
        # ImGui still holds the atlas pixels, so it asks the next renderer to create it anew.
        textures = list(imgui.get_platform_io().textures)
        assert [(t.tex_id, t.status) for t in textures] == [(0, imgui.ImTextureStatus.want_create)]
        second = ImGuiRenderer(ctx)
        assert np.array_equal(draw(second, target, panel_frame()), expected)
        assert second.texture_events.created == 1
        second.release()
    finally:
        target.release()
        imgui.destroy_context(context)


def probe_quad(ui, ctx, lo, hi, rgba, clockwise=False):
    """Draw a quad over display pixels [lo, hi) with the renderer's own program at depth 0.5
    (clip z = 0), coloured ``rgba`` bytes, counter-clockwise on screen unless ``clockwise``."""
    (x0, y0), (x1, y1) = lo, hi
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]  # display y down: this is clockwise
    if not clockwise:
        corners = corners[::-1]
    vertex = np.dtype([("pos", "<f4", 2), ("uv", "<f4", 2), ("col", "u1", 4)])
    quad = np.zeros(6, dtype=vertex)
    quad["pos"] = [corners[i] for i in (0, 1, 2, 0, 2, 3)]
    quad["col"] = rgba
    white = ctx.texture((1, 1), 4, bytes([255] * 4))
    buffer = ctx.buffer(quad.tobytes())
    vao = ctx.vertex_array(ui.program, [(buffer, "2f 2f 4f1", "in_position", "in_uv",
                                         "in_colour")])
    ui.program["u_display_pos"] = (0.0, 0.0)
    ui.program["u_display_size"] = SIZE
    white.use(0)
    vao.render(moderngl.TRIANGLES)
    for obj in (vao, buffer, white):
        obj.release()


def test_depth_test_culling_blending_viewport_and_scissor_are_as_before(ui, target, ctx):
    target.clear(CLEAR)
    ctx.enable_only(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    target.framebuffer.viewport = (0, 0, *SIZE)
    target.framebuffer.scissor = None
    target.use()
    ui.render(panel_frame(), target.framebuffer)
    assert ctx.fbo is target.framebuffer
    assert target.framebuffer.viewport == (0, 0, *SIZE)
    assert target.framebuffer.scissor == (0, 0, *SIZE)
    # Probes outside the panel (x >= 250): culling on, blending off, depth test on.
    probe_quad(ui, ctx, (250, 10), (300, 60), (0, 0, 255, 255), clockwise=True)  # culled
    probe_quad(ui, ctx, (250, 100), (300, 150), (255, 0, 0, 128))  # unblended red
    probe_quad(ui, ctx, (250, 100), (300, 150), (0, 255, 0, 255))  # same depth: fails LESS
    ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    image = target.read_rgb()
    assert (box(image, (250, 10), (300, 60)) == CLEAR_BYTES).all()
    assert (box(image, (250, 100), (300, 150)) == (255, 0, 0)).all()


def test_an_empty_frame_draws_nothing(ui, target):
    imgui.get_io().display_size = SIZE
    imgui.new_frame()
    imgui.render()
    image = draw(ui, target, imgui.get_draw_data())
    assert (image == CLEAR_BYTES).all()


# -- untextured runs ---------------------------------------------------------------------------

WHITE = (0.25, 0.5)  # a made-up white-pixel uv


def quad(x0, y0, x1, y1, uv):
    """4 vertices of an axis-aligned quad and its 6 indices (relative to them)."""
    vertices = np.zeros(4, dtype=VERTEX_DTYPE)
    vertices["pos"] = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    vertices["uv"] = uv
    return vertices, np.array([0, 1, 2, 0, 2, 3], dtype=np.uint32)


def draw_list_of(*quads):
    """One draw list from (x0, y0, x1, y1, uv) quads: vertices and indices in that order."""
    vertices, indices = [], []
    for n, spec in enumerate(quads):
        v, i = quad(*spec)
        vertices.append(v)
        indices.append(i + 4 * n)
    return np.concatenate(vertices), np.concatenate(indices)


BIG, SMALL = 200.0, 10.0  # sides: BIG² is above MIN_UNTEXTURED_AREA, SMALL² below
GLYPH_UV = (0.7, 0.1)


def test_large_untextured_runs_are_marked_in_order_and_the_rest_merged():
    vertices, indices = draw_list_of(
        (0, 0, BIG, BIG, WHITE),  # window background: one large untextured run
        (5, 5, 12, 14, GLYPH_UV),  # a glyph
        (20, 20, 20 + SMALL, 20 + SMALL, WHITE),  # a small frame: not worth a draw
        (25, 5, 32, 14, GLYPH_UV),
        (0, 0, BIG, BIG / 2, WHITE),  # another large one, last
    )
    assert BIG * BIG / 2 >= MIN_UNTEXTURED_AREA > SMALL * SMALL
    first, count, untextured, command = untextured_runs(
        vertices, indices, np.array([(0, len(indices))]), WHITE)
    assert first.tolist() == [0, 6, 24]
    assert count.tolist() == [6, 18, 6]
    assert untextured.tolist() == [True, False, True]
    assert command.tolist() == [0, 0, 0]


def test_runs_stop_at_command_boundaries_and_other_textures_stay_textured():
    vertices, indices = draw_list_of(
        (0, 0, BIG, BIG, WHITE), (0, 0, BIG, BIG, WHITE),  # command 0: two big quads
        (0, 0, BIG, BIG, WHITE),  # command 1
        (0, 0, BIG, BIG, WHITE),  # command 2: drawn with a user texture (negative count)
    )
    spans = np.array([(0, 12), (12, 6), (18, -6)])
    first, count, untextured, command = untextured_runs(vertices, indices, spans, WHITE)
    assert first.tolist() == [0, 12, 18] and count.tolist() == [12, 6, 6]
    assert untextured.tolist() == [True, True, False]
    assert command.tolist() == [0, 1, 2]


def test_runs_cover_every_index_once_in_order(rng):
    specs = []
    for _ in range(60):
        x, y = rng.uniform(0, 300, 2)
        side = rng.choice([SMALL, BIG])
        specs.append((x, y, x + side, y + side, WHITE if rng.random() < 0.5 else GLYPH_UV))
    vertices, indices = draw_list_of(*specs)
    cuts = np.sort(rng.choice(np.arange(1, 60), 5, replace=False)) * 6
    bounds = np.concatenate([[0], cuts, [len(indices)]])
    spans = np.stack([bounds[:-1], np.diff(bounds)], axis=1)
    first, count, untextured, command = untextured_runs(vertices, indices, spans, WHITE)
    covered = [np.arange(f, f + n) for f, n in zip(first, count, strict=True)]
    assert np.array_equal(np.concatenate(covered), np.arange(len(indices)))
    assert (np.diff(command) >= 0).all()
    for f, n, plain in zip(first, count, untextured, strict=True):
        if plain:  # every vertex of a marked run is at the white pixel
            assert (vertices["uv"][indices[f:f + n]] == WHITE).all()


def test_an_infinite_threshold_draws_each_command_whole():
    vertices, indices = draw_list_of((0, 0, BIG, BIG, WHITE), (0, 0, 5, 5, GLYPH_UV))
    first, count, untextured, command = untextured_runs(
        vertices, indices, np.array([(0, 6), (6, 6)]), WHITE, min_area=math.inf)
    assert first.tolist() == [0, 6] and count.tolist() == [6, 6]
    assert not untextured.any() and command.tolist() == [0, 1]


def test_drawing_large_untextured_runs_apart_changes_no_pixel(ui, target):
    # A panel with a big background, text, widgets and a plot of anti-aliased lines.
    def content(draw_list):
        imgui.text("Koi 0123456789")
        imgui.button("Screenshot (P)")
        points = [imgui.ImVec2(60.0 + 3 * k, 120.0 + 20 * math.sin(k / 4)) for k in range(50)]
        draw_list.add_polyline(points, u32((1, 1, 0, 1)), 1.5, 0)
        draw_list.add_rect_filled((150, 40), (230, 170), u32((0.3, 0.9, 0.3, 0.6)))

    data = panel_frame(content=content)
    ui.min_untextured_area = math.inf
    expected = draw(ui, target, data).copy()
    assert ui.draw_calls["untextured"] == 0
    ui.min_untextured_area = MIN_UNTEXTURED_AREA
    assert np.array_equal(draw(ui, target, data), expected)
    assert ui.draw_calls["untextured"] >= 1  # the panel's background at least
