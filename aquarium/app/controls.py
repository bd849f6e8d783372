"""Mouse and keys in the 3D view: what the events ImGui did not take do.

- Left button: a press and release within ``CLICK_SLOP_PX`` is a click (select the fish under
  it; on water, with a fish selected, place a control point on the placement plane); a press
  that moves further orbits the camera (pans in the top and front views).
- Right or middle drag pans; the wheel zooms; Ctrl+wheel moves the placement plane.
- Keys: Space pause, ``.`` step, ``R`` reset the camera, ``1``/``2``/``3`` perspective, top,
  front, ``Esc`` deselect, ``Backspace`` remove the selected fish's last point, ``P``
  screenshot, ``V`` start/stop recording.

Event coordinates are window pixels; the camera, picking and placement use framebuffer pixels
(they differ on high-DPI screens), converted here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import glfw
import numpy as np

from aquarium.app.camera_control import VIEWS
from aquarium.app.events import Event, Key, PointerButton, PointerMove, Wheel
from aquarium.app.panel import Command
from aquarium.app.placement import PlacementPlane, refusal
from aquarium.errors import AquariumError

if TYPE_CHECKING:
    from aquarium.app.aquarium_app import AquariumApp

CLICK_SLOP_PX = 4.0  # a left press that moves less than this is a click, not an orbit
PLANE_STEP_M = 0.01  # Ctrl+wheel moves the placement plane this far per notch

VIEW_KEYS = {glfw.KEY_1: VIEWS[0], glfw.KEY_2: VIEWS[1], glfw.KEY_3: VIEWS[2]}
COMMAND_KEYS = {glfw.KEY_P: Command("screenshot"), glfw.KEY_V: Command("record"),
                glfw.KEY_R: Command("reset_camera")}


class Controls:
    """Routes the frame's events to the app's camera, selection and placement."""

    def __init__(self, app: AquariumApp):
        self.app = app
        self._press: tuple[float, float] | None = None  # a left press not yet a drag

    def _to_framebuffer(self, x: float, y: float) -> tuple[float, float]:
        window, framebuffer = self.app.window.window_size, self.app.window.framebuffer_size
        sx = framebuffer[0] / window[0] if window[0] else 1.0
        sy = framebuffer[1] / window[1] if window[1] else 1.0
        return x * sx, y * sy

    def handle(self, events: list[Event], mouse_taken: bool, keyboard_taken: bool) -> None:
        """Act on ``events``; those ImGui takes (``want_capture_*`` after ``new_frame``)
        never reach the scene, except the release that ends a drag the scene started."""
        camera = self.app.camera
        for event in events:
            if isinstance(event, PointerMove):
                self._move(event.x, event.y)
            elif isinstance(event, PointerButton):
                if event.pressed:
                    if mouse_taken:
                        continue
                    if event.button == glfw.MOUSE_BUTTON_LEFT:
                        self._press = (event.x, event.y)
                    elif event.button in (glfw.MOUSE_BUTTON_RIGHT, glfw.MOUSE_BUTTON_MIDDLE):
                        camera.begin_drag("pan", *self._to_framebuffer(event.x, event.y))
                else:
                    if camera.dragging:
                        camera.end_drag()
                    elif event.button == glfw.MOUSE_BUTTON_LEFT and self._press is not None:
                        self.click(*self._to_framebuffer(event.x, event.y))
                    self._press = None
            elif isinstance(event, Wheel) and not mouse_taken:
                self._wheel(event)
            elif isinstance(event, Key) and event.pressed and not keyboard_taken:
                self._key(event)

    def _move(self, x: float, y: float) -> None:
        camera = self.app.camera
        size = self.app.window.framebuffer_size
        if self._press is not None and not camera.dragging:
            if np.hypot(x - self._press[0], y - self._press[1]) > CLICK_SLOP_PX:
                camera.begin_drag("orbit", *self._to_framebuffer(*self._press))
                self._press = None
        if camera.dragging:
            camera.drag_to(*self._to_framebuffer(x, y), size)

    def _wheel(self, event: Wheel) -> None:
        ui = self.app.ui
        if event.mods & glfw.MOD_CONTROL:
            if ui.selected is None:
                return
            lower, upper = self.app.sim.swimmable(ui.selected)
            if self.app.camera.mode == "front":
                ui.plane_z = float(np.clip(ui.plane_z + PLANE_STEP_M * event.dy, lower[2],
                                           upper[2]))
            else:
                ui.plane_y = float(np.clip(ui.plane_y + PLANE_STEP_M * event.dy, lower[1],
                                           upper[1]))
            return
        x, y = self._to_framebuffer(event.x, event.y)
        self.app.camera.zoom_by(event.dy, x, y, self.app.window.framebuffer_size)

    def _key(self, event: Key) -> None:
        app, key = self.app, event.key
        if event.repeat and key not in (glfw.KEY_PERIOD, glfw.KEY_BACKSPACE):
            return
        if key == glfw.KEY_SPACE:
            app.sim.clock.paused = not app.sim.clock.paused
        elif key == glfw.KEY_PERIOD:
            app.sim.clock.request_step()
        elif key in VIEW_KEYS:
            app.execute(Command("camera", VIEW_KEYS[key]))
        elif key in COMMAND_KEYS:
            app.execute(COMMAND_KEYS[key])
        elif key == glfw.KEY_ESCAPE:
            app.select(None)
        elif key == glfw.KEY_BACKSPACE and app.ui.selected is not None:
            app.sim.scheduler.remove_last_point(app.ui.selected)

    def click(self, x: float, y: float) -> None:
        """A click at framebuffer pixel (x, y): select a fish, or place a point for the
        selected one where the click's ray meets the placement plane."""
        app = self.app
        fish = app.fish_at((x, y))
        if fish is not None:
            app.select(fish)
            return
        selected = app.ui.selected
        if selected is None:
            app.ui.message = "Click a fish to select it, then click in the water to steer it."
            return
        camera = app.camera.camera(app.window.framebuffer_size)
        origin, direction = camera.ray((x, y))
        plane = PlacementPlane.for_view(app.camera.mode, app.ui.plane_y, app.ui.plane_z)
        point = plane.intersect(origin, direction)
        if point is None:
            app.ui.message = "point refused: the click's ray does not meet the placement plane"
            return
        lower, upper = app.sim.swimmable(selected)
        problem = refusal(point, lower, upper, scenery=len(app.sim.scheduler.keep_out) > 0)
        if problem is not None:
            app.ui.message = problem
            return
        try:
            app.sim.scheduler.queue_point(selected, point)
        except AquariumError as err:
            app.ui.message = f"point refused: {err}"
            return
        app.ui.message = (f"point {len(app.sim.scheduler.queued_points(selected))} at "
                          f"{point[0]:+.3f} {point[1]:+.3f} {point[2]:+.3f} m")
