"""Input events as small frozen records, and the queue the glfw callbacks fill.

The glfw callbacks only turn their arguments into one of these events and
:meth:`EventQueue.submit` it; the frame :meth:`~EventQueue.flush`-es the queue once, after
``poll_events`` and before drawing, and does all the work (GL included) there. ImGui's
``want_capture_mouse`` is only current after ``new_frame``, so events must wait for the frame
anyway (docs/GL-NOTES.md, ImGui).

Coordinates are window pixels as glfw's cursor position reports them: origin at the top-left
corner, x right, y down (on a high-DPI screen they differ from framebuffer pixels by the
framebuffer scale). ``button``, ``key`` and ``mods`` are glfw's own codes
(``glfw.MOUSE_BUTTON_LEFT``, ``glfw.KEY_A``, ``glfw.MOD_CONTROL`` bits, …).
"""

from __future__ import annotations

from dataclasses import dataclass, replace


@dataclass(frozen=True)
class PointerMove:
    """The cursor moved to (x, y) window pixels."""

    x: float
    y: float


@dataclass(frozen=True)
class PointerButton:
    """A mouse button went down (``pressed``) or up at (x, y) window pixels."""

    button: int
    pressed: bool
    mods: int
    x: float
    y: float


@dataclass(frozen=True)
class Wheel:
    """Scroll by (dx, dy) wheel steps (positive dy: away from the user) at (x, y)."""

    dx: float
    dy: float
    mods: int
    x: float
    y: float


@dataclass(frozen=True)
class Key:
    """A key went down (``pressed``), was repeated while held (``repeat``), or went up."""

    key: int
    pressed: bool
    repeat: bool
    mods: int


@dataclass(frozen=True)
class Char:
    """A Unicode character was typed (text input, after keyboard layout and modifiers)."""

    codepoint: int


@dataclass(frozen=True)
class Resize:
    """The framebuffer is now (width, height) pixels."""

    width: int
    height: int


@dataclass(frozen=True)
class Focus:
    """The window gained (``focused``) or lost the keyboard focus."""

    focused: bool


Event = PointerMove | PointerButton | Wheel | Key | Char | Resize | Focus


class EventQueue:
    """Events in arrival order, with runs compressed as they arrive.

    A run of consecutive :class:`PointerMove` events keeps only the last (the frame only needs
    where the cursor is now); consecutive :class:`Wheel` events with the same ``mods`` become one
    with the deltas summed and the latest position (a change of modifier starts a new event,
    since Ctrl+wheel and wheel mean different things). Any other event between two moves or two
    wheels ends the run, so the order of presses and moves is never changed.
    """

    def __init__(self) -> None:
        self._events: list[Event] = []

    def submit(self, event: Event) -> None:
        """Append ``event``, merging it into the last queued one as described above."""
        last = self._events[-1] if self._events else None
        if isinstance(event, PointerMove) and isinstance(last, PointerMove):
            self._events[-1] = event
        elif isinstance(event, Wheel) and isinstance(last, Wheel) and event.mods == last.mods:
            self._events[-1] = replace(event, dx=last.dx + event.dx, dy=last.dy + event.dy)
        else:
            self._events.append(event)

    def flush(self) -> list[Event]:
        """The queued events, oldest first; the queue is empty afterwards."""
        events, self._events = self._events, []
        return events

    def __len__(self) -> int:
        return len(self._events)
