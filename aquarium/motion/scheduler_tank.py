"""Keeping every fish inside the tank: the move rule and its per-sector table.

A fish at a segment end is in a state (G, heading, joint state: speed bin and pitch class). A
move (a segment, as captured or mirrored vertically, see
:mod:`aquarium.motion.scheduler_database`) is *safe* from that state
when all its frames, placed there, stay inside the tank shrunk by a wall margin. Safe is not
enough: a fish can swim safely into a corner from which every next move would leave the tank.
So the scheduler takes a move only when it is safe AND it ends in a *recoverable* state, one
from which a *recovery path* fits inside the tank (:mod:`aquarium.motion.scheduler_recovery`:
a few steps, then an orbit, a short cycle of segments repeated with alternating mirroring,
which stays in a known disc and height band for ever).

Why this is a guarantee, by induction: if a state is recoverable through a path that fits, the
path's first move is safe from it and the rest of the path fits from where that move ends (for
an orbit phase: the next phase fits in the same disc and band). So a fish always has a choice:
a move the rule allows, or else the first move of a recovery path that fits
(:func:`aquarium.motion.scheduler_recovery.recovery_move`, checked exactly), which keeps the
state recoverable.

The per-frame test is one table lookup per (fish, candidate move). For each segment, heading
sector (``N_SECTORS`` sectors of the full turn) and recovery path of the bin it ends in,
:class:`SectorBounds` holds a box that contains every frame's G of the segment AND every point of
the recovery path after it, for ANY start heading in the sector. A box that fits inside the tank
therefore proves both "safe" and "ends recoverable" at once: the path then fits exactly from
the segment's end, where ``recovery_move`` finds it (a conservative test: it may refuse a move
that would fit, never allow one that does not). Why the sector box holds: a local point p placed
at heading h within half a sector width (delta / 2) of the sector's centre lies within
2 |p_xz| sin(delta / 4) of p placed at the centre, which widens the box horizontally; each point
also carries a pad (the footprint radius that covers the frames between footprint samples, or an
orbit's radius around its centre).

Mirrored moves need no table of their own: the mirror image of every recovery path of a joint
state is a recovery path of the mirrored state (where the mirrored move ends), so a mirrored
segment followed by some path fits the room [lower, upper] around G exactly when the captured
segment followed by some path fits the room mirrored in y about G.
:func:`move_allowed` swaps the room's y rows for mirrored candidates.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from aquarium.motion.scheduler_database import (
    SegmentDatabase,
    move_segment,
)
from aquarium.motion.table_test import (
    EMPTY,
    LARGEST,
    QUANTUM_M,
    ROUNDING_QUANTA,
    allowed_moves,
)
from aquarium.pose import rotate_y, wrap_angle

if TYPE_CHECKING:  # the recovery module builds on this one
    from aquarium.motion.scheduler_recovery import RecoveryPaths

# 2 degree sectors: the box of a point 0.8 m away (a fast fish's whole recovery path) grows by
# only 2 * 0.8 * sin(0.5 deg) = 1.4 cm, so the conservative test refuses few moves that fit.
N_SECTORS = 180


def heading_sector(heading: np.ndarray, n_sectors: int = N_SECTORS) -> np.ndarray:
    """Sector index (...,) int64 of headings (..., radians, any turn): sector j covers
    [-pi + j delta, -pi + (j+1) delta) with delta = 2 pi / n_sectors."""
    # Counting sectors from -pi and wrapping the integer index is cheaper than wrapping the
    # angle (numpy's float remainder is slow) and needs no clipping.
    u = np.floor(np.multiply(heading, n_sectors / (2 * np.pi)) + n_sectors / 2)
    return u.astype(np.int64) % n_sectors


def end_state(
    database: SegmentDatabase,
    start: np.ndarray,
    heading: np.ndarray,
    move: np.ndarray,
    scale: np.ndarray,
    cos: np.ndarray | None = None,
    sin: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """G (n, 3) and heading (n,) at the last frame of each move (n,) placed at its start state.

    ``cos``/``sin`` of ``heading`` may be passed when the caller has them.
    """
    cos = np.cos(heading) if cos is None else cos
    sin = np.sin(heading) if sin is None else sin
    offset = rotate_y(database.move_end_position(move), cos, sin)
    turn = database.end_heading[move_segment(move)]
    return start + scale[:, None] * offset, wrap_angle(heading + turn)


def move_table(database: SegmentDatabase) -> np.ndarray:
    """(S, W) int64: the moves starting in each joint state (captured or mirrored, as the
    graph's pitch rule allows), padded with -1."""
    counts = np.diff(database.state_start)
    table = np.full((len(counts), max(1, int(counts.max()))), -1, dtype=np.int64)
    for s, n in enumerate(counts):
        table[s, :n] = database.state_moves[database.state_start[s] : database.state_start[s + 1]]
    return table


# --------------------------------------------------------------------------------------------
# the per-frame test: one box per (segment, heading sector, recovery path)


@dataclass
class SectorBounds:
    """Per segment, start heading sector and recovery path of the bin the segment ends in, a box
    relative to the start G (library units, m) holding every frame's G of the segment and every
    point of the recovery path after it, for any start heading in the sector.

    Attributes
    ----------
    table : (C * J, 6, P) int16; row ``c * J + j`` holds segment c in sector j, its rows 0-2
        the boxes' lower corners (x, y, z) and rows 3-5 their upper corners negated, in
        ``QUANTUM_M``, so that a box fits when ``scale * QUANTUM_M * table >= room`` in all six
        (see :func:`move_allowed`). Laid out so that one lookup reads one contiguous block
        (6 P values): a captured library's table is megabytes, and random lookups into it are
        bound by memory, not arithmetic. Values are rounded down (outwards: still
        conservative), and a box too large for the range is stored as a path slot the bin does
        not fill: ``EMPTY``, which never fits.
    n_sectors : J.
    """

    table: np.ndarray
    n_sectors: int

    def __post_init__(self):
        self.table = np.ascontiguousarray(self.table, dtype=np.int16)


def _sector_boxes(points: np.ndarray, pad: np.ndarray, n_sectors: int):
    """Boxes lo, hi (..., J, 3) holding ``points`` (..., M, 3) grown by ``pad`` (..., M, 3),
    placed at any heading of each of the J sectors."""
    delta = 2 * np.pi / n_sectors
    centre = -np.pi + (np.arange(n_sectors) + 0.5) * delta  # (J,)
    cos, sin = np.cos(centre)[:, None], np.sin(centre)[:, None]  # (J, 1)
    px, pz = points[..., None, :, 0], points[..., None, :, 2]  # (..., 1, M)
    arc = 2 * np.hypot(px, pz) * np.sin(delta / 4)
    grow_x, grow_z = pad[..., None, :, 0] + arc, pad[..., None, :, 2] + arc
    # pose.rotate_y per sector, x and z apart: the height does not depend on the heading, and
    # rotate_y's stacked (..., J, M, 3) result made the table several times slower to build.
    x = cos * px + sin * pz  # (..., J, M)
    z = cos * pz - sin * px
    shape = x.shape[:-1]
    y_lo = np.broadcast_to((points[..., 1] - pad[..., 1]).min(axis=-1)[..., None], shape)
    y_hi = np.broadcast_to((points[..., 1] + pad[..., 1]).max(axis=-1)[..., None], shape)
    lo = np.stack([(x - grow_x).min(axis=-1), y_lo, (z - grow_z).min(axis=-1)], axis=-1)
    hi = np.stack([(x + grow_x).max(axis=-1), y_hi, (z + grow_z).max(axis=-1)], axis=-1)
    return lo, hi


def sector_bounds(
    database: SegmentDatabase,
    paths: RecoveryPaths,
    n_sectors: int = N_SECTORS,
    chunk: int = 16,
) -> SectorBounds:
    """The move table: segment footprint and recovery paths after it, per heading sector.

    Built ``chunk`` segments at a time (vectorised over them, temporaries stay small)."""
    db = database
    n_paths = paths.n_paths
    # (C, J, P, 6) while building: lower corner, then the negated upper corner.
    boxes = np.full((db.n_segments, n_sectors, n_paths, 6), EMPTY, dtype=np.int16)
    for first in range(0, db.n_segments, chunk):
        c = np.arange(first, min(first + chunk, db.n_segments))
        b = db.end_state[c]  # captured end state; a mirrored move's paths are the mirrors
        turn = db.end_heading[c][:, None, None]
        # The paths of each segment's end bin, moved into the segment's start frame (n, P, M, 3).
        after = db.end_position[c][:, None, None, :] + rotate_y(
            paths.points[b], np.cos(turn), np.sin(turn)
        )
        # The segment's own box is shared by every path after it: computed once (n, J, 3).
        radius = np.broadcast_to(db.footprint_radius[c][:, None, None], db.footprint[c].shape)
        own_lo, own_hi = _sector_boxes(db.footprint[c], radius, n_sectors)
        lo, hi = _sector_boxes(after, paths.pad[b], n_sectors)  # (n, P, J, 3)
        lo = np.minimum(lo, own_lo[:, None])
        hi = np.maximum(hi, own_hi[:, None])
        corners = np.concatenate([lo, -hi], axis=-1).transpose(0, 2, 1, 3)  # (n, J, P, 6)
        valid = paths.first[b] >= 0  # (n, P): a path slot the bin fills
        boxes[c] = np.where(valid[:, None, :, None], _quantise_down(corners), EMPTY)
    table = boxes.reshape(-1, n_paths, 6).transpose(0, 2, 1)
    return SectorBounds(np.ascontiguousarray(table), n_sectors)


def _quantise_down(values: np.ndarray) -> np.ndarray:
    """int16 codes q with ``q * QUANTUM_M <= values`` (m, float64); below the range, EMPTY."""
    q = np.floor(values / QUANTUM_M - ROUNDING_QUANTA)
    return np.where(q > EMPTY, np.minimum(q, LARGEST), EMPTY).astype(np.int16)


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
    move: np.ndarray,
) -> np.ndarray:
    """The tank rule by table lookup: each candidate move is safe AND ends recoverable.

    Parameters
    ----------
    room : (6, n) float64 from :func:`box_room` for n start states.
    scale : (n,) fish body length over the library's (positive).
    sector : (n,) int64 start heading sectors (:func:`heading_sector`).
    move : (n,) or (n, W) int64 moves (>= 0): one or W candidates per state.

    Returns bool, shaped like ``move``: some recovery path's box (segment included) fits
    (:func:`aquarium.motion.table_test.allowed_moves`). ``scale * QUANTUM_M * box >= room`` is
    tested as ``box >= room / scale`` with the right side quantised up (still conservative,
    and no product per candidate); a mirrored candidate tests the captured segment's boxes
    against the room mirrored in y (rows 1 and 4 swapped, see the module docstring).
    """
    moves = move.reshape(len(sector), -1)
    return allowed_moves(bounds.table, bounds.n_sectors, room, scale, sector,
                         moves).reshape(move.shape)


