"""The scheduler: K fish, each chaining segments of the graph's core, stepped one frame at a time.

State is struct-of-arrays over fish: the core segment each fish is in, its frame in it, and the
placement of that segment (G and heading of its first pose in the world). A segment is placed so
that its first pose coincides with the previous segment's last pose (paper 4.2.1):
``G = origin + scale * R_y(heading) @ p`` and ``ry = heading + ry_local``, where ``scale`` is the
fish's body length over the library's (retargeting). The shared boundary pose is shown once: the
next segment starts from its second frame.

At a segment end a fish picks its next *move*, a graph successor placed as captured or mirrored
vertically (climb <-> dive, :mod:`aquarium.motion.scheduler_database`); the graph's joint state
(speed bin and pitch class, :mod:`aquarium.motion.graph`) decides which of the two each
successor may be, so the pitch continues across the joint. It picks among those that pass
the tank rule (:mod:`aquarium.motion.scheduler_tank`: safe, and ending in a recoverable state,
tested by one lookup per candidate in a per (segment, heading sector) table): at random (paper
4.2.2, by rejection sampling, which is uniform over the allowed moves), or,
while it seeks a control point, by the steering planner (:mod:`aquarium.motion.steering`). Only
fish at a segment end do selection work, all of them together in arrays; the per-frame work for
every fish is one row gather from the packed poses and its placement, written into preallocated
buffers.
"""

from __future__ import annotations

import numpy as np

from aquarium.errors import AquariumError
from aquarium.motion.graph import SegmentGraph, build_graph
from aquarium.motion.library import SegmentLibrary
from aquarium.motion.scheduler_database import (
    SegmentDatabase,
    build_database,
    move_flip,
    move_segment,
)
from aquarium.motion.scheduler_recovery import build_paths, find_orbits, recovery_move
from aquarium.motion.scheduler_tank import (
    box_room,
    end_state,
    heading_sector,
    move_allowed,
    move_table,
    rotate_y,
    sector_bounds,
)
from aquarium.pose import GX, GY, GZ, POSITION, RY, RZ
from aquarium.tank import DEFAULT_TANK, Tank

# G keeps this many body lengths off the glass, so the head stays in the water too.
WALL_MARGIN_BODY_LENGTHS = 0.3
# Random picks per fish before the exhaustive search over all its successors (a pick is
# allowed about one time in three in the benchmark's crowded tank, so 6 leave ~1 fish in 10).
REJECTION_DRAWS = 6
# Moves tested in the second round for a fish whose first draws all failed (see _choose_any).
SEARCH_MOVES = 32
START_TRIES = 200


