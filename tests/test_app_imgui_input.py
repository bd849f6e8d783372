"""Window events reach ImGui: clicks press buttons, keys and modifiers, text, wheel, focus.

No window and no GL: a bare ImGui context is fed synthetic events and stepped with
``new_frame``/``render`` (its textures are never drawn, so none are uploaded).
"""

from collections.abc import Callable

import pytest

# isort: off
# imgui_bundle before glfw: it points glfw at its own GLFW library (docs/GL-NOTES.md).
from imgui_bundle import imgui
import glfw
# isort: on

from aquarium.app.events import Char, Focus, Key, PointerButton, PointerMove, Wheel
from aquarium.app.imgui_input import GLFW_TO_IMGUI_KEY, ImGuiInput

PANEL_POS, PANEL_SIZE = (20.0, 20.0), (200.0, 120.0)
BUTTON_POS, BUTTON_SIZE = (30.0, 60.0), (100.0, 30.0)  # screen pixels, below the title bar
INSIDE = (80.0, 75.0)  # the button's centre
OUTSIDE = (300.0, 250.0)  # neither panel nor button
LEFT = glfw.MOUSE_BUTTON_LEFT


@pytest.fixture
def feeder():
    context = imgui.create_context()
    io = imgui.get_io()
    io.set_ini_filename("")
    # Declares that a renderer handles textures, so new_frame needs no uploaded font atlas.
    io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
    feeder = ImGuiInput(io)
    feeder.set_display((400, 300), (400, 300), 1 / 60)
    yield feeder
    imgui.destroy_context(context)


def run_frame(feeder: ImGuiInput, events=(), widgets: Callable[[], object] | None = None):
    """One ImGui frame with the panel; returns what ``widgets`` returned (default: whether the
    button was clicked)."""
    feeder.feed(events)
    imgui.new_frame()
    imgui.set_next_window_pos(PANEL_POS)
    imgui.set_next_window_size(PANEL_SIZE)
    imgui.begin("Panel")
    if widgets is None:
        imgui.set_cursor_screen_pos(BUTTON_POS)
        result = imgui.button("Press", BUTTON_SIZE)
    else:
        result = widgets()
    imgui.end()
    imgui.render()
    return result


def click(x, y, mods=0):
    return [PointerMove(x, y), PointerButton(LEFT, True, mods, x, y),
            PointerButton(LEFT, False, mods, x, y)]


def test_a_click_delivered_in_one_batch_presses_the_button_once(feeder):
    run_frame(feeder)  # the panel exists before the pointer arrives
    clicks = [run_frame(feeder, click(*INSIDE) if frame == 0 else ()) for frame in range(6)]
    assert sum(clicks) == 1


def test_a_click_outside_the_button_presses_nothing(feeder):
    run_frame(feeder)
    outside_button = (BUTTON_POS[0] + BUTTON_SIZE[0] + 20, INSIDE[1])  # in the panel still
    assert not any(run_frame(feeder, click(*outside_button) if f == 0 else ()) for f in range(6))
    assert not any(run_frame(feeder, click(*OUTSIDE) if f == 0 else ()) for f in range(6))


def test_the_panel_captures_the_mouse_only_where_it_is(feeder):
    run_frame(feeder)
    run_frame(feeder, [PointerMove(*INSIDE)])
    assert feeder.io.want_capture_mouse
    assert feeder.io.mouse_pos.x == INSIDE[0] and feeder.io.mouse_pos.y == INSIDE[1]
    run_frame(feeder, [PointerMove(*OUTSIDE)])
    assert not feeder.io.want_capture_mouse


def test_a_held_button_and_release_reach_imgui_in_order(feeder):
    run_frame(feeder, [PointerMove(*OUTSIDE)])
    run_frame(feeder, [PointerButton(glfw.MOUSE_BUTTON_RIGHT, True, 0, *OUTSIDE)])
    assert feeder.io.mouse_down[1]
    run_frame(feeder, [PointerButton(glfw.MOUSE_BUTTON_RIGHT, False, 0, *OUTSIDE)])
    assert not feeder.io.mouse_down[1]


def test_the_ctrl_key_alone_sets_imgui_ctrl_despite_x11_reporting_no_modifier(feeder):
    # X11 sends the press of Left Ctrl with mods = 0 (the state before the press).
    run_frame(feeder, [Key(glfw.KEY_LEFT_CONTROL, True, False, 0)])
    assert feeder.io.key_ctrl and imgui.is_key_down(imgui.Key.left_ctrl)
    run_frame(feeder, [Key(glfw.KEY_LEFT_CONTROL, False, False, glfw.MOD_CONTROL)])
    assert not feeder.io.key_ctrl


