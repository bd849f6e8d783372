"""Recovery: manoeuvres a fish can repeat for ever inside a bounded region, and the paths to them.

The tank rule (:mod:`aquarium.motion.scheduler_tank`) lets a fish take a segment only if it ends
in a state from which a *recovery path* fits inside the tank. A recovery path ends in an *orbit*
that a fish can repeat for ever without leaving a region known in advance.

Orbits are short cycles of the move graph (:mod:`aquarium.motion.graph`: a joint joins a
move's end state, speed bin and pitch class, to the next one's begin state): a *lap* of one to
``MAX_CYCLE_LENGTH`` moves ``m_0 -> ... -> m_{n-1}``, then the same lap mirrored, and so on, so
the lap must end in the mirror image of the state it began in (see below for why mirrored). In
captured motion a single segment rarely follows itself: turns start slow and end fast (the tail
beats accelerate), glides start fast and end slow, so the cycles are turn -> glide -> turn ...;
hence cycles, not single segments.

Horizontally, one lap of a cycle is a rigid motion of the plane: a rotation by the summed
heading change Theta about a fixed point (the centre) whenever Theta is not 0 mod 2 pi (we ask
``|wrap(Theta)| >= MIN_ORBIT_TURN_RAD``). Every lap is the first lap rotated about that centre,
so every frame of every lap, for ever, lies in the disc around the centre whose radius is the
largest distance of a first-lap frame from it. (Theta near pi, a U-turn and a glide, is fine:
the laps alternate between two mirror-image positions.)

Vertically, captured segments climb or dive a little, so a lap changes the height by some A that
is almost never exactly 0, and repeating it would drift for ever. So the laps alternate between
the captured segments and their vertical mirror images (moves, see
:mod:`aquarium.motion.scheduler_database`): lap 2 undoes the height change of lap 1 exactly, and
the height sequence is periodic with period two laps. The horizontal path is the same for both
kinds of lap, so the disc still holds. The heights ever visited, from a start at any segment of
the cycle, are those of the next two laps: a band known in advance. (The alternative, accepting
cycles whose |A| is below a tolerance, cannot prove "for ever": n laps drift by n A.)

A cycle of n moves gives n *phases*, the same orbit entered at each of its moves; each phase
is a recovery path of the joint state its first move begins in (parity +1, the lap as listed),
and its mirror image (parity -1, band negated) one of the mirrored state. The rest of a phase
after its first move is the next phase (parity kept, or flipped when the lap wraps), whose disc
is the same set and whose band lies inside the same world heights, so it fits wherever the phase
fitted. States where no kept cycle starts reach one through *steps*: a move to a state closer to
an orbit, followed by a path of that state. Every kept set of paths is therefore closed under
taking the tail, and the paths of a state's mirror image are its paths mirrored, which the tank
rule's induction and its mirrored-move test rely on.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from aquarium.motion.recovery_room import path_room
from aquarium.motion.scheduler_database import (
    SegmentDatabase,
    move_flip,
    move_segment,
    place_move_points,
)
from aquarium.pose import rotate_y, wrap_angle

# A lap must turn by at least this much: a smaller turn circles too wide to help.
MIN_ORBIT_TURN_RAD = np.radians(10.0)
# Cycles of up to this many segments are tried (turn + glide needs 2; 3 covers a bin cycle such
# as slow -> cruising -> fast -> slow).
MAX_CYCLE_LENGTH = 3
# Segments per (begin bin, end bin) pair tried in cycles of 2 or more (a third each of left
# turns, right turns and straight segments, the most promising first, see _shortlist) ...
CYCLE_CANDIDATES = 24
# ... fewer when a cycle length would give more candidate cycles than this.
CYCLE_BUDGET = 20_000
# A segment turning less than this (rad) counts as straight when shortlisting.
STRAIGHT_RAD = np.radians(5.0)
# Orbit phases kept per pair of mirror-image joint states and side of the centre (left /
# right): with both parities, at most 2 * 2 * ORBITS_PER_SIDE recovery paths per state.
ORBITS_PER_SIDE = 1
# Recovery paths kept per joint state (the union over them decides "recoverable"); more paths
# allow more moves near the glass, each costs one box per (segment, sector) in the move table.
# Measured on the swimmer-derived default library, from random starts in the default tank: with
# 4 paths a move ending in the fast speed bin was allowed 0.23 of the time against 0.65 for the
# cruising bin (a level state's 4 slots hold its two orbit phases and their mirror images, so
# the fast one had no room for a step into a slower, tighter orbit), with 8 paths 0.43; walks
# then swim fast as often as their source (speed KS 0.12 -> 0.06-0.10) for no measurable cost
# in benchmarks/scheduler.py (the test reads 8 booleans as one word).
MAX_PATHS = 8


@dataclass
class Orbits:
    """The kept recovery cycles, one row per phase, for parity +1 (the phase's first lap as
    captured); parity -1 is the mirror image, with the band ``[-high, -low]``.

    Attributes
    ----------
    cycles : the kept cycles, tuples of moves (one lap; the next lap is its mirror image),
        best first.
    first : (Q,) int64, the move each phase starts with (parity +1).
    begin_state : (Q,) int64, the joint state it begins in (as captured: parity +1).
    centre : (Q, 3) float64, the orbit's centre relative to the phase's start (local frame of
        its first segment, library units, m; y = 0).
    radius : (Q,) float64, horizontal radius around the centre holding every frame for ever (m).
    low, high : (Q,) float64, lowest and highest G height for ever, relative to the start (m).
    turn : (Q,) float64, the heading change of one lap, wrapped (rad; positive: left).
    side : (Q,) int64, 0 where the centre lies to the left of the start heading, 1 right.
    cycle : (Q,) int64, index into ``cycles``; phase : (Q,) int64, position in the cycle.
    """

    cycles: list[tuple[int, ...]]
    first: np.ndarray
    begin_state: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    low: np.ndarray
    high: np.ndarray
    turn: np.ndarray
    side: np.ndarray
    cycle: np.ndarray
    phase: np.ndarray


@dataclass
class _Geometry:
    """One lap of N cycles of n segments, in the frame of the start of segment 0 (m, rad).

    start_xz : (N, n + 1, 2) horizontal start of each segment (and the lap's end);
    start_heading : (N, n + 1); turn : (N,) wrapped lap heading change; centre : (N, 2) fixed
    point (valid where ``|turn| >= MIN_ORBIT_TURN_RAD``); radius : (N,); heights of the 3 n
    segments from segment 0 with parity +1: start_y (N, 3 n + 1), low_y, high_y (N, 3 n).
    """

    start_xz: np.ndarray
    start_heading: np.ndarray
    turn: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    start_y: np.ndarray
    low_y: np.ndarray
    high_y: np.ndarray

    def phase_centre(self, phase: int) -> np.ndarray:
        """(N, 2) the centre (x, z) seen from the start of ``phase``: R_y(-h) (q - o)."""
        h = self.start_heading[:, phase]
        rel = self.centre - self.start_xz[:, phase]
        co, si = np.cos(h), np.sin(h)
        return np.stack([co * rel[:, 0] - si * rel[:, 1], co * rel[:, 1] + si * rel[:, 0]], -1)

    def band(self, phase: int) -> tuple[np.ndarray, np.ndarray]:
        """(N,) lowest and highest height for ever from ``phase`` (parity +1), relative to its
        start. The height sequence has period two laps (2 n segments) and the start is inside
        the first lap, so the window of 2 n segments from the phase holds every height."""
        n = self.low_y.shape[1] // 3
        window = slice(phase, phase + 2 * n)
        y0 = self.start_y[:, phase]
        return self.low_y[:, window].min(axis=1) - y0, self.high_y[:, window].max(axis=1) - y0


def _cycle_geometry(db: SegmentDatabase, cycles: np.ndarray) -> _Geometry:
    """Lap geometry of ``cycles`` (N, n) moves (see :class:`_Geometry`)."""
    moves = cycles
    cycles = move_segment(moves)
    count, n = cycles.shape
    xz = np.zeros((count, n + 1, 2))
    heading = np.zeros((count, n + 1))
    for k in range(n):
        seg = cycles[:, k]
        step = rotate_y(db.end_position[seg], np.cos(heading[:, k]), np.sin(heading[:, k]))
        xz[:, k + 1] = xz[:, k] + step[:, [0, 2]]
        heading[:, k + 1] = heading[:, k] + db.end_heading[seg]
    turn = wrap_angle(heading[:, n])
    # Fixed point q = d + R q of the lap p -> d + R(Theta) p, with R acting on (x, z) as
    # rotate_y does: (I - R)^-1 = [[1 - cos, sin], [-sin, 1 - cos]] / (2 - 2 cos).
    co, si = np.cos(turn), np.sin(turn)
    det = np.where(np.abs(turn) >= MIN_ORBIT_TURN_RAD, 2.0 - 2.0 * co, 1.0)
    dx, dz = xz[:, n, 0], xz[:, n, 1]
    centre = np.stack([((1 - co) * dx + si * dz) / det, (-si * dx + (1 - co) * dz) / det], -1)
    radius = np.zeros(count)
    for k in range(n):
        seg = cycles[:, k]
        points = db.track[seg]  # (N, L, 3), every frame (padding repeats the last)
        placed = rotate_y(points, np.cos(heading[:, k])[:, None], np.sin(heading[:, k])[:, None])
        x = xz[:, k, 0, None] + placed[..., 0]
        z = xz[:, k, 1, None] + placed[..., 2]
        far = np.hypot(x - centre[:, 0, None], z - centre[:, 1, None]).max(axis=1)
        radius = np.maximum(radius, far)
    # Heights over three laps, laps alternating captured (+1) and mirrored (-1).
    start_y = np.zeros((count, 3 * n + 1))
    low_y, high_y = np.zeros((count, 3 * n)), np.zeros((count, 3 * n))
    for k in range(3 * n):
        seg = cycles[:, k % n]
        flip = (1.0 if (k // n) % 2 == 0 else -1.0) * move_flip(moves[:, k % n])
        a, b = flip * db.y_low[seg], flip * db.y_high[seg]
        low_y[:, k] = start_y[:, k] + np.minimum(a, b)
        high_y[:, k] = start_y[:, k] + np.maximum(a, b)
        start_y[:, k + 1] = start_y[:, k] + flip * db.end_position[seg, 1]
    return _Geometry(xz, heading, turn, centre, radius, start_y, low_y, high_y)


def _lexicographic_le(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N,) bool: row a[i] <= row b[i] in lexicographic order, rows of (N, n) int arrays."""
    differs = a != b
    first = differs.argmax(axis=1)
    rows = np.arange(len(a))
    return ~differs.any(axis=1) | (a[rows, first] < b[rows, first])


def _canonical_rows(cycles: np.ndarray) -> np.ndarray:
    """(N,) bool: the row is the least of its rotations and not one segment repeated (for a
    cycle whose bins are all equal, its rotations are candidates of the same bin cycle)."""
    keep = ~(cycles == cycles[:, :1]).all(axis=1)
    for shift in range(1, cycles.shape[1]):
        keep &= _lexicographic_le(cycles, np.roll(cycles, -shift, axis=1))
    return keep


def _shortlist(db: SegmentDatabase, members: np.ndarray, size: int) -> np.ndarray:
    """Up to ``size`` of the moves ``members``, a third each of left turns, right turns and
    straight segments: the straight ones that stray least from their start (they lengthen a lap
    least), the turns with the smallest circle they would swim alone (reach / |sin(turn / 2)|,
    so a full loop, which nets no turn, comes last)."""
    seg = move_segment(members)
    turn = wrap_angle(db.end_heading[seg])
    straight = np.abs(turn) < STRAIGHT_RAD
    circle = db.reach[seg] / np.maximum(np.abs(np.sin(turn / 2)), 0.05)
    keep = []
    for group, key in ((turn >= STRAIGHT_RAD, circle), (turn <= -STRAIGHT_RAD, circle),
                       (straight, db.reach[seg])):
        pick = np.flatnonzero(group)
        keep.append(members[pick[np.argsort(key[pick], kind="stable")[: max(1, size // 3)]]])
    return np.concatenate(keep)


def candidate_cycles(db: SegmentDatabase, length: int) -> np.ndarray:
    """(N, length) int64 candidate cycles of moves, each orbit once (not its rotations).

    A lap m_0 .. m_{n-1} is followed by its mirror image, so its joints are m_k -> m_{k+1} and,
    at the wrap, m_{n-1} -> mirror(m_0): the lap must end in the mirror image of the state it
    began in (for a level pitch class that is the same state). Cycles follow canonical state
    sequences (the least of the 2 n windows of the sequence followed by its mirror image, whose
    joints all have moves); each step draws from a shortlist of its (begin, end) state pair,
    shorter when there are many state sequences so that N stays near ``CYCLE_BUDGET``.
    """
    n_states = db.n_states
    mirror = db.mirror_state
    moves = np.arange(2 * db.n_segments, dtype=np.int64)
    pair = db.move_begin_state(moves) * n_states + db.move_end_state(moves)
    groups = {int(p): moves[pair == p] for p in np.unique(pair)}
    states = np.unique(db.move_begin_state(moves)).tolist()
    tuples = []
    for seq in itertools.product(states, repeat=length):
        wrap = int(mirror[seq[0]])
        joints = [seq[k] * n_states + (seq[k + 1] if k + 1 < length else wrap)
                  for k in range(length)]
        if not all(j in groups for j in joints):
            continue
        both = seq + tuple(int(mirror[v]) for v in seq)
        both = both + both
        if seq == min(both[k : k + length] for k in range(2 * length)):
            tuples.append(joints)
    if not tuples:
        return np.zeros((0, length), dtype=np.int64)
    per_step = int((CYCLE_BUDGET / len(tuples)) ** (1.0 / length))
    # Single segments are cheap: try all of them (up to the budget).
    size = max(3, per_step if length == 1 else min(per_step, CYCLE_CANDIDATES))
    out = []
    for joints in tuples:
        lists = [_shortlist(db, groups[j], size) for j in joints]
        grid = np.stack(np.meshgrid(*lists, indexing="ij"), axis=-1).reshape(-1, length)
        if len(set(joints)) == 1 and length > 1:
            grid = grid[_canonical_rows(grid)]
        out.append(grid)
    return np.concatenate(out).astype(np.int64)


def find_orbits(
    database: SegmentDatabase,
    max_radius: float = np.inf,
    max_height: float = np.inf,
    per_side: int = ORBITS_PER_SIDE,
) -> Orbits:
    """Choose the recovery cycles: per pair of mirror-image joint states and side, the
    ``per_side`` tightest orbit phases (smallest radius plus band height), where the side is
    that of the orbit's centre seen from the phase's start (a fish by a wall on its left needs
    an orbit on its right).

    Cycles whose disc is wider than ``max_radius`` or whose band is taller than ``max_height``
    (library units, m: what the tank leaves for the largest fish) can never fit and are left
    out. A cycle is kept whole (all its phases) or not at all, which keeps paths closed under
    taking the tail.
    """
    db = database
    found: list[tuple[float, tuple[int, ...], tuple[int, ...]]] = []  # (score, cycle, sides)
    for length in range(1, MAX_CYCLE_LENGTH + 1):
        cycles = candidate_cycles(db, length)
        if not len(cycles):
            continue
        geo = _cycle_geometry(db, cycles)
        low, high = geo.band(0)
        height = high - low
        valid = (
            (np.abs(geo.turn) >= MIN_ORBIT_TURN_RAD)
            & (geo.radius <= max_radius)
            & (height <= max_height)
        )
        score = geo.radius + height
        sides = np.stack([geo.phase_centre(k)[:, 1] > 0 for k in range(length)], -1).astype(int)
        for i in np.flatnonzero(valid):
            found.append((float(score[i]), tuple(int(c) for c in cycles[i]),
                          tuple(int(v) for v in sides[i])))
    # Best first; ties by shorter cycle, then by segment positions (deterministic).
    found.sort(key=lambda item: (item[0], len(item[1]), item[1]))
    # Counted per pair of mirror-image states: a phase is a path of its begin state, its mirror
    # image one of the mirrored state (see build_paths).
    count = np.zeros((db.n_states, 2), dtype=np.int64)
    kept: list[tuple[int, ...]] = []
    for _, cycle, sides in found:
        add = np.zeros_like(count)
        begin = db.move_begin_state(np.array(cycle, dtype=np.int64))
        np.add.at(add, (np.minimum(begin, db.mirror_state[begin]), list(sides)), 1)
        if np.all(count + add <= per_side):
            count += add
            kept.append(cycle)
    return _orbit_phases(db, kept)


def _orbit_phases(db: SegmentDatabase, cycles: list[tuple[int, ...]]) -> Orbits:
    """The phases of ``cycles`` as :class:`Orbits` rows (cycle order, then phase)."""
    rows: dict[str, list] = {k: [] for k in ("first", "centre", "radius", "low", "high", "turn",
                                              "cycle", "phase")}
    for index, cycle in enumerate(cycles):
        geo = _cycle_geometry(db, np.array([cycle], dtype=np.int64))
        for phase, seg in enumerate(cycle):
            x, z = geo.phase_centre(phase)[0]
            low, high = geo.band(phase)
            rows["first"].append(seg)
            rows["centre"].append([x, 0.0, z])
            rows["radius"].append(geo.radius[0])
            rows["low"].append(low[0])
            rows["high"].append(high[0])
            rows["turn"].append(geo.turn[0])
            rows["cycle"].append(index)
            rows["phase"].append(phase)
    first = np.array(rows["first"], dtype=np.int64)
    centre = np.array(rows["centre"], dtype=np.float64).reshape(-1, 3)
    return Orbits(
        cycles=cycles,
        first=first,
        begin_state=db.move_begin_state(first),
        centre=centre,
        radius=np.array(rows["radius"], dtype=np.float64),
        low=np.array(rows["low"], dtype=np.float64),
        high=np.array(rows["high"], dtype=np.float64),
        turn=np.array(rows["turn"], dtype=np.float64),
        side=(centre[:, 2] > 0).astype(np.int64),
        cycle=np.array(rows["cycle"], dtype=np.int64),
        phase=np.array(rows["phase"], dtype=np.int64),
    )


@dataclass
class RecoveryPaths:
    """Per joint state, up to P recovery paths, each as its first move and the points that must
    fit inside the box allowed for G when the path starts at that joint state.

    A path is an orbit phase, or a chain of steps (each one state closer to an orbit) followed by
    one. Its points, in the local frame of the path's start (G at the origin, heading 0, library
    units), are the footprints of its steps and the orbit's disc: the orbit's centre at the
    band's lowest and highest height, padded horizontally by its radius. The paths of the
    mirrored state are these mirrored (first move mirrored, points' y negated), slot by slot; a
    self-mirror state's come in pairs (slots 2 i and 2 i + 1). The rest of a kept path after its
    first move is a kept path of the state that move ends in.

    Attributes
    ----------
    first : (B, P) int64, the first move of each path, -1 pad.
    points : (B, P, M, 3) float64, local points (m); padding repeats a point of the path.
    pad : (B, P, M, 3) float64, half-widths (x, y, z) of the box around each point (m); the
        horizontal ones are radii, so they survive rotation about y.
    orbits : the orbits the paths end in.
    """

    first: np.ndarray
    points: np.ndarray
    pad: np.ndarray
    orbits: Orbits

    def __post_init__(self):
        self.rim, self.rim_radius, self.height = _path_extents(self.points, self.pad)

    @property
    def n_paths(self) -> int:
        return self.first.shape[1]


def _path_extents(points: np.ndarray, pad: np.ndarray):
    """What a path's extent at any heading depends on, for points (B, P, M, 3) and pads
    (B, P, M, 3): the horizontal discs (centres (B, P, R, 2) x, z and radii (B, P, R)) that
    no other disc of the path contains, and the path's lowest and highest height (B, P, 2).

    Rotation about y leaves heights alone, and the extreme of a disc along any horizontal
    direction is never beyond that of a disc containing it, so these give the same extents as
    all the points, from the few on the path's rim (about a tenth of them here)."""
    height = np.stack([(points[..., 1] - pad[..., 1]).min(axis=-1),
                       (points[..., 1] + pad[..., 1]).max(axis=-1)], axis=-1)
    xz, radius = points[..., [0, 2]], pad[..., 0]
    gap = np.linalg.norm(xz[..., :, None, :] - xz[..., None, :, :], axis=-1)  # (B, P, M, M)
    inside = gap + radius[..., :, None] <= radius[..., None, :]
    # Of equal discs only the first is kept: i is dropped when inside a j that is not inside
    # i, or inside an equal j that comes before it.
    m = points.shape[2]
    earlier = np.arange(m)[:, None] > np.arange(m)[None, :]
    dropped = (inside & (~np.swapaxes(inside, -1, -2) | earlier)).any(axis=-1)  # (B, P, M)
    width = max(int((~dropped).sum(axis=-1).max()), 1)
    # The kept points first, padded by repeating the first kept one (which changes no extent).
    order = np.argsort(dropped, axis=-1, kind="stable")[..., :width]
    kept = np.take_along_axis(~dropped, order, axis=-1)
    order = np.where(kept, order, order[..., :1])
    centre = np.take_along_axis(xz, order[..., None], axis=2)
    return centre, np.take_along_axis(radius, order, axis=-1), height


def _state_distance(db: SegmentDatabase, has_orbit: np.ndarray) -> np.ndarray:
    """(S,) moves needed from each joint state to a state where an orbit starts (large: none)."""
    far = np.iinfo(np.int64).max // 2
    distance = np.where(has_orbit, 0, far)
    moves = np.arange(2 * db.n_segments, dtype=np.int64)
    begin, end = db.move_begin_state(moves), db.move_end_state(moves)
    for _ in range(db.n_states):
        np.minimum.at(distance, begin, distance[end] + 1)
    return distance


def build_paths(
    database: SegmentDatabase,
    orbits: Orbits,
    max_paths: int = MAX_PATHS,
    room: np.ndarray | None = None,
) -> RecoveryPaths:
    """Each joint state's recovery paths, at most ``max_paths`` per state: its orbit phases
    (best first), then steps (a move, then a kept path of the state it ends in) chosen to cover
    as many starts as possible (:func:`_most_covering`, over starts in a box of size ``room``
    (3,), library units, m). Mirror images go to the mirrored state: the paths of
    ``mirror_state[s]`` are those of ``s`` mirrored, slot by slot (a self-mirror state, a level
    pitch class, holds mirror pairs), which the move table relies on. States with no way to an
    orbit get none.

    A step leads to a state that comes strictly earlier in an order symmetric under mirroring
    (fewer moves to an orbit, then a tighter orbit, then a smaller |pitch class|), so the
    recursion ends and every kept path's tail is a kept path. Why steps also for states that
    have orbit phases: a pitched or fast state's orbits are the few cycles that pass through it,
    often wide ones, and a fish may take a move into that state only where one of its paths
    fits. With those alone, in the default tank, a climbing or diving move was allowed from 0.18
    of random starts against 0.50 for a level one, and walks kept level; one step into the state
    of the tightest orbit fits nearly wherever a level move does (0.50-0.56)."""
    db = database
    n_states = db.n_states
    mirror_state = db.mirror_state
    n_classes = int(mirror_state[0]) + 1
    tilt = np.abs(np.arange(n_states) % n_classes - n_classes // 2)
    half = max(1, max_paths // 2)
    base: dict[int, list[tuple[int, np.ndarray, np.ndarray]]] = {b: [] for b in range(n_states)}
    for q in range(len(orbits.first)):
        centre, r = orbits.centre[q], orbits.radius[q]
        points = np.array([[centre[0], orbits.low[q], centre[2]],
                           [centre[0], orbits.high[q], centre[2]]])
        entry = (int(orbits.first[q]), points, np.tile([r, 0.0, r], (2, 1)))
        base[int(orbits.begin_state[q])].append(entry)

    has_orbit = np.array([len(base[b]) + len(base[int(mirror_state[b])]) > 0
                          for b in range(n_states)])
    distance = _state_distance(db, has_orbit)
    # Where steps may lead: towards an orbit, then towards the tightest orbits (the smallest
    # radius plus band among a state's own and its mirror image's phases), then towards level.
    tightness = np.full(n_states, np.inf)
    np.minimum.at(tightness, orbits.begin_state, orbits.radius + orbits.high - orbits.low)
    tightness = np.minimum(tightness, tightness[mirror_state])
    keys = np.stack([distance, tightness, tilt], axis=1)
    order = np.unique(keys, axis=0, return_inverse=True)[1].reshape(-1)
    moves = np.arange(2 * db.n_segments, dtype=np.int64)
    move_begin, move_end = db.move_begin_state(moves), db.move_end_state(moves)
    starts = _sample_starts(room)
    memo: dict[int, list[tuple[int, np.ndarray, np.ndarray]]] = {}

    def paths_of(b: int) -> list[tuple[int, np.ndarray, np.ndarray]]:
        if b in memo:
            return memo[b]
        m = int(mirror_state[b])
        if m < b:
            memo[b] = [_mirrored(e) for e in paths_of(m)]
            return memo[b]
        own = list(base[b])
        if m != b:
            own += [_mirrored(e) for e in base[m]]
        slots = half if m == b else max_paths
        earlier = order[move_end[move_begin == b]] < order[b]
        if len(own) < slots and earlier.any():
            candidates = []
            for step in moves[move_begin == b][earlier]:
                seg = int(step) >> 1
                flip = np.array([1.0, -1.0 if step & 1 else 1.0, 1.0])
                footprint = db.footprint[seg] * flip
                radius = np.full_like(footprint, db.footprint_radius[seg])
                turn = db.end_heading[seg]
                step_end = db.end_position[seg] * flip
                for _, points, pad in paths_of(int(move_end[step])):
                    # The tail starts where the step ends: move its points into its start frame.
                    moved = step_end + rotate_y(points, np.cos(turn), np.sin(turn))
                    candidates.append((int(step), np.concatenate([footprint, moved]),
                                       np.concatenate([radius, pad])))
            own += _most_covering(own, candidates, slots - len(own), starts, room, m == b)
        if m == b:
            memo[b] = [e for entry in own[:half] for e in (entry, _mirrored(entry))]
        else:
            memo[b] = own[:max_paths]
        return memo[b]

    per_state = [paths_of(b) for b in range(n_states)]
    # Always max_paths slots (unfilled ones -1): the move test packs a state's P answers.
    width = max(max_paths, max(len(p) for p in per_state))
    n_points = max([len(points) for paths in per_state for _, points, _ in paths] or [1])
    first = np.full((n_states, width), -1, dtype=np.int64)
    points = np.zeros((n_states, width, n_points, 3))
    pad = np.zeros((n_states, width, n_points, 3))
    for b, paths in enumerate(per_state):
        for p, (move, pts, pd) in enumerate(paths):
            first[b, p] = move
            rows = np.minimum(np.arange(n_points), len(pts) - 1)  # repeat the last point
            points[b, p], pad[b, p] = pts[rows], pd[rows]
    return RecoveryPaths(first, points, pad, orbits)


# Seeded starts (G, heading) over which candidate recovery paths are compared.
COVER_SAMPLES = 256


def _mirrored(entry: tuple[int, np.ndarray, np.ndarray]) -> tuple[int, np.ndarray, np.ndarray]:
    """A path (first move, points (M, 3), pad (M, 3)) mirrored vertically."""
    move, points, pad = entry
    return move ^ 1, points * np.array([1.0, -1.0, 1.0]), pad


def _sample_starts(room: np.ndarray | None) -> tuple[np.ndarray, np.ndarray] | None:
    """``COVER_SAMPLES`` seeded starts: G (N, 3) uniform in the box [0, room] and headings (N,)
    uniform; None for an unbounded room."""
    if room is None or not np.all(np.isfinite(room)):
        return None
    rng = np.random.default_rng(0)
    return rng.uniform(0.0, 1.0, (COVER_SAMPLES, 3)) * room, rng.uniform(-np.pi, np.pi,
                                                                          COVER_SAMPLES)


def _fits(entries: list[tuple[int, np.ndarray, np.ndarray]], starts, room: np.ndarray
          ) -> np.ndarray:
    """(K, N) bool: each path's points (first move, points (M, 3), pad (M, 3)), grown by their
    pads, lie in [0, room] from each start."""
    g, heading = starts
    width = max(len(points) for _, points, _ in entries)
    # Paths padded to one length by repeating their last point (which changes no answer).
    points = np.stack([np.concatenate([p, np.repeat(p[-1:], width - len(p), 0)])
                       for _, p, _ in entries])  # (K, M, 3)
    pad = np.stack([np.concatenate([d, np.repeat(d[-1:], width - len(d), 0)])
                    for _, _, d in entries])
    # Heights do not depend on the heading: one test per path and start. Horizontally the
    # rotation of pose.rotate_y, x and z apart (K, N, M), which keeps this a fraction of the
    # scheduler's construction.
    fits = (g[None, :, 1] + (points[..., 1] - pad[..., 1]).min(axis=1)[:, None] >= 0) & (
        g[None, :, 1] + (points[..., 1] + pad[..., 1]).max(axis=1)[:, None] <= room[1])
    cos, sin = np.cos(heading)[None, :, None], np.sin(heading)[None, :, None]
    px, pz = points[:, None, :, 0], points[:, None, :, 2]
    for along, pad_along, axis in ((cos * px + sin * pz, pad[:, None, :, 0], 0),
                                   (cos * pz - sin * px, pad[:, None, :, 2], 2)):
        fits &= g[None, :, axis] + (along - pad_along).min(axis=2) >= 0
        fits &= g[None, :, axis] + (along + pad_along).max(axis=2) <= room[axis]
    return fits


def _extent(entry: tuple[int, np.ndarray, np.ndarray]) -> float:
    """How far the path strays from its start: the largest |point| + pad (m)."""
    _, points, pad = entry
    return float((np.abs(points) + pad).max())


def _most_covering(kept, candidates, count, starts, room, paired):
    """Up to ``count`` of ``candidates`` added greedily to the paths ``kept``, each time the one
    that fits from the most starts where none chosen so far fits (ties and an unbounded room:
    the most compact, :func:`_extent`). ``paired``: each path will be kept with its mirror
    image, so it covers where either fits."""
    order = sorted(range(len(candidates)), key=lambda i: _extent(candidates[i]))
    candidates = [candidates[i] for i in order]
    if starts is None or not candidates:
        return candidates[:count]

    def cover(entries):
        fits = _fits(entries, starts, room)
        return fits | _fits([_mirrored(e) for e in entries], starts, room) if paired else fits

    covered = np.zeros(len(starts[1]), dtype=bool)
    if kept:
        covered |= cover(kept).any(axis=0)
    fits = cover(candidates)
    chosen = []
    for _ in range(min(count, len(candidates))):
        gain = (fits & ~covered).sum(axis=1)
        gain[chosen] = -1
        best = int(gain.argmax())  # the first best: the most compact among equals
        chosen.append(best)
        covered |= fits[best]
    return [candidates[i] for i in chosen]


def recovery_move(
    paths: RecoveryPaths,
    lower: np.ndarray,
    upper: np.ndarray,
    start: np.ndarray,
    heading: np.ndarray,
    state: np.ndarray,
    scale: np.ndarray,
) -> np.ndarray:
    """The exact recoverability test, at the states' own headings (no sector widening).

    Parameters
    ----------
    lower, upper : (n, 3) corners of the allowed region for G (m).
    start : (n, 3) G (m); heading : (n,) rad; state : (n,) int64 joint states (speed bin
        and pitch class, :mod:`aquarium.motion.graph`); scale : (n,) fish body
        length over the library's.

    Returns (n,) int64: the first move of the first recovery path of the state's bin that fits
    inside [lower, upper] (taking it keeps the fish recoverable), -1 where none fits.
    """
    _, _, fits = _fitting_paths(paths, lower, upper, start, heading, state, scale)
    first = paths.first[state]  # (n, P)
    pick = first[np.arange(len(first)), fits.argmax(axis=1)]
    return np.where(fits.any(axis=1), pick, -1)


def recovery_slack(
    paths: RecoveryPaths,
    lower: np.ndarray,
    upper: np.ndarray,
    start: np.ndarray,
    heading: np.ndarray,
    state: np.ndarray,
    scale: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """How far (n, 3), (n, 3) m G ``start`` may move down and up each axis with a recovery
    path still fitting (the fitting path with the most room; arguments as
    :func:`recovery_move`); zeros where none fits."""
    slack_low, slack_high, fits = _fitting_paths(paths, lower, upper, start, heading, state,
                                                 scale)
    room = np.where(fits, np.minimum(slack_low.min(axis=-1), slack_high.min(axis=-1)), -np.inf)
    best = room.argmax(axis=1)
    rows = np.arange(len(best))
    found = fits[rows, best][:, None]
    return (np.where(found, slack_low[rows, best], 0.0),
            np.where(found, slack_high[rows, best], 0.0))


def _fitting_paths(paths, lower, upper, start, heading, state, scale):
    """:func:`_path_slack` and (n, P) bool: the state's recovery paths (filled slots) that
    fit inside the box."""
    return path_room(paths.rim, paths.rim_radius, paths.height, paths.first, lower, upper,
                     start, np.cos(heading), np.sin(heading), state, scale)


def _path_slack(paths, lower, upper, start, heading, state, scale):
    """Room (n, P, 3), (n, P, 3) m between each recovery path of ``state`` placed at
    ``start`` and ``heading`` and the box's lower and upper faces (negative: outside)."""
    return _fitting_paths(paths, lower, upper, start, heading, state, scale)[:2]


def fits_exactly(
    db: SegmentDatabase,
    paths: RecoveryPaths,
    lower: np.ndarray,
    upper: np.ndarray,
    start: np.ndarray,
    heading: np.ndarray,
    move: np.ndarray,
    scale: np.ndarray,
) -> np.ndarray:
    """(n,) bool: moves (n,) placed at G ``start`` (n, 3) m and ``heading`` (n,) rad keep every
    frame's G inside [lower, upper] (n, 3) and end where a recovery path fits (the tank rule's
    two conditions tested exactly, where its per-sector table is conservative: a fish a few mm
    off the floor may find every move refused by the table, pads and all, though some fit)."""
    segment = move_segment(move)
    g = place_move_points(db.track[segment], move, start, np.cos(heading), np.sin(heading),
                          scale)
    safe = np.all((g >= lower[:, None, :]) & (g <= upper[:, None, :]), axis=(1, 2))
    end = g[np.arange(len(move)), db.length[segment] - 1]
    end_heading = heading + db.end_heading[segment]
    recoverable = recovery_move(paths, lower, upper, end, end_heading,
                                db.move_end_state(move), scale) >= 0
    return safe & recoverable