@dataclass(frozen=True)
class TankRule:
    """The tank rule as a planner sees it: the moves of each joint state and the table test.

    Attributes
    ----------
    database : the packed core segments.
    successors : (S, W) int64, the moves starting in each joint state, padded with -1
        (:func:`move_table`).
    bounds : the per-sector table (:func:`sector_bounds`).
    """

    database: SegmentDatabase
    successors: np.ndarray
    bounds: SectorBounds

    def allowed(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        scale: np.ndarray,
        start: np.ndarray,
        heading: np.ndarray,
        move: np.ndarray,
    ) -> np.ndarray:
        """(n,) or (n, W) bool: moves ``move`` from start states (G ``start`` (n, 3) m, heading
        (n,) rad) of fish with boxes ``lower``/``upper`` (n, 3) and scales (n,) pass the rule;
        padding (-1) never does."""
        room = box_room(lower, upper, start)
        ok = move_allowed(self.bounds, room, scale, heading_sector(heading), np.maximum(move, 0))
        return ok & (move >= 0)

    def options(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        scale: np.ndarray,
        start: np.ndarray,
        heading: np.ndarray,
        state: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """All moves (n, W) of joint states ``state`` (n,) (padded -1) and the rule (n, W)."""
        options = self.successors[state]
        return options, self.allowed(lower, upper, scale, start, heading, options)


# Seeded starts over which acceptance_rates averages, and how many are tested at once.
ACCEPTANCE_STARTS = 1024
ACCEPTANCE_CHUNK = 128


def acceptance_rates(rule: TankRule, lower: np.ndarray, upper: np.ndarray,
                     scale: float) -> np.ndarray:
    """(2 C,) float64: the fraction of starts (G uniform in the box [lower, upper] (3,) m,
    heading uniform; seeded) from which each move passes the tank rule, for a fish of
    ``scale``. Moves that travel far, or end in states whose recovery paths are large, are
    allowed less often: a uniform choice among allowed moves then takes them less often than
    the source did."""
    rng = np.random.default_rng(0)
    moves = np.arange(2 * rule.database.n_segments, dtype=np.int64)
    passed = np.zeros(len(moves))
    for first in range(0, ACCEPTANCE_STARTS, ACCEPTANCE_CHUNK):
        n = min(ACCEPTANCE_CHUNK, ACCEPTANCE_STARTS - first)
        start = lower + rng.uniform(0.0, 1.0, (n, 3)) * (upper - lower)
        heading = rng.uniform(-np.pi, np.pi, n)
        ok = rule.allowed(np.broadcast_to(lower, (n, 3)), np.broadcast_to(upper, (n, 3)),
                          np.full(n, scale), start, heading,
                          np.broadcast_to(moves, (n, len(moves))))
        passed += ok.sum(axis=0)
    return passed / ACCEPTANCE_STARTS