def test_modifiers_travel_with_pointer_and_wheel_events(feeder):
    run_frame(feeder, [Wheel(0, 1, glfw.MOD_SHIFT | glfw.MOD_ALT, *OUTSIDE)])
    assert feeder.io.key_shift and feeder.io.key_alt and not feeder.io.key_ctrl
    run_frame(feeder, [PointerMove(*OUTSIDE), PointerButton(LEFT, False, glfw.MOD_SUPER, *OUTSIDE)])
    assert feeder.io.key_super and not feeder.io.key_shift


@pytest.mark.parametrize(
    ("glfw_key", "imgui_key"),
    [(glfw.KEY_ESCAPE, imgui.Key.escape), (glfw.KEY_A, imgui.Key.a), (glfw.KEY_Z, imgui.Key.z),
     (glfw.KEY_0, imgui.Key._0), (glfw.KEY_KP_7, imgui.Key.keypad7), (glfw.KEY_F12, imgui.Key.f12),
     (glfw.KEY_PERIOD, imgui.Key.period), (glfw.KEY_SPACE, imgui.Key.space),
     (glfw.KEY_BACKSPACE, imgui.Key.backspace), (glfw.KEY_LEFT, imgui.Key.left_arrow)],
)
def test_keys_reach_imgui_under_their_own_names(feeder, glfw_key, imgui_key):
    pressed = run_frame(feeder, [Key(glfw_key, True, False, 0)],
                        lambda: imgui.is_key_pressed(imgui_key, repeat=False))
    assert pressed
    run_frame(feeder, [Key(glfw_key, False, False, 0)])
    assert not imgui.is_key_down(imgui_key)


def test_the_key_table_is_one_to_one():
    assert len(set(GLFW_TO_IMGUI_KEY.values())) == len(GLFW_TO_IMGUI_KEY)
    # Every letter and digit, whose glfw codes are their ASCII codes.
    for char in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789":
        assert ord(char) in GLFW_TO_IMGUI_KEY


def test_typed_characters_land_in_a_focused_text_field(feeder):
    text = [""]

    def field():
        if imgui.is_window_appearing():
            imgui.set_keyboard_focus_here()
        _, text[0] = imgui.input_text("name", text[0])

    run_frame(feeder, widgets=field)
    run_frame(feeder, widgets=field)  # the focus request takes effect a frame later
    for char in "koi":
        run_frame(feeder, [Char(ord(char))], field)
    run_frame(feeder, widgets=field)
    assert text[0] == "koi"
    assert feeder.io.want_capture_keyboard


def test_wheel_steps_reach_imgui(feeder):
    run_frame(feeder, [PointerMove(*OUTSIDE)])
    # ImGui clears the wheel at the end of each frame: read it inside the frame.
    wheel = run_frame(feeder, [Wheel(0.5, -2.0, 0, *OUTSIDE)],
                      lambda: (feeder.io.mouse_wheel_h, feeder.io.mouse_wheel))
    assert wheel == (0.5, -2.0)


def test_losing_focus_releases_held_keys(feeder):
    run_frame(feeder, [Key(glfw.KEY_A, True, False, 0)])
    assert imgui.is_key_down(imgui.Key.a)
    run_frame(feeder, [Focus(False)])
    assert not imgui.is_key_down(imgui.Key.a)


def test_repeats_are_left_to_imgui(feeder):
    presses = [run_frame(feeder, [Key(glfw.KEY_B, True, frame > 0, 0)],
                         lambda: imgui.is_key_pressed(imgui.Key.b, repeat=False))
               for frame in range(3)]
    assert presses == [True, False, False]


def test_display_size_scale_and_time_step(feeder):
    feeder.set_display((640, 360), (1280, 720), 0.02)
    io = feeder.io
    assert (io.display_size.x, io.display_size.y) == (640, 360)
    assert (io.display_framebuffer_scale.x, io.display_framebuffer_scale.y) == (2.0, 2.0)
    assert io.delta_time == pytest.approx(0.02)
    feeder.set_display((640, 360), (1280, 720), 0.0)  # two frames within the clock's tick
    assert io.delta_time > 0


def test_input_stays_pending_until_imgui_has_seen_all_of_it(feeder):
    # A move, press and release in one batch: the press waits a frame (held), and ImGui's
    # queue hands it the press and the release in frames of their own; a window that skips
    # ImGui's frames while nothing is pending must not skip these.
    run_frame(feeder)
    assert not feeder.pending
    clicked, frames = run_frame(feeder, click(*INSIDE)), 1
    while feeder.pending and frames < 10:
        clicked |= run_frame(feeder)
        frames += 1
    assert not feeder.pending
    assert clicked  # every event was seen: the button was pressed and released
    assert frames >= 3  # the move, the press and the release each took a frame
