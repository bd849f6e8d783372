"""The window's camera: orbit, pan and zoom of the perspective view, pan and zoom of the
orthographic top and front views, presets and reset.

Drags apply press-to-now deltas to the state saved when the drag began, so a drag never drifts
however many motion events it is cut into. At zoom 1 with no pan the top and front cameras are
exactly ``OrthoView.fit_tank`` for the framebuffer's size, the mapping ``aquarium render`` uses:
a pixel in the window means the same place as in a rendered PNG of that size.

No GL here: the controller only makes :class:`~aquarium.render.cameras.Camera` objects, so tests
drive it without a window.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from aquarium.render.cameras import Camera, OrbitCamera, OrthoCamera
from aquarium.tank import DEFAULT_TANK, Tank
from aquarium.views import OrthoView

VIEWS = ("perspective", "top", "front")
ORBIT_RADIANS_PER_PIXEL = 0.006
PITCH_LIMIT = math.radians(89.0)
ZOOM_PER_NOTCH = 1.12  # one wheel notch scales the view (or the orbit distance) by this
ZOOM_RANGE = (0.25, 12.0)  # orthographic zoom relative to the fitted view
DISTANCE_RANGE = (0.15, 8.0)  # perspective orbit distance, metres


@dataclass
class _Drag:
    action: str  # "orbit" or "pan"
    x: float
    y: float
    saved: dict


@dataclass
class CameraControl:
    """Camera state for one window. ``mode`` is one of :data:`VIEWS`.

    Perspective: an orbit (``yaw``, ``pitch`` rad, ``distance`` m about ``target`` (3,) m) that
    starts as ``OrbitCamera.fit_tank``. Orthographic: ``zoom`` (1 = the tank fitted) and
    ``pan`` (2,) metres in the view plane (x, z) for top, (x, y) for front, per view.

    ``inset_left`` is how many framebuffer pixels at the left an opaque panel covers: the
    perspective view is fitted to, and centred in, the rest (a lens shift, so nothing else
    about the view changes when the panel opens or closes). The top and front views keep the
    exact ``OrthoView.fit_tank`` mapping of the whole framebuffer.
    """

    tank: Tank = DEFAULT_TANK
    mode: str = "perspective"
    yaw: float = 0.0
    pitch: float = 0.0
    distance: float = 1.5
    target: np.ndarray = field(default_factory=lambda: np.zeros(3))
    zoom: dict = field(default_factory=lambda: {"top": 1.0, "front": 1.0})
    pan: dict = field(default_factory=lambda: {"top": np.zeros(2), "front": np.zeros(2)})
    inset_left: int = 0
    _fitted_for: tuple[int, int] | None = None
    _drag: _Drag | None = None

    def set_mode(self, mode: str) -> None:
        if mode not in VIEWS:
            raise ValueError(f"camera must be one of {VIEWS}, got {mode!r}")
        self.mode = mode
        self._drag = None

    def reset(self, size: tuple[int, int]) -> None:
        """Back to the fitted view of the current mode (``R``)."""
        if self.mode == "perspective":
            fitted = OrbitCamera.fit_tank(self._beside_inset(size), self.tank)
            self.yaw, self.pitch, self.distance = fitted.yaw, fitted.pitch, fitted.distance
            self.target = np.asarray(fitted.target, dtype=np.float64)
            self._fitted_for = tuple(size)
        else:
            self.zoom[self.mode] = 1.0
            self.pan[self.mode] = np.zeros(2)
        self._drag = None

    # -- cameras ---------------------------------------------------------------------------

    def view_key(self) -> tuple:
        """What the camera of a given framebuffer size depends on: equal keys, equal cameras
        (cheaper to compare each frame than building the camera)."""
        if self.mode == "perspective":
            return (self.mode, self.yaw, self.pitch, self.distance, tuple(self.target),
                    self.inset_left, self._fitted_for)
        return (self.mode, self.zoom[self.mode], tuple(self.pan[self.mode]))

    def camera(self, size: tuple[int, int]) -> Camera:
        """The camera for a framebuffer of ``size`` (width, height) pixels."""
        size = (int(size[0]), int(size[1]))
        if self.mode == "perspective":
            if self._fitted_for is None:
                self.reset(size)
            return OrbitCamera(size=size, target=tuple(self.target), yaw=self.yaw,
                               pitch=self.pitch, distance=self.distance,
                               lens_shift=self._inset(size) / size[0])
        return OrthoCamera(ortho=self.ortho_view(size), tank=self.tank)

    def _inset(self, size: tuple[int, int]) -> int:
        """The panel's inset, leaving at least half the width to the view."""
        return int(np.clip(self.inset_left, 0, size[0] // 2))

    def _beside_inset(self, size: tuple[int, int]) -> tuple[int, int]:
        return (int(size[0]) - self._inset(size), int(size[1]))

    def ortho_view(self, size: tuple[int, int]) -> OrthoView:
        """The top or front view of the current mode for ``size``, zoomed and panned."""
        fitted = OrthoView.fit_tank(self.mode, size, self.tank)
        centre = np.asarray(fitted.centre) + self.pan[self.mode]
        return replace(fitted, centre=(float(centre[0]), float(centre[1])),
                       pixels_per_metre=fitted.pixels_per_metre * self.zoom[self.mode])

    # -- actions ---------------------------------------------------------------------------

    def begin_drag(self, action: str, x: float, y: float) -> None:
        """Start an ``orbit`` or ``pan`` drag at window pixel (x, y). In the orthographic
        views there is nothing to orbit, so an orbit drag pans."""
        if action not in ("orbit", "pan"):
            raise ValueError(f"unknown drag action {action!r}")
        if self.mode != "perspective":
            action = "pan"
        saved = {"yaw": self.yaw, "pitch": self.pitch, "target": self.target.copy(),
                 "pan": {k: v.copy() for k, v in self.pan.items()}}
        self._drag = _Drag(action, float(x), float(y), saved)

    @property
    def dragging(self) -> bool:
        return self._drag is not None

    def drag_to(self, x: float, y: float, size: tuple[int, int]) -> None:
        """Apply the drag from its press point to window pixel (x, y)."""
        drag = self._drag
        if drag is None:
            return
        dx, dy = x - drag.x, y - drag.y
        if drag.action == "orbit":
            self.yaw = drag.saved["yaw"] - dx * ORBIT_RADIANS_PER_PIXEL
            self.pitch = float(np.clip(drag.saved["pitch"] + dy * ORBIT_RADIANS_PER_PIXEL,
                                       -PITCH_LIMIT, PITCH_LIMIT))
        elif self.mode == "perspective":
            camera = self.camera(size)
            metres_per_pixel = 2 * self.distance * math.tan(camera.fov_y / 2) / size[1]
            right, up = camera.view[0, :3], camera.view[1, :3]
            self.target = drag.saved["target"] + metres_per_pixel * (-dx * right + dy * up)
        else:
            ppm = self.ortho_view(size).pixels_per_metre
            sign = 1.0 if self.mode == "top" else -1.0  # image rows grow with z, or with -y
            self.pan[self.mode] = drag.saved["pan"][self.mode] - np.array([dx, sign * dy]) / ppm

    def end_drag(self) -> None:
        self._drag = None

    def orbit(self, d_yaw: float, d_pitch: float = 0.0) -> None:
        """Turn the perspective orbit by radians (the benchmark's moving camera)."""
        self.yaw += d_yaw
        self.pitch = float(np.clip(self.pitch + d_pitch, -PITCH_LIMIT, PITCH_LIMIT))

    def zoom_by(self, notches: float, x: float, y: float, size: tuple[int, int]) -> None:
        """Wheel zoom by ``notches`` (positive: closer). Orthographic views zoom about the
        cursor at window pixel (x, y): the world point under it stays under it."""
        factor = ZOOM_PER_NOTCH ** float(notches)
        if self.mode == "perspective":
            if self._fitted_for is None:
                self.reset(size)
            self.distance = float(np.clip(self.distance / factor, *DISTANCE_RANGE))
            return
        before = self.ortho_view(size)
        fitted = OrthoView.fit_tank(self.mode, size, self.tank)
        self.zoom[self.mode] = float(np.clip(self.zoom[self.mode] * factor, *ZOOM_RANGE))
        after_ppm = fitted.pixels_per_metre * self.zoom[self.mode]
        w, h = size
        sign = 1.0 if self.mode == "top" else -1.0
        offset = np.array([x - w / 2, sign * (y - h / 2)])
        under_cursor = np.asarray(before.centre) + offset / before.pixels_per_metre
        self.pan[self.mode] = under_cursor - offset / after_ppm - np.asarray(fitted.centre)
