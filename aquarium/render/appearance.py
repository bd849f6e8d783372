"""How each fish looks: a koi or carp variety, its colours and a skin pattern, from a seed.

Skin patterns are textures in the body's surface parameters, generated once on the CPU with
numpy: columns run along ``u`` (0 at the snout, 1 at joint 7), rows around ``v`` (0 the fish's
left flank, 1/4 the back, 1/2 the right flank, 3/4 the belly; see ``aquarium.body.net``). A
pool of at most :data:`MAX_PATTERNS` patterns is drawn and shared out; every fish also gets its
own tint and may wear its pattern mirrored left-right, so repeats are hard to spot.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from aquarium.render.textures import periodic_noise

PATTERN_SIZE = (160, 320)  # rows (around v) x columns (along u)
MAX_PATTERNS = 32
HEAD_END_U = 2 / 7  # joint 2, the base of the head: no scales ahead of it


@dataclass(frozen=True)
class Variety:
    """A koi/carp colour variety. Colours are rgb 0..1 albedo.

    ``patch`` covers ``patch_cover`` (0..1, of the back) in large blotches; ``spots`` covers
    ``spot_cover`` in small ones; ``back``/``belly`` shade the base from the back to the belly.
    """

    name: str
    weight: float
    back: tuple[float, float, float]
    belly: tuple[float, float, float]
    patch: tuple[float, float, float] = (0.0, 0.0, 0.0)
    patch_cover: float = 0.0
    spots: tuple[float, float, float] = (0.0, 0.0, 0.0)
    spot_cover: float = 0.0
    fin: tuple[float, float, float, float] = (0.9, 0.88, 0.84, 0.55)
    specular: float = 0.25
    shininess: float = 24.0
    scale_contrast: float = 0.08


VARIETIES = (
    Variety("kohaku", 0.22, back=(0.93, 0.91, 0.87), belly=(0.96, 0.95, 0.92),
            patch=(0.86, 0.20, 0.07), patch_cover=0.55),
    Variety("taisho sanke", 0.12, back=(0.93, 0.91, 0.87), belly=(0.96, 0.95, 0.92),
            patch=(0.86, 0.22, 0.08), patch_cover=0.45, spots=(0.05, 0.05, 0.06),
            spot_cover=0.12),
    Variety("showa", 0.08, back=(0.07, 0.07, 0.08), belly=(0.80, 0.78, 0.74),
            patch=(0.84, 0.24, 0.08), patch_cover=0.45, spots=(0.92, 0.90, 0.86),
            spot_cover=0.20, fin=(0.25, 0.23, 0.22, 0.7)),
    Variety("yamabuki ogon", 0.12, back=(0.93, 0.70, 0.18), belly=(0.98, 0.86, 0.45),
            fin=(0.98, 0.82, 0.40, 0.5), specular=0.7, shininess=40.0, scale_contrast=0.10),
    Variety("platinum ogon", 0.06, back=(0.86, 0.87, 0.86), belly=(0.95, 0.95, 0.93),
            fin=(0.92, 0.92, 0.90, 0.45), specular=0.8, shininess=48.0, scale_contrast=0.09),
    Variety("orenji ogon", 0.07, back=(0.95, 0.43, 0.08), belly=(0.99, 0.66, 0.30),
            fin=(0.99, 0.60, 0.28, 0.55), specular=0.6, shininess=40.0),
    Variety("chagoi", 0.07, back=(0.42, 0.30, 0.18), belly=(0.70, 0.56, 0.38),
            fin=(0.50, 0.38, 0.26, 0.65), scale_contrast=0.14),
    Variety("asagi", 0.08, back=(0.34, 0.44, 0.56), belly=(0.90, 0.42, 0.18),
            fin=(0.88, 0.50, 0.30, 0.6), scale_contrast=0.18),
    Variety("common carp", 0.18, back=(0.28, 0.27, 0.15), belly=(0.86, 0.76, 0.50),
            patch=(0.62, 0.50, 0.24), patch_cover=0.0, fin=(0.42, 0.30, 0.20, 0.7),
            specular=0.35, shininess=30.0, scale_contrast=0.16),
)


@dataclass(frozen=True)
class EyePlacement:
    """Where the left eye sits in (u, v) and its radii in u and v; the right eye mirrors it."""

    u: float = 0.085
    v: float = 0.035
    radius_u: float = 0.022
    radius_v: float = 0.05


@dataclass
class FishAppearance:
    """What the fish pass uploads. K fish, P patterns.

    Attributes
    ----------
    patterns : (P, 160, 320, 3) uint8 skin albedo, rows around v, columns along u.
    layer : (K,) int32, the pattern each fish wears.
    mirror : (K,) bool, whether it wears it mirrored left-right.
    tint : (K, 3) float32, a per-fish multiplier on the pattern colours.
    fin : (K, 4) float32, fin rgb and opacity.
    specular : (K,) float32 highlight strength; shininess : (K,) float32 Blinn-Phong exponent.
    variety : (K,) names of the varieties.
    """

    patterns: np.ndarray
    layer: np.ndarray
    mirror: np.ndarray
    tint: np.ndarray
    fin: np.ndarray
    specular: np.ndarray
    shininess: np.ndarray
    variety: np.ndarray

    @property
    def n_fish(self) -> int:
        return len(self.layer)

    def take(self, indices: np.ndarray) -> FishAppearance:
        """The looks of fish ``indices`` (M,) of this set, in that order (patterns shared):
        a window that adds and removes fish keeps each fish's looks."""
        indices = np.asarray(indices, dtype=np.int64)
        per_fish = ("layer", "mirror", "tint", "fin", "specular", "shininess", "variety")
        return replace(self, **{name: getattr(self, name)[indices] for name in per_fish})

    def info_rows(self) -> np.ndarray:
        """(K, 3, 4) float32 per-fish texels: (layer, mirror, specular, shininess),
        (fin rgba), (tint rgb, 0)."""
        rows = np.zeros((self.n_fish, 3, 4), dtype=np.float32)
        rows[:, 0] = np.stack([self.layer, self.mirror, self.specular, self.shininess], axis=1)
        rows[:, 1] = self.fin
        rows[:, 2, :3] = self.tint
        return rows


