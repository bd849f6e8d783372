"""The lab around the fish: what each camera sees when the tank is empty, and the camera itself.

- Top view: a pale floor lit from below with a gentle gradient and vignette, a few static
  spots (stones, scratches), the tank's inner walls as dark edges and the bench outside them.
- Side view: water brighter near the surface, the dark meniscus line at the surface, the floor
  band below the water, the glass's vertical edges, a few marks on the glass, air above.
- Camera: a slight optical blur (Gaussian) and sensor noise (Gaussian, in grey levels), then
  rounding to 8 bits; the video writer adds real H.264 compression.

All of it is seeded; the water stays within about 190..225 so the fish (aquarium.groundtruth
.skin) is darker than the water everywhere.
"""

from __future__ import annotations

import cv2
import numpy as np

from aquarium.tank import Tank
from aquarium.views import OrthoView

FLOOR = np.array([208.0, 214.0, 204.0])
WATER_TOP = np.array([222.0, 228.0, 224.0])
WATER_BOTTOM = np.array([194.0, 204.0, 200.0])
AIR = np.array([236.0, 236.0, 232.0])
BENCH = np.array([120.0, 118.0, 112.0])
EDGE = np.array([70.0, 74.0, 72.0])
SPOT = np.array([180.0, 184.0, 174.0])
EDGE_PX = 2.0  # thickness of the drawn tank edges, pixels
SPOTS = 6


def background(view: OrthoView, tank: Tank, rng: np.random.Generator) -> np.ndarray:
    """The empty tank seen by ``view`` ("top" or "front"): (H, W, 3) float32 RGB 0..255."""
    w, h = view.size
    col, row = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    # The world coordinates of every pixel centre in the view plane (x, z) or (x, y).
    sign = -1.0 if view.mirror else 1.0
    u = sign * (col - w / 2) / view.pixels_per_metre + view.centre[0]
    if view.name == "top":
        v = (row - h / 2) / view.pixels_per_metre + view.centre[1]
        half = np.array([tank.width, tank.depth]) / 2
        inside = (np.abs(u) <= half[0]) & (np.abs(v) <= half[1])
        radius = np.hypot(u / half[0], v / half[1]) / np.sqrt(2)
        slope = 0.04 * (u / half[0])
        water = FLOOR * (1.0 - 0.07 * radius**2 + slope)[..., None]
        image = np.where(inside[..., None], water, BENCH)
        lower, upper = (-half[0], -half[1]), (half[0], half[1])
    else:
        v = view.centre[1] - (row - h / 2) / view.pixels_per_metre
        inside_x = np.abs(u) <= tank.width / 2
        depth = np.clip(1.0 - v / tank.height, 0.0, 1.0)[..., None]
        water = WATER_TOP + (WATER_BOTTOM - WATER_TOP) * depth
        image = np.where((v > tank.height)[..., None], AIR, water)
        image = np.where((v < 0.0)[..., None], BENCH, image)
        image = np.where(inside_x[..., None], image, BENCH * 1.1)
        lower, upper = (-tank.width / 2, 0.0), (tank.width / 2, tank.height)
    image = np.ascontiguousarray(image, dtype=np.float32)
    _spots(image, view, lower, upper, rng)
    _edges(image, view, lower, upper)
    return image


def _pixel(view: OrthoView, u: float, v: float) -> tuple[float, float]:
    """The image point (col, row) of the view-plane point (u, v) metres."""
    point = [u, 0.0, v] if view.name == "top" else [u, v, 0.0]
    col, row = view.project(np.array(point))
    return float(col), float(row)


def _edges(image: np.ndarray, view: OrthoView, lower, upper) -> None:
    """The tank's inner rectangle as dark lines (the walls seen edge-on, the surface line)."""
    (c0, r0), (c1, r1) = _pixel(view, lower[0], lower[1]), _pixel(view, upper[0], upper[1])
    scale = 16
    corners = np.round(np.array([[c0, r0], [c1, r0], [c1, r1], [c0, r1]]) * scale - scale / 2)
    cv2.polylines(
        image,
        [corners.astype(np.int32)],
        isClosed=True,
        color=EDGE.tolist(),
        thickness=int(round(EDGE_PX)),
        lineType=cv2.LINE_AA,
        shift=4,
    )


def _spots(image: np.ndarray, view: OrthoView, lower, upper, rng: np.random.Generator) -> None:
    """A few soft static spots inside the tank rectangle."""
    for _ in range(SPOTS):
        u = rng.uniform(lower[0] * 0.9, upper[0] * 0.9)
        v = rng.uniform(lower[1] + 0.1 * (upper[1] - lower[1]), upper[1] * 0.9)
        col, row = _pixel(view, u, v)
        axes = rng.uniform(1.5, 4.0, 2) * view.pixels_per_metre / 600
        cv2.ellipse(
            image,
            (int(round(col)), int(round(row))),
            (max(int(round(axes[0])), 1), max(int(round(axes[1])), 1)),
            float(rng.uniform(0, 180)),
            0,
            360,
            SPOT.tolist(),
            thickness=-1,
            lineType=cv2.LINE_AA,
        )


def camera(frame: np.ndarray, rng: np.random.Generator, noise: float, blur: float) -> np.ndarray:
    """What the sensor records of ``frame`` (H, W, 3) float32: blurred by a Gaussian of
    ``blur`` pixels (sigma; 0 for none), plus Gaussian noise of ``noise`` grey levels, rounded
    to (H, W, 3) uint8. The noise is one value a pixel for all three channels (luminance
    noise; the codec's 4:2:0 chroma would average most colour noise away anyway), a third of
    the cost of drawing it per channel."""
    if blur > 0:
        frame = cv2.GaussianBlur(frame, (0, 0), blur)
    if noise > 0:
        grain = rng.standard_normal(frame.shape[:2], dtype=np.float32)
        frame = frame + (noise * grain)[..., None]
    return np.clip(np.rint(frame), 0, 255).astype(np.uint8)
