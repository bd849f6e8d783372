"""Cameras: a perspective orbit camera and the orthographic top/front cameras.

All matrices are float64 (4, 4), row-major in numpy, acting on column vectors
(``clip = projection @ view @ [x, y, z, 1]``), OpenGL clip conventions (NDC z in [-1, 1]).
Image coordinates are ``(col, row)`` pixels with the origin at the top-left corner and pixel
centres at ``+0.5``, the convention of :mod:`aquarium.views`; the renderer flips GL's
bottom-up rows when it reads pixels back, so ``project`` predicts the pixel of a read image.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aquarium.tank import DEFAULT_TANK, Tank
from aquarium.views import OrthoView


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """View matrix (4, 4) of a camera at ``eye`` looking at ``target`` with ``up`` roughly up."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    back = eye - target
    back /= np.linalg.norm(back)
    right = _cross(up, back)
    right /= np.linalg.norm(right)
    true_up = _cross(back, right)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = right, true_up, back
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two (3,) vectors: np.cross's arithmetic without its cost for one pair (the
    views are rebuilt several times a frame)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def perspective(fov_y: float, aspect: float, near: float, far: float) -> np.ndarray:
    """OpenGL perspective projection (4, 4); ``fov_y`` in radians, ``aspect`` = width/height."""
    f = 1.0 / math.tan(fov_y / 2)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def orthographic(half_x: float, half_y: float, near: float, far: float) -> np.ndarray:
    """OpenGL orthographic projection (4, 4) of the box ``[-half_x, half_x] x [-half_y, half_y]
    x [-far, -near]`` in view space (metres)."""
    m = np.eye(4)
    m[0, 0], m[1, 1] = 1 / half_x, 1 / half_y
    m[2, 2] = -2 / (far - near)
    m[2, 3] = -(far + near) / (far - near)
    return m


