"""How the ground-truth fish looks: a dark countershaded body with stripes and seeded blotches,
paler fins, lit by one light from above.

Colours are RGB in 0..255. Every value stays well below the water's (about 190..225, see
:mod:`aquarium.groundtruth.lab`), so the fish is darker than the water everywhere, as a fish in
a backlit lab tank is; the texture varies it enough that a silhouette is not a flat stencil.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.groundtruth.fish import BODY, CAP, FIN, Quads, TruthFish

BACK = np.array([52.0, 58.0, 50.0])
FLANK = np.array([96.0, 94.0, 78.0])
BELLY = np.array([146.0, 140.0, 122.0])
FINS = np.array([128.0, 120.0, 100.0])
STRIPE_DEPTH = 0.28  # the stripes darken the flank by up to this fraction
BLOTCH_DEPTH = 0.30
LIGHT = np.array([0.2, 1.0, 0.45]) / np.linalg.norm([0.2, 1.0, 0.45])
AMBIENT = 0.62


@dataclass(frozen=True)
class Skin:
    """A fish's seeded blotches: ``blotches`` (B, 3) rows of station (fraction of L), angle
    around the body (radians, 0 on the left flank, pi/2 on the back) and radius (fraction of
    L)."""

    blotches: np.ndarray


def random_skin(rng: np.random.Generator, count: int = 14) -> Skin:
    """A skin with ``count`` blotches scattered over the body behind the eye."""
    return Skin(
        np.column_stack(
            [
                rng.uniform(0.15, 0.95, count),
                rng.uniform(0.0, 2 * np.pi, count),
                rng.uniform(0.015, 0.035, count),
            ]
        )
    )


def quad_colours(quads: Quads, fish: TruthFish, skin: Skin) -> np.ndarray:
    """Lit colours (Q, 3) float32 RGB 0..255 of every quad.

    Body: back, flank and belly colours by the height around the body, horizontal stripes on
    the flank, blotches; the cap like the flank; fins pale. Lambert shading with an ambient
    floor; fins are thin plates and take light on either face.
    """
    elevation = np.sin(quads.theta)[:, None]  # 1 on the back, -1 on the belly
    albedo = np.where(
        elevation >= 0,
        FLANK + (BACK - FLANK) * elevation,
        FLANK + (BELLY - FLANK) * -elevation,
    )
    flank = np.clip(1.0 - np.abs(elevation[:, 0]) / 0.65, 0.0, 1.0)
    along = np.clip((quads.s - 0.22) / 0.08, 0.0, 1.0) * np.clip((0.97 - quads.s) / 0.05, 0, 1)
    stripes = 0.5 + 0.5 * np.cos(2 * np.pi * 2.2 * elevation[:, 0])
    albedo = albedo * (1.0 - STRIPE_DEPTH * stripes * flank * along)[:, None]
    albedo = albedo * (1.0 - BLOTCH_DEPTH * _blotched(quads, fish, skin))[:, None]
    albedo = np.where((quads.part == CAP)[:, None], FLANK * 0.9, albedo)
    albedo = np.where((quads.part == FIN)[:, None], FINS, albedo)

    light = quads.normals() @ LIGHT
    light = np.where(quads.part == FIN, np.abs(light), np.maximum(light, 0.0))
    return (albedo * (AMBIENT + (1.0 - AMBIENT) * light)[:, None]).astype(np.float32)


def _blotched(quads: Quads, fish: TruthFish, skin: Skin) -> np.ndarray:
    """(Q,) in [0, 1]: how much of a blotch covers each body quad (soft-edged discs measured
    on the body surface, in fractions of L)."""
    s0, theta0, radius = skin.blotches.T
    girth = (fish.width(quads.s) + fish.height(quads.s)) / 4 / fish.length  # mean half-axis
    turn = np.angle(np.exp(1j * (quads.theta[:, None] - theta0[None, :])))
    dist = np.hypot(quads.s[:, None] - s0[None, :], turn * girth[:, None])
    cover = np.clip(1.5 - dist / radius[None, :], 0.0, 1.0).max(axis=1)
    return np.where(quads.part == BODY, cover, 0.0)
