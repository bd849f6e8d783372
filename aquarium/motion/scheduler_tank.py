"""Keeping every fish inside the tank: conservative footprints and recoverable states.

A fish at a segment end is in a state (G, heading, speed bin). A segment is *safe* from that
state when all its frames, placed there, stay inside the tank shrunk by a wall margin. Safe is
not enough: a fish can swim safely into a corner from which every next segment would leave the
tank. So the scheduler takes a segment only when it is safe AND it ends in a *recoverable*
state: one from which an orbit (a self-following turn, repeated, circles a fixed centre for
ever) fits inside the tank, or from which a few safe steps to slower bins reach such a state
(:class:`Recovery`). By induction a fish always has a choice: an allowed segment, or, failing
that, the orbit that fits, which is the provably safe fallback.

The tests are box tests, cheap enough to run for every fish at a segment end each frame. For
each segment and heading sector (``N_SECTORS`` sectors of the full turn) a box holds every
frame's G for ANY heading in the sector: a local point p placed at heading h within half a
sector width (delta / 2) of the sector's centre lies within 2 |p_xz| sin(delta / 4) of p placed
at the centre, which widens the box horizontally; the footprint radius covers the frames between
footprint samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.motion.scheduler_database import SegmentDatabase
from aquarium.pose import POSITION, wrap_angle

N_SECTORS = 36


def heading_sector(heading: np.ndarray, n_sectors: int = N_SECTORS) -> np.ndarray:
    """Sector index (...,) int64 of headings (..., radians): sector j covers
    [-pi + j delta, -pi + (j+1) delta) with delta = 2 pi / n_sectors."""
    u = (wrap_angle(heading) + np.pi) * (n_sectors / (2 * np.pi))
    return np.clip(np.floor(u), 0, n_sectors - 1).astype(np.int64)


def rotate_y(points: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """``R_y(h) @ p`` for points (..., 3) given cos h and sin h broadcastable to (...)."""
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    rx, rz = cos * x + sin * z, cos * z - sin * x
    return np.stack([rx, np.broadcast_to(y, rx.shape), rz], axis=-1)


@dataclass
class SectorBounds:
    """Per segment and heading sector, boxes relative to the start G, in library units (m).

    Attributes
    ----------
    lo, hi : (C, J, 3) float64, box holding every frame's G for any heading in the sector.
    end_lo, end_hi : (C, J, 3) float64, box holding the end G for any heading in the sector.
    n_sectors : J.
    """

    lo: np.ndarray
    hi: np.ndarray
    end_lo: np.ndarray
    end_hi: np.ndarray
    n_sectors: int


def sector_bounds(database: SegmentDatabase, n_sectors: int = N_SECTORS) -> SectorBounds:
    """Footprint and end boxes of every core segment for each of ``n_sectors`` heading sectors."""
    delta = 2 * np.pi / n_sectors
    centre = -np.pi + (np.arange(n_sectors) + 0.5) * delta  # (J,)
    cos, sin = np.cos(centre)[None, :, None], np.sin(centre)[None, :, None]
    horizontal = np.array([1.0, 0.0, 1.0])

    def box(points: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # points (C, S, 3), radius (C,) -> lo, hi (C, J, 3)
        placed = rotate_y(points[:, None, :, :], cos, sin)
        arc = 2 * np.hypot(points[..., 0], points[..., 2]) * np.sin(delta / 4)  # (C, S)
        pad = arc[:, None, :, None] * horizontal + radius[:, None, None, None]
        return (placed - pad).min(axis=2), (placed + pad).max(axis=2)

    lo, hi = box(database.footprint, database.footprint_radius)
    end_lo, end_hi = box(database.end_position[:, None, :], np.zeros(database.n_segments))
    return SectorBounds(lo, hi, end_lo, end_hi, n_sectors)


def box_safe(
    bounds: SectorBounds,
    lower: np.ndarray,
    upper: np.ndarray,
    start: np.ndarray,
    heading: np.ndarray,
    segment: np.ndarray,
    scale: np.ndarray,
) -> np.ndarray:
    """Whether each segment stays inside the box [lower, upper] from its start state.

    Parameters
    ----------
    bounds : sector boxes of the database's segments.
    lower, upper : (3,) or (n, 3) corners of the allowed region for G (the tank shrunk by the
        wall margin), m.
    start : (n, 3) G at the segment's first frame (m); heading : (n,) rad.
    segment : (n,) int64 core positions; scale : (n,) fish body length over the library's.

    Returns (n,) bool.
    """
    sector = heading_sector(heading, bounds.n_sectors)
    s = scale[:, None]
    lo = start + s * bounds.lo[segment, sector]
    hi = start + s * bounds.hi[segment, sector]
    return np.all((lo >= lower) & (hi <= upper), axis=-1)


def end_state(
    database: SegmentDatabase,
    start: np.ndarray,
    heading: np.ndarray,
    segment: np.ndarray,
    scale: np.ndarray,
    cos: np.ndarray | None = None,
    sin: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """G (n, 3) and heading (n,) at the last frame of each segment placed at its start state.

    ``cos``/``sin`` of ``heading`` may be passed when the caller has them.
    """
    cos = np.cos(heading) if cos is None else cos
    sin = np.sin(heading) if sin is None else sin
    offset = rotate_y(database.end_position[segment], cos, sin)
    return start + scale[:, None] * offset, wrap_angle(heading + database.end_heading[segment])


def successor_table(database: SegmentDatabase) -> np.ndarray:
    """(B, W) int64: the core segments starting in each speed bin, padded with -1."""
    counts = np.diff(database.bin_start)
    table = np.full((len(counts), max(1, int(counts.max()))), -1, dtype=np.int64)
    for b, n in enumerate(counts):
        table[b, :n] = database.members[database.bin_start[b] : database.bin_start[b + 1]]
    return table


# --------------------------------------------------------------------------------------------
# recovery: orbits that stay inside the tank for ever


@dataclass
class Recovery:
    """Per speed bin, the circling manoeuvres a fish can always fall back on.

    An *orbit* is a segment that may follow itself (begin and end in the same bin), turns by a
    clear angle and ends at the height it started. Repeated, it is a rigid motion with a fixed
    point: every lap is the first one rotated about the same centre, so all its frames for ever
    lie in a disk of ``radius`` around that centre and in the same height band. A state whose
    disk and band fit inside the tank can circle for ever, so it is *recoverable*; so is a state
    from which a chain of ``steps`` segments (each safe) reaches a recoverable state.

    Attributes
    ----------
    orbit : (B, 2) int64, the tightest left and right orbit segment per bin, -1 if none.
    centre : (B, 2, 3) float64, the orbit's centre relative to its start (local frame, y = 0).
    radius : (B, 2) float64, horizontal radius holding every frame (library units, m).
    y_lo, y_hi : (B, 2) float64, lowest and highest G height relative to the start (m).
    steps : (B, W) int64, segments leading from each bin one bin closer to an orbit, -1 pad.
    depth : int, the most steps any bin needs (bins with no way to an orbit get none).
    """

    orbit: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    y_lo: np.ndarray
    y_hi: np.ndarray
    steps: np.ndarray
    depth: int


# An orbit must turn by at least this much per lap (smaller turns circle too wide to help).
MIN_ORBIT_TURN_RAD = np.radians(10.0)
# ... and end within this height of its start (the library rounds positions to micrometres).
ORBIT_CLIMB_TOLERANCE_M = 2e-6


def build_recovery(database: SegmentDatabase, max_radius: float = np.inf) -> Recovery:
    """Find each bin's orbits and the bin-to-bin steps that lead to them.

    Orbits wider than ``max_radius`` (library units, m), which cannot fit the tank, are left out,
    so that bins whose only orbits are too wide lead to slower bins instead.
    """
    db = database
    n_bins = len(db.bin_start) - 1
    orbit = np.full((n_bins, 2), -1, dtype=np.int64)
    centre = np.zeros((n_bins, 2, 3))
    radius = np.full((n_bins, 2), np.inf)
    y_lo, y_hi = np.zeros((n_bins, 2)), np.zeros((n_bins, 2))
    for c in range(db.n_segments):
        theta = db.end_heading[c]
        turn = wrap_angle(theta)
        if (
            db.begin_bin[c] != db.end_bin[c]
            or abs(turn) < MIN_ORBIT_TURN_RAD
            or abs(db.end_position[c, 1]) > ORBIT_CLIMB_TOLERANCE_M
        ):
            continue
        # Fixed point of p -> d + R(theta) p in the xz plane (R as rotate_y acts on x, z).
        co, si = np.cos(theta), np.sin(theta)
        rot = np.array([[co, si], [-si, co]])
        d = db.end_position[c, [0, 2]]
        fixed = np.linalg.solve(np.eye(2) - rot, d)
        frames = db.segment_poses(c)[:, POSITION]
        r = float(np.hypot(frames[:, 0] - fixed[0], frames[:, 2] - fixed[1]).max())
        side = 0 if turn > 0 else 1
        b = db.begin_bin[c]
        if r < radius[b, side] and r <= max_radius:
            orbit[b, side] = c
            radius[b, side] = r
            centre[b, side] = [fixed[0], 0.0, fixed[1]]
            y_lo[b, side], y_hi[b, side] = frames[:, 1].min(), frames[:, 1].max()
    # Distance (in segments) from each bin to a bin with an orbit, by relaxation over bins.
    distance = np.where((orbit >= 0).any(axis=1), 0, np.iinfo(np.int64).max // 2)
    for _ in range(n_bins):
        for c in range(db.n_segments):
            b, e = db.begin_bin[c], db.end_bin[c]
            distance[b] = min(distance[b], distance[e] + 1)
    steps_per_bin = [
        [c for c in range(db.n_segments)
         if db.begin_bin[c] == b and distance[b] > 0 and distance[db.end_bin[c]] < distance[b]]
        for b in range(n_bins)
    ]
    width = max(1, max(len(s) for s in steps_per_bin))
    steps = np.full((n_bins, width), -1, dtype=np.int64)
    for b, s in enumerate(steps_per_bin):
        steps[b, : len(s)] = s
    finite = distance[distance < n_bins + 1]
    depth = int(finite.max()) if len(finite) else 0
    radius = np.where(orbit >= 0, radius, 0.0)
    return Recovery(orbit, centre, radius, y_lo, y_hi, steps, depth)


def orbit_fits(
    recovery: Recovery,
    lower: np.ndarray,
    upper: np.ndarray,
    start: np.ndarray,
    heading: np.ndarray,
    speed_bin: np.ndarray,
    scale: np.ndarray,
) -> np.ndarray:
    """Which orbit (n,) int64 of each state's bin circles inside [lower, upper] for ever: the
    core segment, or -1 where neither the left nor the right one fits."""
    n = len(start)
    chosen = np.full(n, -1, dtype=np.int64)
    low = np.broadcast_to(lower, (n, 3))
    high = np.broadcast_to(upper, (n, 3))
    cos, sin = np.cos(heading), np.sin(heading)
    for side in (0, 1):
        seg = recovery.orbit[speed_bin, side]
        s = scale
        centre = start + s[:, None] * rotate_y(recovery.centre[speed_bin, side], cos, sin)
        r = s * recovery.radius[speed_bin, side]
        fits = (
            (seg >= 0)
            & (centre[:, 0] - r >= low[:, 0]) & (centre[:, 0] + r <= high[:, 0])
            & (centre[:, 2] - r >= low[:, 2]) & (centre[:, 2] + r <= high[:, 2])
            & (start[:, 1] + s * recovery.y_lo[speed_bin, side] >= low[:, 1])
            & (start[:, 1] + s * recovery.y_hi[speed_bin, side] <= high[:, 1])
        )
        chosen = np.where((chosen < 0) & fits, seg, chosen)
    return chosen


def recoverable(
    database: SegmentDatabase,
    bounds: SectorBounds,
    recovery: Recovery,
    lower: np.ndarray,
    upper: np.ndarray,
    start: np.ndarray,
    heading: np.ndarray,
    speed_bin: np.ndarray,
    scale: np.ndarray,
    depth: int | None = None,
) -> np.ndarray:
    """(n,) bool: an orbit fits from the state, or after up to ``depth`` safe recovery steps."""
    depth = recovery.depth if depth is None else depth
    n = len(start)
    lower = np.broadcast_to(lower, (n, 3))
    upper = np.broadcast_to(upper, (n, 3))
    ok = orbit_fits(recovery, lower, upper, start, heading, speed_bin, scale) >= 0
    if depth == 0 or ok.all():
        return ok
    rest = np.flatnonzero(~ok)
    options = recovery.steps[speed_bin[rest]]  # (r, W)
    valid = options >= 0
    rows = np.repeat(rest, options.shape[1])[valid.reshape(-1)]
    seg = options[valid]
    if not len(seg):
        return ok
    safe = box_safe(bounds, lower[rows], upper[rows], start[rows], heading[rows], seg, scale[rows])
    end, end_heading = end_state(database, start[rows], heading[rows], seg, scale[rows])
    good = safe.copy()
    if safe.any():
        good[safe] = recoverable(
            database, bounds, recovery, lower[rows[safe]], upper[rows[safe]], end[safe],
            end_heading[safe], database.end_bin[seg[safe]], scale[rows[safe]], depth - 1,
        )
    ok[rows[good]] = True
    return ok