def _smoothstep(edge0: float, edge1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def skin_pattern(variety: Variety, rng: np.random.Generator, eye: EyePlacement) -> np.ndarray:
    """One skin texture (160, 320, 3) float64 albedo for ``variety``."""
    rows, cols = PATTERN_SIZE
    v = ((np.arange(rows) + 0.5) / rows)[:, None]
    u = ((np.arange(cols) + 0.5) / cols)[None, :]
    dorsal = np.cos(2 * np.pi * (v - 0.25))  # 1 on the back, -1 on the belly
    shade = _smoothstep(-0.9, 0.9, dorsal)
    colour = np.asarray(variety.belly) * (1 - shade[..., None]) + np.asarray(variety.back) * (
        shade[..., None]
    )
    colour = np.broadcast_to(colour, (rows, cols, 3)).copy()

    if variety.patch_cover > 0:
        blotch = periodic_noise((rows, cols), 9.0, rng) + 1.6 * (dorsal - 0.1)
        threshold = np.quantile(blotch, 1.0 - variety.patch_cover * 0.5)
        mask = _smoothstep(threshold - 0.08, threshold + 0.08, blotch)
        mask *= _smoothstep(0.02, 0.06, u) * _smoothstep(1.0, 0.93, u)  # clear snout and tail
        colour += mask[..., None] * (np.asarray(variety.patch) - colour)
    if variety.spot_cover > 0:
        speckle = periodic_noise((rows, cols), 3.5, rng) + 0.8 * dorsal
        threshold = np.quantile(speckle, 1.0 - variety.spot_cover)
        mask = _smoothstep(threshold - 0.1, threshold + 0.1, speckle) * (u > HEAD_END_U)
        colour += mask[..., None] * (np.asarray(variety.spots) - colour)

    # Scales: staggered rows of round scales behind the head, each darker at its free rim.
    n_u, n_v = 34, 28
    row = np.floor(u * n_u)
    su = u * n_u - row
    sv = v * n_v + 0.5 * (row % 2)
    sv = sv - np.floor(sv) - 0.5
    rim = _smoothstep(0.6, 1.0, np.hypot(su, 1.6 * sv))
    scales = 1.0 - variety.scale_contrast * rim * _smoothstep(HEAD_END_U, HEAD_END_U + 0.05, u)
    # The lateral line along each flank and the edge of the gill cover.
    flank = np.minimum(np.abs(v - 0.0), np.minimum(np.abs(v - 1.0), np.abs(v - 0.5)))
    lateral = 1.0 - 0.15 * np.exp(-((flank / 0.006) ** 2)) * _smoothstep(0.3, 0.36, u)
    # The gill cover's edge curves forward towards the back and the throat.
    gill_u = HEAD_END_U - 0.012 - 0.035 * dorsal**2
    gill = 1.0 - 0.2 * np.exp(-(((u - gill_u) / 0.007) ** 2)) * (np.abs(dorsal) < 0.8)
    colour *= (scales * lateral * gill)[..., None]

    # Eyes: a dark pupil in a golden iris, left at (u, v) and right at (u, 0.5 - v).
    for centre_v in (eye.v, 0.5 - eye.v):
        dv = np.abs(v - centre_v)
        dv = np.minimum(dv, 1.0 - dv)
        r = np.hypot((u - eye.u) / eye.radius_u, dv / eye.radius_v)
        iris = _smoothstep(1.0, 0.85, r)
        pupil = _smoothstep(0.62, 0.5, r)
        colour += iris[..., None] * (np.array([0.62, 0.50, 0.22]) - colour)
        colour += pupil[..., None] * (np.array([0.02, 0.02, 0.02]) - colour)
    return np.clip(colour, 0.0, 1.0)


def fish_appearance(
    n_fish: int, seed: int = 0, eye: EyePlacement | None = None, max_patterns: int = MAX_PATTERNS
) -> FishAppearance:
    """Varieties, colours and patterns for ``n_fish`` fish, the same for the same seed."""
    rng = np.random.default_rng([seed, 0xF15])
    eye = eye or EyePlacement()
    weights = np.array([v.weight for v in VARIETIES])
    n_patterns = max(1, min(n_fish, max_patterns))
    kinds = rng.choice(len(VARIETIES), n_patterns, p=weights / weights.sum())
    patterns = np.stack([skin_pattern(VARIETIES[k], rng, eye) for k in kinds])
    layer = rng.permutation(np.arange(max(n_fish, 1)) % n_patterns)[:n_fish].astype(np.int32)
    chosen = [VARIETIES[k] for k in kinds[layer]]
    fin = np.array([v.fin for v in chosen], dtype=np.float32).reshape(n_fish, 4)
    tint = rng.uniform(0.88, 1.08, (n_fish, 1)) * rng.uniform(0.95, 1.05, (n_fish, 3))
    return FishAppearance(
        patterns=np.clip(patterns * 255 + 0.5, 0, 255).astype(np.uint8),
        layer=layer,
        mirror=rng.random(n_fish) < 0.5,
        tint=tint.astype(np.float32),
        fin=fin,
        specular=np.array([v.specular for v in chosen], dtype=np.float32),
        shininess=np.array([v.shininess for v in chosen], dtype=np.float32),
        variety=np.array([v.name for v in chosen]),
    )
