"""The window's input events, fed to Dear ImGui's io once a frame.

:class:`ImGuiInput` forwards the events a frame flushed from the
:class:`~aquarium.app.events.EventQueue` (pointer, buttons, wheel, keys with their modifiers,
typed characters, focus) and sets the display size, framebuffer scale and time step; call it
before ``imgui.new_frame()``. The caller then reads ``io.want_capture_mouse`` /
``want_capture_keyboard`` (current only after ``new_frame``, docs/GL-NOTES.md) to decide which of
the same events also reach the scene.

ImGui only counts a press on a widget that was already under the pointer when the frame began.
A batch that moves the pointer and presses in one frame (xdotool's ``mousemove … click``, a fast
flick) would therefore press nothing, so a press that follows a pointer move within one batch is
held, with every event after it, until the next frame: the widget is hovered in this frame and
clicked in the next, one frame later.
"""

from __future__ import annotations

from collections.abc import Iterable

# isort: off
# imgui_bundle first: it points the glfw package at its own GLFW build (docs/GL-NOTES.md).
from imgui_bundle import imgui
import glfw
# isort: on

from aquarium.app.events import Char, Event, Focus, Key, PointerButton, PointerMove, Resize, Wheel

_NAMED_KEYS = {
    "TAB": "tab", "BACKSPACE": "backspace", "ENTER": "enter", "ESCAPE": "escape",
    "INSERT": "insert", "DELETE": "delete", "SPACE": "space",
    "LEFT": "left_arrow", "RIGHT": "right_arrow", "UP": "up_arrow", "DOWN": "down_arrow",
    "PAGE_UP": "page_up", "PAGE_DOWN": "page_down", "HOME": "home", "END": "end",
    "KP_ENTER": "keypad_enter", "KP_DECIMAL": "keypad_decimal", "KP_DIVIDE": "keypad_divide",
    "KP_MULTIPLY": "keypad_multiply", "KP_SUBTRACT": "keypad_subtract", "KP_ADD": "keypad_add",
    "KP_EQUAL": "keypad_equal",
    "LEFT_CONTROL": "left_ctrl", "RIGHT_CONTROL": "right_ctrl",
    "LEFT_SHIFT": "left_shift", "RIGHT_SHIFT": "right_shift",
    "LEFT_ALT": "left_alt", "RIGHT_ALT": "right_alt",
    "LEFT_SUPER": "left_super", "RIGHT_SUPER": "right_super",
    "APOSTROPHE": "apostrophe", "COMMA": "comma", "MINUS": "minus", "PERIOD": "period",
    "SLASH": "slash", "SEMICOLON": "semicolon", "EQUAL": "equal",
    "LEFT_BRACKET": "left_bracket", "BACKSLASH": "backslash", "RIGHT_BRACKET": "right_bracket",
    "GRAVE_ACCENT": "grave_accent", "WORLD_1": "oem102",
    "CAPS_LOCK": "caps_lock", "SCROLL_LOCK": "scroll_lock", "NUM_LOCK": "num_lock",
    "PRINT_SCREEN": "print_screen", "PAUSE": "pause", "MENU": "menu",
}
_NAMED_KEYS |= {chr(c): chr(c).lower() for c in range(ord("A"), ord("Z") + 1)}
_NAMED_KEYS |= {str(d): f"_{d}" for d in range(10)}
_NAMED_KEYS |= {f"KP_{d}": f"keypad{d}" for d in range(10)}
_NAMED_KEYS |= {f"F{n}": f"f{n}" for n in range(1, 25)}

#: glfw key code -> imgui.Key (keys ImGui has no name for are not forwarded).
GLFW_TO_IMGUI_KEY: dict[int, imgui.Key] = {
    getattr(glfw, f"KEY_{name}"): getattr(imgui.Key, key) for name, key in _NAMED_KEYS.items()
}

#: glfw modifier bit -> ImGui's modifier key.
_MODIFIERS = (
    (glfw.MOD_CONTROL, imgui.Key.mod_ctrl),
    (glfw.MOD_SHIFT, imgui.Key.mod_shift),
    (glfw.MOD_ALT, imgui.Key.mod_alt),
    (glfw.MOD_SUPER, imgui.Key.mod_super),
)

#: The modifier bit a modifier key itself stands for.
_MODIFIER_OF_KEY = {
    glfw.KEY_LEFT_CONTROL: glfw.MOD_CONTROL, glfw.KEY_RIGHT_CONTROL: glfw.MOD_CONTROL,
    glfw.KEY_LEFT_SHIFT: glfw.MOD_SHIFT, glfw.KEY_RIGHT_SHIFT: glfw.MOD_SHIFT,
    glfw.KEY_LEFT_ALT: glfw.MOD_ALT, glfw.KEY_RIGHT_ALT: glfw.MOD_ALT,
    glfw.KEY_LEFT_SUPER: glfw.MOD_SUPER, glfw.KEY_RIGHT_SUPER: glfw.MOD_SUPER,
}