class Camera:
    """What every camera offers the renderer. Subclasses set ``size``, ``view``, ``projection``."""

    size: tuple[int, int]
    view: np.ndarray
    projection: np.ndarray

    @property
    def view_projection(self) -> np.ndarray:
        """(4, 4) float64: world -> clip."""
        return self.projection @ self.view

    @property
    def ray_uniform(self) -> np.ndarray:
        """(4,) for the shaders' fog: camera position with w = 1, or view direction with w = 0."""
        raise NotImplementedError

    def project(self, points: np.ndarray) -> np.ndarray:
        """World points (..., 3) metres -> image coordinates (..., 2) pixels (col, row)."""
        points = np.asarray(points, dtype=np.float64)
        clip = points @ self.view_projection[:3, :3].T + self.view_projection[:3, 3]
        w_clip = points @ self.view_projection[3, :3] + self.view_projection[3, 3]
        ndc = clip[..., :2] / w_clip[..., None]
        w, h = self.size
        return np.stack([(ndc[..., 0] + 1) / 2 * w, (1 - ndc[..., 1]) / 2 * h], axis=-1)

    def ray(self, pixel: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """The world ray through image point ``pixel`` (col, row), the inverse of
        :meth:`project`: origin (3,) on the near plane and unit direction (3,), metres."""
        w, h = self.size
        ndc_x = 2 * pixel[0] / w - 1
        ndc_y = 1 - 2 * pixel[1] / h
        inverse = np.linalg.inv(self.view_projection)
        near, far = (inverse @ np.array([ndc_x, ndc_y, z, 1.0]) for z in (-1.0, 1.0))
        near, far = near[:3] / near[3], far[:3] / far[3]
        direction = far - near
        return near, direction / np.linalg.norm(direction)

    def view_depth(self, points: np.ndarray) -> np.ndarray:
        """(...,) metres from the camera's plane to world points (..., 3) along the view
        direction (larger is farther)."""
        view = self.view
        return -(np.asarray(points, dtype=np.float64) @ view[2, :3] + view[2, 3])

    def pixels_per_metre(self, points: np.ndarray) -> np.ndarray:
        """(...,) how many pixels one metre at each world point (..., 3) spans on screen."""
        raise NotImplementedError

    def spheres_visible(self, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
        """(K,) bool: whether each sphere (centres (K, 3) m, radii (K,) m) meets the view
        frustum. Planes from the rows of the view-projection matrix (Gribb & Hartmann)."""
        m = self.view_projection
        planes = np.stack([m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2],
                           m[3] - m[2]])
        planes /= np.linalg.norm(planes[:, :3], axis=1, keepdims=True)
        distance = np.asarray(centres) @ planes[:, :3].T + planes[:, 3]
        return np.all(distance >= -np.asarray(radii)[:, None], axis=1)


@dataclass
class OrbitCamera(Camera):
    """A perspective camera circling ``target``.

    ``yaw`` (rad) 0 puts the camera in front of the tank (on +z) looking along -z; positive
    yaw moves it round towards +x. ``pitch`` (rad) raises it above the target. ``distance`` m.
    ``fov_y`` is the vertical field of view (rad). ``lens_shift`` moves the picture right by
    that fraction of half its width (normalised device x), as a shifted lens does: the image of
    a camera ``p`` pixels narrower, drawn ``p`` pixels from the left edge, is this camera's with
    ``lens_shift = p / width`` (a window's panel covers the left ``p`` pixels).
    """

    size: tuple[int, int]
    target: tuple[float, float, float] = (0.0, 0.225, 0.0)
    yaw: float = 0.0
    pitch: float = 0.0
    distance: float = 1.5
    fov_y: float = math.radians(40.0)
    near: float = 0.02
    far: float = 20.0
    lens_shift: float = 0.0

    @property
    def position(self) -> np.ndarray:
        """(3,) camera position (m)."""
        offset = np.array(
            [
                math.sin(self.yaw) * math.cos(self.pitch),
                math.sin(self.pitch),
                math.cos(self.yaw) * math.cos(self.pitch),
            ]
        )
        return np.asarray(self.target, dtype=np.float64) + self.distance * offset

    @property
    def view(self) -> np.ndarray:
        up = np.array([0.0, 1.0, 0.0])
        if abs(math.cos(self.pitch)) < 1e-6:  # looking straight down or up: y is no "up"
            up = np.array([math.sin(self.yaw), 0.0, math.cos(self.yaw)]) * -np.sign(self.pitch)
        return look_at(self.position, np.asarray(self.target, dtype=np.float64), up)

    @property
    def projection(self) -> np.ndarray:
        w, h = self.size
        m = perspective(self.fov_y, w / h, self.near, self.far)
        m[0, 2] = -self.lens_shift  # ndc x += lens_shift: clip x gains lens_shift * clip w
        return m

    @property
    def ray_uniform(self) -> np.ndarray:
        return np.append(self.position, 1.0)

    def pixels_per_metre(self, points: np.ndarray) -> np.ndarray:
        points = np.asarray(points, dtype=np.float64)
        depth = -(points @ self.view[2, :3] + self.view[2, 3])
        focal = self.size[1] / 2 / math.tan(self.fov_y / 2)
        return focal / np.maximum(depth, self.near)

    def _ndc(self, points: np.ndarray) -> np.ndarray:
        """(..., 2) normalised device x, y of world points (..., 3)."""
        return self.project(points) / np.asarray(self.size) * [2, -2] + [-1, 1]

    def _distance_to_fit(self, points: np.ndarray, fill: float) -> float:
        """The smallest distance at which ``points`` (M, 3) lie in front of the camera and
        within ``fill`` of the image half-extents (bisection: the extent falls with distance)."""
        low, high = 0.05, 50.0
        for _ in range(50):
            self.distance = (low + high) / 2
            depth = -(points @ self.view[2, :3] + self.view[2, 3])
            if np.all(depth > self.near) and np.abs(self._ndc(points)).max() <= fill:
                high = self.distance
            else:
                low = self.distance
        return high

    @classmethod
    def fit_tank(
        cls,
        size: tuple[int, int],
        tank: Tank = DEFAULT_TANK,
        yaw: float = math.radians(18.0),
        pitch: float = math.radians(16.0),
        fill: float = 0.96,
    ) -> OrbitCamera:
        """The orbit camera at ``yaw``/``pitch`` that shows the whole tank, centred, its corners
        within ``fill`` of the image half-extents (so the tank nearly fills the frame)."""
        corners = np.array(
            [[x, y, z] for x in (tank.lower[0], tank.upper[0]) for y in (0, tank.height)
             for z in (tank.lower[2], tank.upper[2])]
        )
        camera = cls(size=size, target=tuple(tank.centre), yaw=yaw, pitch=pitch)
        for _ in range(4):  # fit the distance, then centre the image of the tank; repeat to settle
            camera.distance = camera._distance_to_fit(corners, fill)
            centre_ndc = camera._ndc(corners)
            middle = (centre_ndc.max(axis=0) + centre_ndc.min(axis=0)) / 2
            # Shift the target in the image plane by the off-centre amount at its depth.
            half_h = camera.distance * math.tan(camera.fov_y / 2)
            half_w = half_h * size[0] / size[1]
            right, up = camera.view[0, :3], camera.view[1, :3]
            shift = middle[0] * half_w * right + middle[1] * half_h * up
            camera.target = tuple(np.asarray(camera.target) + shift)
        camera.distance = camera._distance_to_fit(corners, fill)
        return camera


@dataclass
class OrthoCamera(Camera):
    """The orthographic camera of an :class:`~aquarium.views.OrthoView` (top or front).

    Its pixels are the view's pixels exactly: a world point lands at ``view.project(point)``.
    The top camera looks along -y with -z up in the image; the front camera looks along -z.
    """

    ortho: OrthoView
    tank: Tank = DEFAULT_TANK
    standoff: float = 1.0  # metres between the tank and the camera plane

    @property
    def size(self) -> tuple[int, int]:
        return self.ortho.size

    @property
    def _frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(eye, forward, up) of the camera."""
        cx, cy = self.ortho.centre
        if self.ortho.name == "top":
            eye = np.array([cx, self.tank.height + self.standoff, cy])
            return eye, np.array([0.0, -1.0, 0.0]), np.array([0.0, 0.0, -1.0])
        eye = np.array([cx, cy, self.tank.depth / 2 + self.standoff])
        return eye, np.array([0.0, 0.0, -1.0]), np.array([0.0, 1.0, 0.0])

    @property
    def view(self) -> np.ndarray:
        eye, forward, up = self._frame
        return look_at(eye, eye + forward, up)

    @property
    def projection(self) -> np.ndarray:
        half_x, half_y = self.ortho.half_extent
        reach = self.standoff + float(np.max(self.tank.size)) + 1.0
        return orthographic(half_x, half_y, 0.01, reach)

    @property
    def ray_uniform(self) -> np.ndarray:
        return np.append(self._frame[1], 0.0)

    def pixels_per_metre(self, points: np.ndarray) -> np.ndarray:
        return np.full(np.shape(points)[:-1], float(self.ortho.pixels_per_metre))

    @classmethod
    def fit_tank(cls, name: str, size: tuple[int, int], tank: Tank = DEFAULT_TANK) -> OrthoCamera:
        """The top or front camera that shows the whole tank (see ``OrthoView.fit_tank``)."""
        return cls(ortho=OrthoView.fit_tank(name, size, tank), tank=tank)
