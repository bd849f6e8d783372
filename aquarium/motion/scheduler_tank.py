"""Keeping every fish inside the tank: recovery paths and per-sector move tables.

A fish at a segment end is in a state (G, heading, speed bin). A segment is *safe* from that
state when all its frames, placed there, stay inside the tank shrunk by a wall margin. Safe is
not enough: a fish can swim safely into a corner from which every next segment would leave the
tank. So the scheduler takes a segment only when it is safe AND it ends in a *recoverable*
state, one from which a *recovery path* fits inside the tank. A recovery path is an orbit (a
self-following turn, repeated, circles a fixed centre for ever, :class:`Recovery`), or a few
steps to slower bins followed by an orbit (:class:`RecoveryPaths`).

Why this is a guarantee, by induction: if a state is recoverable through a path that fits, the
path's first segment is safe from it and the rest of the path fits from where that segment ends
(for a bare orbit: the same orbit fits again, its centre does not move). So a fish always has a
choice: a segment the rule allows, or else the first segment of a recovery path that fits
(:func:`recovery_segment`, checked exactly), which keeps the state recoverable.

The per-frame test is one table lookup per (fish, candidate segment). For each segment, heading
sector (``N_SECTORS`` sectors of the full turn) and recovery path of the bin it ends in,
:class:`SectorBounds` holds a box that contains every frame's G of the segment AND every point of
the recovery path after it, for ANY start heading in the sector. A box that fits inside the tank
therefore proves both "safe" and "ends recoverable" at once: the path then fits exactly from
the segment's end, where :func:`recovery_segment` finds it (a conservative test: it may refuse a
move that would fit, never allow one that does not). Why the
sector box holds: a local point p placed at heading h within half a sector width (delta / 2) of
the sector's centre lies within 2 |p_xz| sin(delta / 4) of p placed at the centre, which widens
the box horizontally; each point also carries a pad (the footprint radius that covers the frames
between footprint samples, or an orbit's radius around its centre).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.motion.scheduler_database import SegmentDatabase
from aquarium.pose import POSITION, wrap_angle

# 2 degree sectors: the box of a point 0.8 m away (a fast fish's whole recovery path) grows by
# only 2 * 0.8 * sin(0.5 deg) = 1.4 cm, so the conservative test refuses few moves that fit.
N_SECTORS = 180
# Recovery paths kept per speed bin (the union over them decides "recoverable"); more paths allow
# more moves near the glass, each costs one box per (segment, sector) in the table.
MAX_PATHS = 8


def heading_sector(heading: np.ndarray, n_sectors: int = N_SECTORS) -> np.ndarray:
    """Sector index (...,) int64 of headings (..., radians, any turn): sector j covers
    [-pi + j delta, -pi + (j+1) delta) with delta = 2 pi / n_sectors."""
    # Counting sectors from -pi and wrapping the integer index is cheaper than wrapping the
    # angle (numpy's float remainder is slow) and needs no clipping.
    u = np.floor(np.multiply(heading, n_sectors / (2 * np.pi)) + n_sectors / 2)
    return u.astype(np.int64) % n_sectors


def rotate_y(points: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """``R_y(h) @ p`` for points (..., 3) given cos h and sin h broadcastable to (...)."""
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    rx, rz = cos * x + sin * z, cos * z - sin * x
    return np.stack([rx, np.broadcast_to(y, rx.shape), rz], axis=-1)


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
# recovery: orbits that stay inside the tank for ever, and the paths that lead to them


@dataclass
class Recovery:
    """Per speed bin, the circling manoeuvres a fish can always fall back on.

    An *orbit* is a segment that may follow itself (begin and end in the same bin), turns by a
    clear angle and ends at the height it started. Repeated, it is a rigid motion with a fixed
    point: every lap is the first one rotated about the same centre, so all its frames for ever
    lie in a disk of ``radius`` around that centre and in the same height band.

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
# ... and end within this height of its start (the library rounds positions to micrometres);
# repeated laps may drift by this much each, which the wall margin (centimetres) absorbs.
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


@dataclass
class RecoveryPaths:
    """Per speed bin, up to P recovery paths, each as the points that must fit inside the box
    allowed for G when the path starts at a state of that bin.

    A path is a chain of recovery steps (each one bin closer to an orbit) ending with an orbit,
    or an orbit alone. Its points, in the local frame of the path's start (G at the origin,
    heading 0, library units), are the footprints of its steps and the orbit's disk: the
    orbit's centre at its lowest and highest height, padded horizontally by its radius. Paths
    are closed under taking the tail: the rest of a kept path after its first step is a kept
    path of the bin that step ends in (the induction in the module docstring needs this).

    Attributes
    ----------
    first : (B, P) int64, the first segment of each path (the orbit of a bare orbit), -1 pad.
    points : (B, P, M, 3) float64, local points (m); padding repeats a point of the path.
    pad : (B, P, M, 3) float64, half-widths (x, y, z) of the box around each point (m); the
        horizontal ones are radii, so they survive rotation about y.
    """

    first: np.ndarray
    points: np.ndarray
    pad: np.ndarray

    @property
    def n_paths(self) -> int:
        return self.first.shape[1]