# ImGui's button indices: 0 left, 1 right, 2 middle, 3-4 extra, as glfw's.
_IMGUI_MOUSE_BUTTONS = 5

# The smallest time step ImGui accepts (it asserts delta_time > 0).
_MIN_DELTA_TIME = 1e-6


def modifiers_of_key_event(event: Key) -> int:
    """The modifier bits held *after* ``event``.

    X11 reports the modifiers as they were before a modifier key went down or up (glfw issue
    1630), so pressing Ctrl alone would arrive without the Ctrl bit; the key's own bit is set or
    cleared here.
    """
    bit = _MODIFIER_OF_KEY.get(event.key, 0)
    return (event.mods | bit) if event.pressed else (event.mods & ~bit)


class ImGuiInput:
    """Feeds events to the io of the current ImGui context.

    Parameters
    ----------
    io : the ``imgui.IO`` to feed; default the current context's.
    """

    def __init__(self, io: imgui.IO | None = None):
        self.io = io if io is not None else imgui.get_io()
        self._held: list[Event] = []
        self._pointer: tuple[float, float] | None = None

    @property
    def pending(self) -> bool:
        """Input ImGui has yet to see: events held for the next frame (see :meth:`feed`), or
        left in ImGui's own queue, which hands one button change to each frame (its input
        trickling), so a press and release fed together take two frames."""
        return bool(self._held) or imgui.get_current_context().input_events_queue.size() > 0

    def set_display(
        self,
        window_size: tuple[int, int],
        framebuffer_size: tuple[int, int],
        delta_time: float,
    ) -> None:
        """Set ImGui's display to the window's size (window pixels, the events' coordinates),
        its framebuffer scale (framebuffer pixels per window pixel, 1 except on high-DPI
        screens) and the time since the last frame in seconds."""
        width, height = window_size
        self.io.display_size = (float(width), float(height))
        if width > 0 and height > 0:
            self.io.display_framebuffer_scale = (
                framebuffer_size[0] / width,
                framebuffer_size[1] / height,
            )
        self.io.delta_time = max(float(delta_time), _MIN_DELTA_TIME)

    def feed(self, events: Iterable[Event]) -> None:
        """Forward ``events`` (oldest first) to ImGui, after any held from the last frame.

        A button press after a pointer move in the same call is held for the next call, with
        everything after it (see the module docstring).
        """
        pending = [*self._held, *events]
        self._held = []
        moved = False
        for index, event in enumerate(pending):
            if isinstance(event, PointerButton):
                if event.pressed and (moved or self._pointer != (event.x, event.y)):
                    self._move(event.x, event.y)
                    self._held = pending[index:]
                    return
                moved = self._move(event.x, event.y) or moved
                self._modifiers(event.mods)
                if event.button < _IMGUI_MOUSE_BUTTONS:
                    self.io.add_mouse_button_event(event.button, event.pressed)
            elif isinstance(event, PointerMove):
                moved = self._move(event.x, event.y) or moved
            elif isinstance(event, Wheel):
                moved = self._move(event.x, event.y) or moved
                self._modifiers(event.mods)
                self.io.add_mouse_wheel_event(float(event.dx), float(event.dy))
            elif isinstance(event, Key):
                self._key(event)
            elif isinstance(event, Char):
                self.io.add_input_character(event.codepoint)
            elif isinstance(event, Focus):
                self.io.add_focus_event(event.focused)
            elif isinstance(event, Resize):
                pass  # sizes come through set_display, from the window itself

    def _move(self, x: float, y: float) -> bool:
        """Send the pointer position if it changed; whether it did."""
        if self._pointer == (x, y):
            return False
        self._pointer = (x, y)
        self.io.add_mouse_pos_event(float(x), float(y))
        return True

    def _modifiers(self, mods: int) -> None:
        # ImGui drops repeated identical key events, so sending all four every time is cheap.
        for bit, key in _MODIFIERS:
            self.io.add_key_event(key, bool(mods & bit))

    def _key(self, event: Key) -> None:
        if event.repeat:
            return  # ImGui makes its own repeats from how long a key is held
        self._modifiers(modifiers_of_key_event(event))
        key = GLFW_TO_IMGUI_KEY.get(event.key)
        if key is not None:
            self.io.add_key_event(key, event.pressed)
