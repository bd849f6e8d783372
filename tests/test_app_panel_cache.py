"""The panel cache on the EGL path, no window: its copy is the panel drawn live, pixel for
pixel; everything else ImGui draws stays live; it is redrawn when due and only then."""

import pytest

# isort: off
from imgui_bundle import imgui
# isort: on

from aquarium.app.panel import PANEL_TITLE
from aquarium.app.panel_cache import REFRESH_S, PanelCache, split_panel_lists
from aquarium.render.context import RenderTarget
from aquarium.render.present_pass import PresentPass

SIZE = (320, 240)
PANEL_WIDTH = 120  # display pixels, the panel docked at the left edge, full height
CLEAR = (0.3, 0.5, 0.2)


@pytest.fixture
def target(ctx):
    target = RenderTarget(ctx, SIZE)
    yield target
    target.release()


@pytest.fixture
def cache(ctx, ui):
    present = PresentPass(ctx)
    cache = PanelCache(ctx, ui, present)
    yield cache
    cache.release()
    present.release()


def frame(label="fish 12"):
    """A docked panel like the app's (text, a button, a slider), a second window over the
    scene, and a label on the foreground list."""
    io = imgui.get_io()
    io.display_size = SIZE
    imgui.new_frame()
    imgui.set_next_window_pos((0, 0))
    imgui.set_next_window_size((PANEL_WIDTH, SIZE[1]))
    imgui.push_style_var(imgui.StyleVar_.window_border_size, 0.0)
    imgui.begin(PANEL_TITLE, None, imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize)
    imgui.pop_style_var()
    imgui.text(label)
    imgui.button("Screenshot")
    imgui.slider_float("scale", 1.5, 0.0, 4.0)
    imgui.end()
    imgui.set_next_window_pos((180, 40))
    imgui.set_next_window_size((100, 60))
    imgui.begin("Other")
    imgui.text("over the scene")
    imgui.end()
    imgui.get_foreground_draw_list().add_text((200, 200), 0xFFFFFFFF, "3")
    imgui.render()
    return imgui.get_draw_data()


def test_the_panel_lists_are_split_from_the_rest(ui):
    panel, rest = split_panel_lists(frame())
    assert [d._owner_name for d in panel] == [PANEL_TITLE]
    assert "Other" in [d._owner_name for d in rest] and len(rest) == 2  # and the foreground


def test_the_kept_panel_and_the_live_rest_are_the_frame_drawn_live(ctx, ui, cache, target):
    draw_data = frame()
    target.clear(CLEAR)
    ui.render(draw_data, target.framebuffer)
    live = target.read_rgb()

    panel, rest = split_panel_lists(draw_data)
    cache.redraw(draw_data, panel, SIZE, now=0.0, key=(SIZE, PANEL_WIDTH))
    target.clear(CLEAR)
    cache.draw(target.framebuffer, (0, 0, PANEL_WIDTH, SIZE[1]))
    ui.render(draw_data, target.framebuffer, rest)
    kept = target.read_rgb()
    assert (kept == live).all()
    # Not trivially: the panel, the other window and the label all drew something.
    background = (kept == (round(CLEAR[0] * 255), round(CLEAR[1] * 255), round(CLEAR[2] * 255)))
    assert not background.all(axis=2)[:, :PANEL_WIDTH].any()  # the panel is opaque
    assert not background.all(axis=2)[40:100, 180:280].all()
    assert not background.all(axis=2)[195:215, 195:215].all()


def test_the_copy_leaves_the_pixels_beside_the_panel_alone(ctx, ui, cache, target):
    draw_data = frame()
    panel, _ = split_panel_lists(draw_data)
    cache.redraw(draw_data, panel, SIZE, now=0.0, key=(SIZE, PANEL_WIDTH))
    target.clear(CLEAR)
    cache.draw(target.framebuffer, (0, 0, PANEL_WIDTH, SIZE[1]))
    image = target.read_rgb()
    clear = [round(c * 255) for c in CLEAR]
    assert (image[:, PANEL_WIDTH:] == clear).all()


def test_a_redraw_is_due_when_the_user_acts_the_frame_changes_or_time_passes(ui, cache):
    draw_data = frame()
    panel, _ = split_panel_lists(draw_data)
    key = (SIZE, PANEL_WIDTH)
    assert cache.due(5.0, acted=False, key=key)  # never drawn
    cache.redraw(draw_data, panel, SIZE, now=5.0, key=key)
    assert cache.redraws == 1
    assert not cache.due(5.0 + 0.5 * REFRESH_S, acted=False, key=key)
    assert cache.due(5.0 + 0.5 * REFRESH_S, acted=True, key=key)
    assert cache.due(5.0 + 0.5 * REFRESH_S, acted=False, key=((640, 480), PANEL_WIDTH))
    assert cache.due(5.0 + 1.5 * REFRESH_S, acted=False, key=key)
    cache.forget()
    assert cache.due(5.0, acted=False, key=key)


def test_a_kept_panel_shows_what_it_showed_until_redrawn(ctx, ui, cache, target):
    first = frame("fish 12")
    panel, _ = split_panel_lists(first)
    cache.redraw(first, panel, SIZE, now=0.0, key=(SIZE, PANEL_WIDTH))
    target.clear(CLEAR)
    cache.draw(target.framebuffer, (0, 0, PANEL_WIDTH, SIZE[1]))
    before = target.read_rgb()
    second = frame("fish 99")  # new text, not redrawn: the copy is the first frame's
    target.clear(CLEAR)
    cache.draw(target.framebuffer, (0, 0, PANEL_WIDTH, SIZE[1]))
    assert (target.read_rgb() == before).all()
    panel, _ = split_panel_lists(second)
    cache.redraw(second, panel, SIZE, now=1.0, key=(SIZE, PANEL_WIDTH))
    target.clear(CLEAR)
    cache.draw(target.framebuffer, (0, 0, PANEL_WIDTH, SIZE[1]))
    assert not (target.read_rgb() == before).all()