def build_paths(
    database: SegmentDatabase, recovery: Recovery, max_paths: int = MAX_PATHS
) -> RecoveryPaths:
    """Enumerate each bin's recovery paths (orbits first, then steps in table order), at most
    ``max_paths`` per bin. Bins with no way to an orbit get none."""
    db, rec = database, recovery
    n_bins = len(db.bin_start) - 1
    memo: dict[int, list[tuple[int, np.ndarray, np.ndarray]]] = {}

    def paths_of(b: int) -> list[tuple[int, np.ndarray, np.ndarray]]:
        # Steps lead to bins strictly closer to an orbit, so the recursion ends.
        if b in memo:
            return memo[b]
        out = []
        for side in (0, 1):
            if rec.orbit[b, side] >= 0:
                points = np.repeat(rec.centre[b, side][None, :], 2, axis=0)
                points[:, 1] = rec.y_lo[b, side], rec.y_hi[b, side]
                r = rec.radius[b, side]
                out.append((int(rec.orbit[b, side]), points, np.tile([r, 0.0, r], (2, 1))))
        for s in rec.steps[b]:
            if s < 0:
                continue
            footprint = db.footprint[s]
            radius = np.full_like(footprint, db.footprint_radius[s])
            turn = db.end_heading[s]
            for _, points, pad in paths_of(int(db.end_bin[s])):
                # The tail starts where step s ends: move its points into s's start frame.
                moved = db.end_position[s] + rotate_y(points, np.cos(turn), np.sin(turn))
                out.append((int(s), np.concatenate([footprint, moved]),
                            np.concatenate([radius, pad])))
        memo[b] = out[:max_paths]
        return memo[b]

    per_bin = [paths_of(b) for b in range(n_bins)]
    width = max(1, max(len(p) for p in per_bin))
    n_points = max([len(points) for paths in per_bin for _, points, _ in paths] or [1])
    first = np.full((n_bins, width), -1, dtype=np.int64)
    points = np.zeros((n_bins, width, n_points, 3))
    pad = np.zeros((n_bins, width, n_points, 3))
    for b, paths in enumerate(per_bin):
        for p, (seg, pts, pd) in enumerate(paths):
            first[b, p] = seg
            rows = np.minimum(np.arange(n_points), len(pts) - 1)  # repeat the last point
            points[b, p], pad[b, p] = pts[rows], pd[rows]
    return RecoveryPaths(first, points, pad)


def recovery_segment(
    paths: RecoveryPaths,
    lower: np.ndarray,
    upper: np.ndarray,
    start: np.ndarray,
    heading: np.ndarray,
    speed_bin: np.ndarray,
    scale: np.ndarray,
) -> np.ndarray:
    """The exact recoverability test, at the states' own headings (no sector widening).

    Parameters
    ----------
    lower, upper : (n, 3) corners of the allowed region for G (m).
    start : (n, 3) G (m); heading : (n,) rad; speed_bin : (n,) int64; scale : (n,) fish body
        length over the library's.

    Returns (n,) int64: the first segment of the first recovery path of the state's bin that
    fits inside [lower, upper] (taking it keeps the fish recoverable), -1 where none fits.
    """
    cos, sin = np.cos(heading)[:, None, None], np.sin(heading)[:, None, None]
    placed = rotate_y(paths.points[speed_bin], cos, sin)  # (n, P, M, 3)
    pad = paths.pad[speed_bin]
    s = scale[:, None, None, None]
    origin = start[:, None, None, :]
    fits = (
        (origin + s * (placed - pad) >= lower[:, None, None, :])
        & (origin + s * (placed + pad) <= upper[:, None, None, :])
    ).all(axis=(2, 3))
    first = paths.first[speed_bin]  # (n, P)
    fits &= first >= 0
    pick = first[np.arange(len(first)), fits.argmax(axis=1)]
    return np.where(fits.any(axis=1), pick, -1)


# --------------------------------------------------------------------------------------------
# the per-frame test: one box per (segment, heading sector, recovery path)


@dataclass
class SectorBounds:
    """Per segment, start heading sector and recovery path of the bin the segment ends in, a box
    relative to the start G (library units, m) holding every frame's G of the segment and every
    point of the recovery path after it, for any start heading in the sector.

    Attributes
    ----------
    table : (6, P, C * J) float32; column ``c * J + j`` holds segment c in sector j, rows 0-2
        the box's lower corner (x, y, z) and rows 3-5 its upper corner negated, so that a box
        fits when ``scale * table >= room`` in all six rows (see :func:`move_allowed`). Laid
        out so that a lookup gathers long contiguous rows and the test reduces over the leading
        axes, which numpy does far faster than over a short last axis. Values are rounded
        outwards from float64 (so still conservative); a path slot the bin does not fill holds
        -inf, which never fits.
    n_sectors : J.
    """

    table: np.ndarray
    n_sectors: int


