"""Caustics: the bright, moving net of light that the rippled surface focuses onto whatever
lies below it.

The pattern is one tileable texture made once on the CPU by tracing light through a rippled
surface (no noise is evaluated per pixel: that is what a software rasteriser pays most for).
``shaders/caustics.glsl`` samples it twice, at two scales drifting in different directions,
and multiplies the two: the product moves and changes shape, never visibly repeating. Its
mean is 1, so caustics move light about without brightening the tank on average.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import moderngl
import numpy as np
from scipy.ndimage import gaussian_filter

from aquarium.render.textures import periodic_noise

CAUSTICS_UNIT = 6  # the texture unit every program that includes caustics.glsl samples
TILE_PX = 256
# Metres of surface one repeat of each layer covers, and how fast each drifts (m/s); the
# ratio of the two tiles is irrational enough that their product does not repeat in the tank.
LAYER_TILES_M = (0.43, 0.31)
LAYER_DRIFT_M_S = ((0.021, 0.013), (-0.016, 0.019))
# The caustics step with the clock at this rate (a step moves them ~1.5 mm): a still camera
# then redraws the floor 15 times a second, not every frame (Scene), and 15 divides the
# usual 30 and 60 frames a second evenly.
STEPS_PER_S = 15.0
# How much of the light the caustics redistribute on the floor (1: the full pattern).
FLOOR_STRENGTH = 0.85


def caustic_tile(size: int = TILE_PX, seed: int = 7, ripple_px: float = 9.0,
                 focus: float = 5.0, oversample: int = 4) -> np.ndarray:
    """A tileable caustic pattern (size, size) float64, mean 1.

    Parallel light through a rippled surface (height ``periodic_noise`` of ``ripple_px``
    pixels) is bent by the local slope; each of ``oversample``² rays a pixel lands where its
    slope sends it (``focus`` scales the bend, in ripple wavelengths), and the light per pixel
    is the number of rays that land there (wrapping round, so the tile stays seamless). Where
    the bent rays converge the pattern has its bright lines.
    """
    rng = np.random.default_rng(seed)
    n = size * oversample
    height = periodic_noise((n, n), ripple_px * oversample, rng)
    # Central differences that wrap round, as the tile does (per ray spacing).
    gy = (np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)) / 2
    gx = (np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)) / 2
    bend = focus * ripple_px * oversample ** 2
    rows, cols = np.mgrid[0:n, 0:n].astype(np.float64)
    land_r = np.floor((rows - bend * gy) / oversample).astype(np.int64) % size
    land_c = np.floor((cols - bend * gx) / oversample).astype(np.int64) % size
    counts = np.bincount((land_r * size + land_c).ravel(), minlength=size * size)
    light = gaussian_filter(counts.reshape(size, size).astype(np.float64), 0.7, mode="wrap")
    return light / light.mean()


@dataclass(frozen=True)
class CausticLayers:
    """The caustic texture as uploaded: ``texels`` (S, S) uint8 and ``gain``, the factor
    that makes the product of two independent samples 1 on average
    (``gain * E[a] * E[b] = 1`` with ``a, b = texels / 255``)."""

    texels: np.ndarray
    gain: float

    @classmethod
    @lru_cache(maxsize=4)
    def make(cls, seed: int = 7) -> CausticLayers:
        """The layers of :func:`caustic_tile` (made once per seed and process)."""
        pattern = caustic_tile(seed=seed)
        # A floor of light everywhere (the net is never black under water) and a ceiling that
        # keeps the brightest knots from using up the byte's range.
        layer = 0.35 + 0.65 * np.minimum(pattern / np.quantile(pattern, 0.995), 1.0)
        texels = np.round(255 * layer).astype(np.uint8)
        texels.flags.writeable = False  # shared by every caller of the cache
        mean = texels.mean() / 255.0
        return cls(texels=texels, gain=float(1.0 / mean ** 2))

    def sample(self, uv: np.ndarray) -> np.ndarray:
        """Bilinear, wrapping samples (..., ) float64 0..1 at texture coordinates ``uv``
        (..., 2) (GL's convention: texel centres at (i + 0.5) / S, x along a row)."""
        size = self.texels.shape[0]
        x = uv[..., 0] * size - 0.5
        y = uv[..., 1] * size - 0.5
        x0, y0 = np.floor(x), np.floor(y)
        fx, fy = x - x0, y - y0
        x0, y0 = x0.astype(np.int64) % size, y0.astype(np.int64) % size
        x1, y1 = (x0 + 1) % size, (y0 + 1) % size
        t = self.texels.astype(np.float64) / 255.0
        top = t[y0, x0] * (1 - fx) + t[y0, x1] * fx
        bottom = t[y1, x0] * (1 - fx) + t[y1, x1] * fx
        return top * (1 - fy) + bottom * fy


def caustic_step(time_s: float) -> int:
    """The number of the caustics' step at ``time_s``: they change only when it does."""
    return int(np.floor(time_s * STEPS_PER_S))


def layer_offsets(time_s: float) -> list[np.ndarray]:
    """(2,) texture offset of each layer at ``time_s``: drifted by the clock in steps of
    1 / STEPS_PER_S, wrapped into one tile (in float64, so a long session loses no precision
    in the shader's float32)."""
    stepped = caustic_step(time_s) / STEPS_PER_S
    return [np.mod(stepped * np.asarray(drift) / tile, 1.0)
            for tile, drift in zip(LAYER_TILES_M, LAYER_DRIFT_M_S, strict=True)]


def caustic_uniforms(layers: CausticLayers, strength: float,
                     time_s: float) -> dict[str, np.ndarray]:
    """The frame block's ``caustic_a`` and ``caustic_b`` at ``time_s`` for ``strength``
    (0: off)."""
    a, b = ((1.0 / tile, *offset)
            for tile, offset in zip(LAYER_TILES_M, layer_offsets(time_s), strict=True))
    return {"caustic_a": np.array([*a, strength]), "caustic_b": np.array([*b, layers.gain])}


def layer_coordinates(points: np.ndarray, light_direction: np.ndarray, surface_y: float,
                      time_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Texture coordinates (..., 2) of both layers for world ``points`` (..., 3) m: each point
    is traced back along the light (unit ``light_direction``, towards the light) to the
    surface at height ``surface_y``, where the ripples are; what caustics.glsl computes."""
    towards = np.asarray(light_direction, dtype=np.float64)
    rise = (surface_y - points[..., 1]) / max(towards[1], 0.2)
    at = points[..., [0, 2]] + towards[[0, 2]] * rise[..., None]
    return tuple(at / tile + offset
                 for tile, offset in zip(LAYER_TILES_M, layer_offsets(time_s), strict=True))


def caustic_light(layers: CausticLayers, points: np.ndarray, light_direction: np.ndarray,
                  surface_y: float, time_s: float, strength: float) -> np.ndarray:
    """The factor (...,) on direct light at ``points`` (..., 3): the CPU twin of
    ``caustic_light`` in caustics.glsl (level 0 of the texture)."""
    uv_a, uv_b = layer_coordinates(points, light_direction, surface_y, time_s)
    pattern = layers.gain * layers.sample(uv_a) * layers.sample(uv_b)
    return 1.0 + strength * (pattern - 1.0)


class CausticsTexture:
    """The caustic pattern on the GPU, bound to :data:`CAUSTICS_UNIT` for the frame."""

    def __init__(self, ctx: moderngl.Context, layers: CausticLayers | None = None):
        self.layers = layers or CausticLayers.make()
        size = self.layers.texels.shape[0]
        self.texture = ctx.texture((size, size), 1, np.ascontiguousarray(self.layers.texels))
        self.texture.repeat_x = self.texture.repeat_y = True
        self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)

    @staticmethod
    def bind(program: moderngl.Program) -> None:
        """Point ``program``'s ``u_caustics`` (if it samples caustics) at the unit."""
        if "u_caustics" in program:
            program["u_caustics"] = CAUSTICS_UNIT

    def use(self) -> None:
        self.texture.use(CAUSTICS_UNIT)

    def release(self) -> None:
        self.texture.release()
