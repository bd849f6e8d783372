"""Textures generated once on the CPU with numpy (per-pixel noise in a fragment shader is
expensive on a software rasteriser): the gravel floor."""

from __future__ import annotations

import numpy as np

# Aquarium gravel colours (linear-ish 0..1 rgb): sand, tan, grey, brown, dark, rust, quartz.
GRAVEL_PALETTE = np.array(
    [
        [0.78, 0.70, 0.55],
        [0.66, 0.55, 0.40],
        [0.58, 0.57, 0.54],
        [0.47, 0.37, 0.27],
        [0.30, 0.28, 0.26],
        [0.62, 0.42, 0.30],
        [0.86, 0.84, 0.80],
    ]
)
GRAVEL_WEIGHTS = np.array([0.26, 0.22, 0.16, 0.14, 0.08, 0.07, 0.07])


def periodic_noise(shape: tuple[int, int], scale_px: float, rng: np.random.Generator) -> np.ndarray:
    """Smooth noise (H, W) float64, zero mean, unit std, that tiles seamlessly: white noise
    low-passed by a Gaussian of ``scale_px`` pixels in the Fourier domain (periodic by
    construction)."""
    h, w = shape
    white = rng.standard_normal(shape)
    fy = np.fft.fftfreq(h)[:, None]
    fx = np.fft.rfftfreq(w)[None, :]
    gain = np.exp(-2.0 * (np.pi * scale_px) ** 2 * (fx**2 + fy**2))
    smooth = np.fft.irfft2(np.fft.rfft2(white) * gain, s=shape)
    return (smooth - smooth.mean()) / smooth.std()


def gravel_texture(cells: int = 42, cell_px: int = 12, seed: int = 0) -> np.ndarray:
    """A tileable gravel floor: (S, S, 3) uint8 RGB with S = cells * cell_px, the pebbles'
    relief baked in.

    Pebbles are the cells of a jittered-grid Voronoi diagram (``cells`` x ``cells`` of them),
    each stretched and turned at random, domed as an ellipsoid cap clipped where neighbours
    meet, coloured from :data:`GRAVEL_PALETTE` and lit from above; sand fills the gaps.
    """
    rng = np.random.default_rng(seed)
    size = cells * cell_px
    # One seed per grid cell, with its own position, orientation, elongation, size and colour.
    jitter = rng.uniform(0.1, 0.9, (2, cells, cells))
    angle = rng.uniform(0, np.pi, (cells, cells))
    stretch = rng.uniform(1.0, 1.6, (cells, cells))
    radius = rng.uniform(0.45, 0.75, (cells, cells))
    colour = GRAVEL_PALETTE[rng.choice(len(GRAVEL_PALETTE), (cells, cells), p=GRAVEL_WEIGHTS)]
    colour = colour * rng.uniform(0.85, 1.12, (cells, cells, 1))

    # Pixels as (cell row, row in cell, cell column, column in cell): every pixel of a cell
    # shares its 3 x 3 candidate seeds, so the per-seed values broadcast instead of gathering.
    inner = (np.arange(cell_px) + 0.5) / cell_px
    py = inner[None, :, None, None]
    px = inner[None, None, None, :]
    offsets = [(dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1)]

    def neighbour(values: np.ndarray, dy: int, dx: int) -> np.ndarray:
        """values (cells, cells) of the cell (dy, dx) away, shaped to broadcast over pixels."""
        return np.roll(values, (-dy, -dx), axis=(0, 1))[:, None, :, None]

    distance = np.empty((9, cells, cell_px, cells, cell_px), dtype=np.float32)
    for k, (dy, dx) in enumerate(offsets):  # nine candidate seeds, each over all pixels at once
        ddy = py - (dy + neighbour(jitter[0], dy, dx))
        ddx = px - (dx + neighbour(jitter[1], dy, dx))
        c, s = np.cos(neighbour(angle, dy, dx)), np.sin(neighbour(angle, dy, dx))
        along = c * ddx + s * ddy
        across = (c * ddy - s * ddx) * neighbour(stretch, dy, dx)
        distance[k] = np.hypot(along, across)
    owner = np.argmin(distance, axis=0)
    first = np.take_along_axis(distance, owner[None], axis=0)[0]
    np.put_along_axis(distance, owner[None], np.inf, axis=0)
    border = distance.min(axis=0) - first  # 0 on the boundary between two pebbles

    def owned(values: np.ndarray) -> np.ndarray:
        """Per-pixel value of the pebble that owns each pixel, (S, S, ...)."""
        stacked = np.stack([neighbour(values, dy, dx) for dy, dx in offsets])
        stacked = np.broadcast_to(stacked, (9, cells, cell_px, cells, cell_px, *values.shape[2:]))
        pick = owner.reshape(1, *owner.shape, *(1,) * (values.ndim - 2))
        return np.take_along_axis(stacked, pick, axis=0)[0].reshape(size, size, *values.shape[2:])

    first, border = first.reshape(size, size), border.reshape(size, size)
    cap = np.clip(1.0 - (first / owned(radius)) ** 2, 0.0, 1.0)
    dome = np.sqrt(cap) * np.sqrt(np.clip(border * 5.0, 0.0, 1.0))
    pebble = dome > 0.02

    grain = periodic_noise((size, size), 0.7, rng)
    mottling = periodic_noise((size, size), cell_px * 0.6, rng)
    height = dome + 0.04 * grain + 0.05 * mottling

    # Relief lit by a light from above and slightly ahead; gradient with wrap-around.
    slope = 0.5 * cells / 9.0
    grad_y = (np.roll(height, -1, 0) - np.roll(height, 1, 0)) * slope
    grad_x = (np.roll(height, -1, 1) - np.roll(height, 1, 1)) * slope
    light = np.array([-0.35, 0.85, -0.40]) / np.linalg.norm([-0.35, 0.85, -0.40])
    lit = 0.45 + 0.65 * np.clip(
        (light[1] - light[0] * grad_x - light[2] * grad_y) / np.sqrt(1 + grad_x**2 + grad_y**2),
        0.0,
        1.0,
    )
    occlusion = 0.55 + 0.45 * np.clip(dome * 3.0, 0.0, 1.0)

    sand = np.array([0.72, 0.63, 0.48]) * (1.0 + 0.10 * grain[..., None])
    stone = owned(colour) * (1 + 0.06 * mottling[..., None])
    albedo = np.where(pebble[..., None], stone, sand)
    rgb = albedo * (lit * occlusion)[..., None]
    return np.clip(rgb * 255.0 + 0.5, 0, 255).astype(np.uint8)