def _sector_boxes(points: np.ndarray, pad: np.ndarray, n_sectors: int):
    """Boxes lo, hi (..., J, 3) holding ``points`` (..., M, 3) grown by ``pad`` (..., M, 3),
    placed at any heading of each of the J sectors."""
    delta = 2 * np.pi / n_sectors
    centre = -np.pi + (np.arange(n_sectors) + 0.5) * delta  # (J,)
    cos, sin = np.cos(centre)[:, None], np.sin(centre)[:, None]
    placed = rotate_y(points[..., None, :, :], cos, sin)  # (..., J, M, 3)
    arc = 2 * np.hypot(points[..., 0], points[..., 2]) * np.sin(delta / 4)  # (..., M)
    grow = pad + arc[..., None] * np.array([1.0, 0.0, 1.0])
    grow = grow[..., None, :, :]
    return (placed - grow).min(axis=-2), (placed + grow).max(axis=-2)


def sector_bounds(
    database: SegmentDatabase, paths: RecoveryPaths, n_sectors: int = N_SECTORS
) -> SectorBounds:
    """The move table: segment footprint and recovery paths after it, per heading sector."""
    db = database
    # (C, J, P, 6) while building: lower corner, then the negated upper corner.
    boxes = np.full((db.n_segments, n_sectors, paths.n_paths, 6), -np.inf, dtype=np.float32)
    for c in range(db.n_segments):  # one segment at a time keeps the temporaries small
        b = db.end_bin[c]
        valid = np.flatnonzero(paths.first[b] >= 0)
        if not len(valid):
            continue
        turn = db.end_heading[c]
        after = db.end_position[c] + rotate_y(paths.points[b, valid], np.cos(turn), np.sin(turn))
        footprint = np.broadcast_to(db.footprint[c], (len(valid), *db.footprint[c].shape))
        points = np.concatenate([footprint, after], axis=1)  # (V, S + M, 3)
        radius = np.full(footprint.shape, db.footprint_radius[c])
        pad = np.concatenate([radius, paths.pad[b, valid]], axis=1)
        lo, hi = _sector_boxes(points, pad, n_sectors)  # (V, J, 3)
        corners = np.concatenate([lo, -hi], axis=-1).transpose(1, 0, 2)  # (J, V, 6)
        boxes[c][:, valid] = _round_down(corners)
    table = boxes.reshape(-1, paths.n_paths, 6).transpose(2, 1, 0)
    return SectorBounds(np.ascontiguousarray(table), n_sectors)


def _round_down(values: np.ndarray) -> np.ndarray:
    """float32 values <= the float64 ``values`` (rounding to nearest may go up)."""
    low = values.astype(np.float32)
    return np.where(low > values, np.nextafter(low, np.float32(-np.inf)), low)


def box_room(lower: np.ndarray, upper: np.ndarray, start: np.ndarray) -> np.ndarray:
    """(6, n) float64, the room a move from G ``start`` (n, 3) has inside [lower, upper]
    ((n, 3) or (3,), m): ``lower - start`` (x, y, z), then ``start - upper``; a box from the
    table fits when ``scale * box >= room`` in all six rows."""
    return np.concatenate([lower - start, start - upper], axis=1).T


def move_allowed(
    bounds: SectorBounds,
    room: np.ndarray,
    scale: np.ndarray,
    sector: np.ndarray,
    segment: np.ndarray,
) -> np.ndarray:
    """The tank rule by table lookup: each candidate segment is safe AND ends recoverable.

    Parameters
    ----------
    room : (6, n) float64 from :func:`box_room` for n start states.
    scale : (n,) fish body length over the library's.
    sector : (n,) int64 start heading sectors (:func:`heading_sector`).
    segment : (n,) or (n, W) int64 core positions: one or W candidates per state.

    Returns bool, shaped like ``segment``: some recovery path's box (segment included) fits.
    Candidates of one state share its room, scale and sector by broadcasting, so nothing is
    repeated per candidate.
    """
    n = len(sector)
    trailing = (1,) * (segment.ndim - 1)
    column = segment * bounds.n_sectors + sector.reshape(n, *trailing)
    boxes = np.take(bounds.table, column, axis=2)  # (6, P, n, ...)
    scaled = np.multiply(boxes, scale.reshape(n, *trailing), dtype=np.float64)
    fits = scaled >= room.reshape(6, 1, n, *trailing)
    return np.logical_and.reduce(fits, axis=0).any(axis=0)