class Scheduler:
    """Segment chaining for ``n_fish`` fish in a tank.

    Parameters
    ----------
    source : a SegmentLibrary (its graph is built here) or a prebuilt SegmentGraph.
    n_fish : K.
    tank : the tank G must stay inside.
    body_length : fish body length(s) in metres, scalar or (K,); default the library's.
    seed : seed of the random walk (``np.random.default_rng(seed)``).
    start : optional G of the first frame, (3,) for all fish or (K, 3), metres; default seeded
        positions inside the tank.
    wall_margin_bl : distance G keeps from the glass, in body lengths.

    Raises AquariumError when the start is outside the tank or no segment fits there, and when
    no short cycle of the library can circle inside the tank (no recovery orbit).

    Attributes (beyond the parameters): ``poses``, ``segment_ids``, ``labels``, ``moves``
    (K,) per fish; ``segment`` (core positions), ``flip`` (+1 captured, -1 mirrored), ``frame``,
    ``origin`` and ``heading`` of the current placement; ``orbits`` and ``paths``, the recovery
    manoeuvres (:mod:`aquarium.motion.scheduler_recovery`); ``recoveries`` and ``fallbacks``,
    counts of selections that took a recovery move and (never expected) a last resort.
    """

    def __init__(
        self,
        source: SegmentLibrary | SegmentGraph,
        n_fish: int,
        *,
        tank: Tank = DEFAULT_TANK,
        body_length: float | np.ndarray | None = None,
        seed: int = 0,
        start: np.ndarray | None = None,
        wall_margin_bl: float = WALL_MARGIN_BODY_LENGTHS,
    ):
        self.graph = source if isinstance(source, SegmentGraph) else build_graph(source)
        self.database: SegmentDatabase = build_database(self.graph)
        self.successors = move_table(self.database)
        self.tank = tank
        self.rng = np.random.default_rng(seed)
        k = int(n_fish)
        db = self.database
        length = db.body_length_m if body_length is None else body_length
        self.body_length = np.broadcast_to(np.asarray(length, dtype=np.float64), (k,)).copy()
        self.scale = self.body_length / db.body_length_m
        margin = (wall_margin_bl * self.body_length)[:, None]
        self.lower = tank.lower + margin  # (K, 3) the box G must stay in
        self.upper = tank.upper - margin
        if np.any(self.lower >= self.upper):
            raise AquariumError(
                f"tank {tank.width}x{tank.height}x{tank.depth} m is too small for fish of body "
                f"length {self.body_length.max():g} m"
            )
        # Orbits must fit the tank's inner box for the largest fish.
        room = (self.upper - self.lower) / self.scale[:, None]
        self.orbits = find_orbits(
            db, max_radius=float(room[:, [0, 2]].min() / 2), max_height=float(room[:, 1].min())
        )
        if not len(self.orbits.first):
            raise AquariumError(
                f"no cycle of the segment library turns tightly enough to circle inside the tank "
                f"{tank.width}x{tank.height}x{tank.depth} m (needed to keep fish inside it for "
                "ever); use a larger tank, smaller fish or a library with more turns"
            )
        self.paths = build_paths(db, self.orbits)
        self.bounds = sector_bounds(db, self.paths)
        self.frame_index = 0
        # Selections where no option passed the table test and a recovery path was taken.
        self.recoveries = 0
        # ... and where not even a recovery path fitted (a state the rule never produces).
        self.fallbacks = 0

        self.segment = np.zeros(k, dtype=np.int64)
        # +1 where the current segment is placed as captured, -1 where mirrored vertically.
        self.flip = np.ones(k)
        self._y_scale = np.ones(k)  # scale * flip, the factor on local heights
        self.frame = np.zeros(k, dtype=np.int64)
        self.origin = np.zeros((k, 3))
        self.heading = np.zeros(k)
        self.cos, self.sin = np.ones(k), np.zeros(k)
        self.next_origin = np.zeros((k, 3))  # placement of the segment after this one
        self.next_heading = np.zeros(k)
        # Packed pose row of each fish's current frame, and the row just past its segment.
        self._row = np.zeros(k, dtype=np.int64)
        self._end_row = np.zeros(k, dtype=np.int64)
        # Two pose buffers used in turn, so the previous frame's array stays valid for one
        # more advance; scratch rows for the placement.
        self._pose_buffers = (np.zeros((k, 9)), np.zeros((k, 9)))
        self._poses = self._pose_buffers[0]
        self._scratch = np.empty((3, k))
        self.steering = None
        self.target = np.full(k, -1, dtype=np.int64)
        self._place_start(start)
        self._update_pose()

    # ---------------------------------------------------------------------------------------
    # public state

    @property
    def n_fish(self) -> int:
        return len(self.segment)

    @property
    def poses(self) -> np.ndarray:
        """(K, 9) world poses of the current frame, radians (ry wrapped into [-pi, pi)).

        The array is reused: it is overwritten two ``advance()`` calls later; copy it to keep it.
        """
        return self._poses

    @property
    def segment_ids(self) -> np.ndarray:
        """(K,) library ids of the segments the fish are in."""
        return self.database.ids[self.segment]

    @property
    def labels(self) -> np.ndarray:
        """(K,) labels of the segments the fish are in."""
        return self.database.labels[self.segment]

    def set_control_points(
        self, points: np.ndarray, arrive_radius: float = 0.05, planner: str = "lookahead"
    ) -> None:
        """Make every fish seek ``points`` (m, 3) in order (paper 5.1); see ``target``."""
        from aquarium.motion.steering import Steering  # steering builds on this module

        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        outside = ~self.tank.contains(points)
        if outside.any():
            i = int(np.flatnonzero(outside)[0])
            raise AquariumError(
                f"control point {i} ({', '.join(f'{v:g}' for v in points[i])}) is outside the tank"
            )
        self.steering = Steering(self, points, arrive_radius, planner)
        self.target[:] = 0 if len(points) else -1
        self._check_arrivals()

    # ---------------------------------------------------------------------------------------
    # stepping

    def advance(self) -> np.ndarray:
        """Step every fish by one frame; returns the new poses (K, 9) (see ``poses``)."""
        db = self.database
        self.frame += 1
        self._row += 1
        ending = np.flatnonzero(self._row >= self._end_row)
        if len(ending):
            heading = self.next_heading[ending]
            self.origin[ending] = self.next_origin[ending]
            self.heading[ending] = heading
            self.cos[ending] = np.cos(heading)
            self.sin[ending] = np.sin(heading)
            chosen = self._choose(ending, db.move_end_state(self.moves[ending]))
            self._enter(ending, chosen, first_frame=1)
        self.frame_index += 1
        self._update_pose()
        self._check_arrivals()
        return self._poses

    @property
    def moves(self) -> np.ndarray:
        """(K,) the moves the fish are in: ``2 * segment + mirrored``."""
        return 2 * self.segment + (self.flip < 0)

    def allowed(
        self, fish: np.ndarray, start: np.ndarray, heading: np.ndarray, move: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The tank rule for (n,) moves of ``fish`` from explicit start states (G (n, 3) m,
        heading (n,) rad): the move is safe and ends in a recoverable state (see
        :mod:`aquarium.motion.scheduler_tank`).

        Returns ok (n,) bool, end G (n, 3) and end heading (n,).
        """
        scale = self.scale[fish]
        room = box_room(self.lower[fish], self.upper[fish], start)
        ok = move_allowed(self.bounds, room, scale, heading_sector(heading), move)
        end, end_heading = end_state(self.database, start, heading, move, scale)
        return ok, end, end_heading

    # ---------------------------------------------------------------------------------------
    # internals

    def _update_pose(self) -> None:
        """Place every fish's current local pose: ``G = origin + scale R_y(heading) F p`` with
        F = diag(1, flip, 1), ``ry = heading + ry_local``, ``rz = flip rz_local``; the bends are
        taken as they are."""
        poses = self._pose_buffers[self.frame_index % 2]
        # One gather of whole rows into the output buffer, then the placement in place with
        # (K,) scratch rows: no (K, 9) temporaries, and each placed column is written once.
        np.take(self.database.poses, self._row, axis=0, out=poses)
        x, y, z, ry = poses[:, GX], poses[:, GY], poses[:, GZ], poses[:, RY]
        a, b, c = self._scratch
        # R_y: x' = cos x + sin z (into a), z' = cos z - sin x (into c), before either is
        # overwritten; then scale and move to the origin.
        np.multiply(self.cos, x, out=a)
        np.multiply(self.sin, z, out=b)
        a += b
        np.multiply(self.cos, z, out=c)
        np.multiply(self.sin, x, out=b)
        c -= b
        a *= self.scale
        np.add(a, self.origin[:, 0], out=x)
        c *= self.scale
        np.add(c, self.origin[:, 2], out=z)
        np.multiply(y, self._y_scale, out=a)
        np.add(a, self.origin[:, 1], out=y)
        poses[:, RZ] *= self.flip
        # ry - 2 pi floor((ry + pi) / 2 pi) wraps into [-pi, pi) like wrap_angle, but floor is
        # several times cheaper than numpy's float remainder.
        np.add(ry, self.heading, out=c)
        np.add(c, np.pi, out=a)
        a *= 1 / (2 * np.pi)
        np.floor(a, out=a)
        a *= 2 * np.pi
        np.subtract(c, a, out=ry)
        self._poses = poses

    def _check_arrivals(self) -> None:
        if self.steering is not None:
            self.steering.check_arrivals(self._poses[:, POSITION])

    def _enter(self, fish: np.ndarray, move: np.ndarray, first_frame: int) -> None:
        """Start moves ``move`` (n,) for ``fish`` (n,) at their placement (origin, heading,
        cos, sin already set), shown from ``first_frame``."""
        db = self.database
        chosen = move_segment(move)
        self.segment[fish] = chosen
        self.flip[fish] = move_flip(move)
        self._y_scale[fish] = self.scale[fish] * self.flip[fish]
        self.frame[fish] = first_frame
        self._row[fish] = db.offset[chosen] + first_frame
        self._end_row[fish] = db.offset[chosen] + db.length[chosen]
        end, end_heading = end_state(
            self.database, self.origin[fish], self.heading[fish], move, self.scale[fish],
            self.cos[fish], self.sin[fish],
        )
        self.next_origin[fish] = end
        self.next_heading[fish] = end_heading

    def _choose(self, fish: np.ndarray, speed_bin: np.ndarray) -> np.ndarray:
        """Next move (n,) for ``fish`` (n,) at a segment end in ``speed_bin`` (n,)."""
        chosen = np.full(len(fish), -1, dtype=np.int64)
        steered = self.target[fish] >= 0
        if steered.any():
            chosen[steered] = self.steering.choose(fish[steered], speed_bin[steered])
        free = np.flatnonzero(~steered)
        if len(free):
            chosen[free] = self._choose_random(fish[free], speed_bin[free])
        return chosen

    def _candidates_allowed(self, fish: np.ndarray, candidates: np.ndarray) -> np.ndarray:
        """The tank rule (n, W) bool for candidate moves (n, W) of ``fish`` (n,) at their
        segment end (the placement in origin and heading)."""
        room = box_room(self.lower[fish], self.upper[fish], self.origin[fish])
        sector = heading_sector(self.heading[fish])
        return move_allowed(self.bounds, room, self.scale[fish], sector, candidates)

    def _choose_random(self, fish: np.ndarray, state: np.ndarray) -> np.ndarray:
        """A random allowed move (n,) for each of ``fish`` (n,) at a segment end in joint
        ``state`` (n,) (speed bin and pitch class: the moves listed there, captured or mirrored,
        are the ones whose first pitch continues the last one, see :mod:`aquarium.motion.graph`).

        Rejection sampling with all rounds in one batch: ``REJECTION_DRAWS`` uniform picks per
        fish are tested together and the first allowed one is taken, which is uniform over the
        allowed moves (as round-by-round rejection is) at the cost of one table test instead of
        one per round. Fish whose picks all fail go to a second round (:meth:`_choose_any`).
        """
        db = self.database
        n = len(fish)
        first_member = db.state_start[state][:, None]
        counts = db.state_start[state + 1][:, None] - first_member
        # floor(u count) with u uniform in [0, 1) is uniform over 0..count-1 (and < count
        # in floating point); it is several times cheaper than rng.integers with array bounds.
        draw = (self.rng.random((n, REJECTION_DRAWS)) * counts).astype(np.int64)
        moves = db.state_moves[first_member + draw]  # (n, REJECTION_DRAWS)
        ok = self._candidates_allowed(fish, moves)
        chosen = moves[np.arange(n), ok.argmax(axis=1)]
        rest = np.flatnonzero(~ok.any(axis=1))
        if len(rest):
            chosen[rest] = self._choose_any(fish[rest], state[rest])
        return chosen

    def _choose_any(self, fish: np.ndarray, speed_bin: np.ndarray) -> np.ndarray:
        """A uniform random allowed move (n,) of either kind, for fish whose preferred picks
        all failed (near the glass, where few moves are allowed).

        A bin with at most ``SEARCH_MOVES`` moves is searched whole. In a larger one (captured
        libraries have hundreds of segments per bin, too many to test for every such fish)
        ``SEARCH_MOVES`` uniform draws with replacement are tested and the first allowed one is
        taken, which is again uniform over the allowed moves. A fish with nothing found takes
        a recovery move (:meth:`_fallback`), which the rule guarantees.
        """
        db = self.database
        n_moves = db.state_start[speed_bin + 1] - db.state_start[speed_bin]
        chosen = np.empty(len(fish), dtype=np.int64)
        small = n_moves <= SEARCH_MOVES
        if small.any():
            # Small bins' moves all lie in the first SEARCH_MOVES columns of the table.
            options = self.successors[speed_bin[small], :SEARCH_MOVES]
            ok = self._candidates_allowed(fish[small], np.where(options >= 0, options, 0))
            chosen[small] = self.pick_allowed(fish[small], speed_bin[small], options,
                                              ok & (options >= 0))
        big = np.flatnonzero(~small)
        if len(big):
            f, b = fish[big], speed_bin[big]
            draw = (self.rng.random((len(big), SEARCH_MOVES)) * n_moves[big, None]).astype(np.int64)
            moves = self.successors[b[:, None], draw]
            ok = self._candidates_allowed(f, moves)
            pick = moves[np.arange(len(big)), ok.argmax(axis=1)]
            none = np.flatnonzero(~ok.any(axis=1))
            if len(none):
                pick[none] = self._fallback(f[none], b[none], moves[none])
            chosen[big] = pick
        return chosen

    def options(self, fish: np.ndarray, speed_bin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All moves (n, W) of fish at a segment end (padded -1) and the tank rule."""
        options = self.successors[speed_bin]
        ok = self._candidates_allowed(fish, np.where(options >= 0, options, 0))
        return options, ok & (options >= 0)

    def pick_allowed(
        self, fish: np.ndarray, speed_bin: np.ndarray, options: np.ndarray, ok: np.ndarray
    ) -> np.ndarray:
        """A uniform random allowed option per row; rows with none fall back (see below)."""
        keys = np.where(ok, self.rng.random(ok.shape), -1.0)
        chosen = options[np.arange(len(options)), keys.argmax(axis=1)]
        stuck = np.flatnonzero(~ok.any(axis=1))
        if len(stuck):
            chosen[stuck] = self._fallback(fish[stuck], speed_bin[stuck], options[stuck])
        return chosen

    def _fallback(
        self, fish: np.ndarray, speed_bin: np.ndarray, options: np.ndarray
    ) -> np.ndarray:
        """No option passes the table test (it is conservative, so a state recoverable by a
        narrow margin can get here). A fish that got here by the rule is in a recoverable state:
        the first move of a recovery path that fits, checked exactly, is safe and keeps it
        recoverable (the provable fallback). Only a state the rule never produces (no path
        fits) takes the option whose footprint keeps G deepest inside the tank on this segment;
        ``fallbacks`` counts those."""
        chosen = recovery_move(
            self.paths, self.lower[fish], self.upper[fish], self.origin[fish],
            self.heading[fish], speed_bin, self.scale[fish],
        )
        self.recoveries += len(fish)
        lost = np.flatnonzero(chosen < 0)
        if len(lost):
            self.fallbacks += len(lost)
            chosen[lost] = self._deepest(fish[lost], options[lost])
        return chosen

    def _deepest(self, fish: np.ndarray, options: np.ndarray) -> np.ndarray:
        """The option (n,) among the moves ``options`` (n, W) whose footprint, placed exactly,
        keeps the most clearance to the allowed box."""
        db = self.database
        n, width = options.shape
        rows = np.repeat(fish, width)
        move = np.where(options >= 0, options, 0).reshape(-1)
        seg = move_segment(move)
        local = db.footprint[seg] * np.stack(
            [np.ones(len(move)), move_flip(move), np.ones(len(move))], axis=-1
        )[:, None, :]
        placed = rotate_y(local, self.cos[rows, None], self.sin[rows, None])
        g = self.origin[rows, None, :] + self.scale[rows, None, None] * placed  # (n W, S, 3)
        clearance = np.minimum(
            (g - self.lower[rows, None, :]).min(axis=(1, 2)),
            (self.upper[rows, None, :] - g).min(axis=(1, 2)),
        ) - self.scale[rows] * db.footprint_radius[seg]
        clearance = np.where(options.reshape(-1) >= 0, clearance, -np.inf).reshape(n, width)
        return options[np.arange(n), clearance.argmax(axis=1)]

    def _place_start(self, start: np.ndarray | None) -> None:
        """Seeded start states (G, heading, speed bin) from which an allowed segment exists."""
        k = self.n_fish
        fixed = start is not None
        if fixed:
            start = np.broadcast_to(np.asarray(start, dtype=np.float64), (k, 3)).copy()
            inside = np.all((start >= self.lower) & (start <= self.upper), axis=1)
            if not inside.all():
                i = int(np.flatnonzero(~inside)[0])
                raise AquariumError(
                    f"start {', '.join(f'{v:g}' for v in start[i])} is outside the tank or "
                    "closer to the glass than the wall margin"
                )
        has_start = np.flatnonzero(np.diff(self.database.state_start) > 0)
        pending = np.arange(k)
        for _ in range(START_TRIES):
            n = len(pending)
            if fixed:
                self.origin[pending] = start[pending]
            else:
                self.origin[pending] = self.rng.uniform(self.lower[pending], self.upper[pending])
            self.heading[pending] = self.rng.uniform(-np.pi, np.pi, n)
            self.cos[pending] = np.cos(self.heading[pending])
            self.sin[pending] = np.sin(self.heading[pending])
            speed_bin = has_start[self.rng.integers(0, len(has_start), n)]
            # A recoverable start always has a choice (an allowed one or a recovery path).
            found = recovery_move(
                self.paths, self.lower[pending], self.upper[pending], self.origin[pending],
                self.heading[pending], speed_bin, self.scale[pending],
            ) >= 0
            if found.any():
                pick = self._choose_random(pending[found], speed_bin[found])
                self._enter(pending[found], pick, first_frame=0)
            pending = pending[~found]
            if not len(pending):
                return
        raise AquariumError(
            "no segment of the library fits inside the tank from the start position "
            f"(fish {int(pending[0])}); use a larger tank, smaller fish or another start"
        )
