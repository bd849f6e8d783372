"""The glfw window: a GL 3.3 core context, vsync, and callbacks that only record events.

The callbacks turn their arguments into :mod:`aquarium.app.events` records and queue them; the
frame flushes the queue and does the work (docs/GL-NOTES.md: ImGui's capture flags are only
current after ``new_frame``). Every way a window can fail to appear (no display, no GLFW, no
GL 3.3 context) is one :class:`~aquarium.errors.AquariumError` line that points to
``aquarium render``, raised before anything is drawn.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
from collections.abc import Iterator

# imgui-bundle carries GLFW 3.5.1 and points pyglfw at it when imported first; the same GLFW
# then serves the window and the UI (docs/GL-NOTES.md, Contexts).
import imgui_bundle  # noqa: F401  isort: skip
import glfw
import moderngl

from aquarium.app.events import (
    Char,
    EventQueue,
    Focus,
    Key,
    PointerButton,
    PointerMove,
    Resize,
    Wheel,
)
from aquarium.errors import AquariumError

GL_VERSION = (3, 3)
NO_WINDOW_HINT = "use `aquarium render` to draw pictures and videos without a window"
# Mesa's drivers, llvmpipe among them, can run the GL on a thread of their own (glthread):
# draw calls then return at once, and the driver's CPU work (on llvmpipe the vertex shading
# and triangle setup of every draw) runs beside Python's simulation and panel instead of
# before them (docs/GL-NOTES.md). Other drivers ignore the variable; a user's own value wins.
# Mesa says on stderr that the environment set an option unless MESA_DEBUG holds "silent".
GL_THREAD_VARIABLE = "mesa_glthread"
GL_THREAD_SETTINGS = {GL_THREAD_VARIABLE: "true", "MESA_DEBUG": "silent"}


@contextlib.contextmanager
def _gl_thread_asked() -> Iterator[None]:
    """Within the block (where the display's GL screen and the context are made, when Mesa
    reads its options) glthread is asked for, unless the user's environment says either way.
    The environment is as before afterwards: child processes and contexts made later on other
    displays (the offscreen EGL renderer's) do not inherit the setting."""
    if GL_THREAD_VARIABLE in os.environ:
        yield
        return
    added = {name: value for name, value in GL_THREAD_SETTINGS.items()
             if name not in os.environ}
    os.environ.update(added)
    try:
        yield
    finally:
        for name in added:
            del os.environ[name]


def _glfw_problem() -> str:
    code, description = glfw.get_error()
    text = description.decode(errors="replace") if isinstance(description, bytes) else description
    return text or (f"GLFW error {code}" if code else "unknown GLFW error")


class Window:
    """One window with a current moderngl context.

    Parameters
    ----------
    size : (width, height) window size in screen coordinates.
    title : the window title (tests find the window by it).
    vsync : swap interval 1 (the frame rate follows the display).
    visible : show the window (hidden windows still draw; used by nothing but tests).
    """

    def __init__(self, size: tuple[int, int], title: str = "Aquarium", *, vsync: bool = True,
                 visible: bool = True):
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise AquariumError(f"no display to open a window on (DISPLAY is not set); "
                                f"{NO_WINDOW_HINT}")
        glfw.ERROR_REPORTING = "ignore"  # failures are checked and reported below, in one line
        with _gl_thread_asked():
            if not glfw.init():
                raise AquariumError(f"cannot open a window: {_glfw_problem()}; "
                                    f"{NO_WINDOW_HINT}")
            glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, GL_VERSION[0])
            glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, GL_VERSION[1])
            glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
            glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
            glfw.window_hint(glfw.VISIBLE, visible)
            glfw.window_hint(glfw.DEPTH_BITS, 24)
            self.handle = glfw.create_window(int(size[0]), int(size[1]), title, None, None)
        if not self.handle:
            problem = _glfw_problem()
            glfw.terminate()
            raise AquariumError(f"cannot create a window with an OpenGL {GL_VERSION[0]}."
                                f"{GL_VERSION[1]} core context ({problem}); {NO_WINDOW_HINT}")
        glfw.make_context_current(self.handle)
        glfw.swap_interval(1 if vsync else 0)
        self.ctx = moderngl.create_context()
        self._gl_flush = ctypes.CFUNCTYPE(None)(glfw.get_proc_address("glFlush"))
        if self.ctx.version_code < 100 * GL_VERSION[0] + 10 * GL_VERSION[1]:
            version = self.ctx.info.get("GL_VERSION", self.ctx.version_code)
            self.close()
            raise AquariumError(f"OpenGL {version} is older than 3.3; {NO_WINDOW_HINT}")
        self.events = EventQueue()
        # Kept from glfw's size callbacks: asking glfw is a round trip to the X server
        # (XGetWindowAttributes), several times a frame.
        self._framebuffer_size = self._ask(glfw.get_framebuffer_size)
        self._window_size = self._ask(glfw.get_window_size)
        self._install_callbacks()

    # -- callbacks: record only ------------------------------------------------------------

    def _install_callbacks(self) -> None:
        h, submit = self.handle, self.events.submit
        glfw.set_cursor_pos_callback(h, lambda _w, x, y: submit(PointerMove(x, y)))
        glfw.set_mouse_button_callback(
            h, lambda _w, button, action, mods: submit(
                PointerButton(button, action == glfw.PRESS, mods, *glfw.get_cursor_pos(h))))
        glfw.set_scroll_callback(
            h, lambda _w, dx, dy: submit(Wheel(dx, dy, self._mods(), *glfw.get_cursor_pos(h))))
        glfw.set_key_callback(
            h, lambda _w, key, _scancode, action, mods: submit(
                Key(key, action != glfw.RELEASE, action == glfw.REPEAT, mods)))
        glfw.set_char_callback(h, lambda _w, codepoint: submit(Char(codepoint)))
        glfw.set_framebuffer_size_callback(h, self._on_framebuffer_size)
        glfw.set_window_size_callback(h, self._on_window_size)
        glfw.set_window_focus_callback(h, lambda _w, focused: submit(Focus(bool(focused))))

    def _on_framebuffer_size(self, _window, width: int, height: int) -> None:
        self._framebuffer_size = (int(width), int(height))
        self.events.submit(Resize(width, height))

    def _on_window_size(self, _window, width: int, height: int) -> None:
        self._window_size = (int(width), int(height))

    def _ask(self, query) -> tuple[int, int]:
        w, h = query(self.handle)
        return int(w), int(h)

    def _mods(self) -> int:
        """The modifier bits held now (glfw's scroll callback does not pass them)."""
        h, mods = self.handle, 0
        for bit, keys in ((glfw.MOD_CONTROL, (glfw.KEY_LEFT_CONTROL, glfw.KEY_RIGHT_CONTROL)),
                          (glfw.MOD_SHIFT, (glfw.KEY_LEFT_SHIFT, glfw.KEY_RIGHT_SHIFT)),
                          (glfw.MOD_ALT, (glfw.KEY_LEFT_ALT, glfw.KEY_RIGHT_ALT))):
            if any(glfw.get_key(h, k) == glfw.PRESS for k in keys):
                mods |= bit
        return mods

    # -- the loop's calls ------------------------------------------------------------------

    @property
    def framebuffer_size(self) -> tuple[int, int]:
        """(width, height) pixels, as of the last :meth:`poll`."""
        return self._framebuffer_size

    @property
    def window_size(self) -> tuple[int, int]:
        """(width, height) screen coordinates, as of the last :meth:`poll`."""
        return self._window_size

    @property
    def should_close(self) -> bool:
        return bool(glfw.window_should_close(self.handle))

    def request_close(self) -> None:
        glfw.set_window_should_close(self.handle, True)

    def poll(self) -> None:
        glfw.poll_events()

    def swap(self) -> None:
        glfw.swap_buffers(self.handle)

    def flush(self) -> None:
        """Hand the commands so far to the GL without waiting (``glFlush``; moderngl has
        none): a software rasteriser then draws them on its threads while Python goes on."""
        self._gl_flush()

    def close(self) -> None:
        if self.handle is not None:
            self.ctx.release()
            glfw.destroy_window(self.handle)
            self.handle = None
            glfw.terminate()
