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
while it seeks a control point of its queue (:mod:`aquarium.motion.control_points`), by the
steering planner (:mod:`aquarium.motion.steering`, which reads a :class:`PlanRequest` of plain
arrays and answers scored candidate moves). Only fish at a segment end do selection work, all of
them together in arrays; the per-frame work for every fish is one row gather from the packed
poses and its placement, written into preallocated buffers.

Every fish draws its random numbers from a stream of its own
(:mod:`aquarium.motion.fish_random`), so fish can be added and removed while the others go on
exactly as they would have.
"""

from __future__ import annotations

import numpy as np

from aquarium.errors import AquariumError
from aquarium.motion import fish_random
from aquarium.motion.avoidance import ALL_PAIRS_MAX, Avoidance, Placements
from aquarium.motion.avoidance import HORIZON as AVOID_HORIZON
from aquarium.motion.collision_response import ALL_PAIRS_MAX as RESPONSE_ALL_PAIRS_MAX
from aquarium.motion.collision_response import PUSH_BL_PER_S, CollisionResponse
from aquarium.motion.control_points import ARRIVE_RADIUS_M, ControlQueues
from aquarium.motion.glass_push import glass_pushes
from aquarium.motion.graph import SegmentGraph, build_graph
from aquarium.motion.keep_out import clear_of_boxes
from aquarium.motion.library import SegmentLibrary
from aquarium.motion.pose_placement import place_points, place_poses
from aquarium.motion.push_bounds import push_bounds
from aquarium.motion.scheduler_database import (
    SegmentDatabase,
    build_database,
    move_flip,
    move_segment,
    place_move_points,
)
from aquarium.motion.scheduler_recovery import (
    build_paths,
    find_orbits,
    fits_exactly,
    recovery_move,
    recovery_slack,
)
from aquarium.motion.scheduler_tank import (
    TankRule,
    acceptance_rates,
    box_room,
    end_state,
    heading_sector,
    move_allowed,
    move_table,
    sector_bounds,
)
from aquarium.motion.steering import (
    LOOKAHEAD_DEPTH,
    STALL_FRAMES,
    Plan,
    PlanRequest,
    Search,
    Steering,
)
from aquarium.motion.table_test import first_allowed
from aquarium.pose import GX, GZ, POSITION
from aquarium.tank import DEFAULT_TANK, Tank

# G keeps this many body lengths off the glass, so the head stays in the water too.
WALL_MARGIN_BODY_LENGTHS = 0.3
# Random picks per fish before the exhaustive search over all its successors (a pick is
# allowed about one time in three in the benchmark's crowded tank, so 6 leave ~1 fish in 10).
REJECTION_DRAWS = 6
# Acceptance rates below this count as this (a move allowed from almost nowhere must not take
# almost every choice where it is allowed).
MIN_ACCEPTANCE = 0.05
# Moves tested in the second round for a fish whose first draws all failed (see _choose_any).
SEARCH_MOVES = 32
START_TRIES = 200
# Start draws a fish retries while its first segment would meet another fish's (as many again
# while its first pose would).
START_AVOID_TRIES = 20
# Candidates a seeking fish tests for clearance, best planned first (see _choose_steered).
STEER_OPTIONS = 8
# More moves a free fish whose picks are all blocked by other fish tests (see _clearest). A
# blocked fish is nearly always already beside another when it chooses (5 in 6 blocked choices
# at 30 fish overlap from their first frame), so what it needs is the move that leaves soonest.
# More moves find it more often (10 fish of 0.2 m over 60 s, 5 seeds: mean overlap 1.61 % with
# 24, 1.30 % with 96) but cost the window too much: 30 fish of 0.2 m took 27 ms a frame with
# 64 against 10 ms with 24.
BLOCKED_OPTIONS = 24
# A free fish prefers moves that keep this much more than clear of the others (body lengths):
# a move that only just clears leaves the next fish to choose no room.
COMFORT_BL = 0.1
# A seeking fish's search run ahead (Scheduler._plan_ahead) still serves its segment end when
# pushes have moved that end by at most this many arrival radii: the plan then aims within a
# fifth of the radius of the point. A push moves it up to ~0.8 mm a frame (6 fish, one
# seeking, full scene's box), so an exact match would start the search again every frame.
AHEAD_DRIFT = 0.2
# At most this many choosers a frame are tested for clearance, and this many of them, blocked,
# take the clearest of their candidates (and, only in tanks of at most ALL_PAIRS_MAX fish,
# test more moves): in crowds of thousands, denser than bodies can keep apart, avoidance thins
# out rather than cost more than the rest of the frame.
CHOOSER_BUDGET = 16
BLOCKED_BUDGET = 8
# ... and in tanks of more than ALL_PAIRS_MAX fish, choosers are tested on one frame in this
# many, once a frame.
CROWD_EVERY = 3
# Nudges never take a segment's end nearer than this to a face of the fish's box, contact
# pushes than the second (body lengths; see _push_bounds). 8 free fish over 3600 frames took
# 301 recovery moves with no keep (17 without pushes) and 357 with 0.25 for nudges alone, 16
# with these; 100 fish of 0.2 m overlapped in 0.16 % of pair-frames with 0.25 for both, 0.05 %
# with these.
PUSH_WALL_KEEP_BL = 0.25
CONTACT_WALL_KEEP_BL = 0.1
# Pushed fish a frame whose segment end's room is found (see _apply_pushes): a few dozen fish
# push at once in tanks of up to a hundred, hundreds in crowds of thousands.
SLACK_BUDGET = 32
# Per-fish arrays (K, ...) that adding and removing fish resize (see add_fish, remove_fish).
PER_FISH = (
    "body_length", "scale", "lower", "upper", "segment", "flip", "_y_scale", "frame", "origin",
    "heading", "cos", "sin", "next_origin", "next_heading", "_row", "_end_row", "_keys",
    "_draws", "_end_slack_low", "_end_slack_high",
)


class Scheduler:
    """Segment chaining for ``n_fish`` fish in a tank.

    Parameters
    ----------
    source : a SegmentLibrary (its graph is built here) or a prebuilt SegmentGraph.
    n_fish : K.
    tank : the tank G must stay inside.
    body_length : fish body length(s) in metres, scalar or (K,); default the library's.
    seed : seeds every fish's random stream (walk and start state).
    start : optional G of the first frame, (3,) for all fish or (K, 3), metres; default seeded
        positions inside the tank.
    wall_margin_bl : distance G keeps from the glass, in body lengths.
    avoidance : fish keep clear of each other's planned frames where they can
        (:mod:`aquarium.motion.avoidance`); off, each fish swims as if alone.
    keep_out : optional (m, 2, 3) boxes (lower, upper corner, m) of scenery; every fish's box
        is cleared of them with its wall margin (:mod:`aquarium.motion.keep_out`).
    response : fish that are, or are about to be, too close are pushed apart each frame
        (:mod:`aquarium.motion.collision_response`), and bodies through the glass pushed in
        (:mod:`aquarium.motion.glass_push`); off, only their choices keep them apart and only
        G is kept off the glass.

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
        avoidance: bool = True,
        keep_out: np.ndarray | None = None,
        response: bool = True,
    ):
        self.keep_out = np.zeros((0, 2, 3)) if keep_out is None else np.asarray(keep_out)
        self.graph = source if isinstance(source, SegmentGraph) else build_graph(source)
        self.database: SegmentDatabase = build_database(self.graph)
        self.successors = move_table(self.database)
        self.tank = tank
        self.seed = int(seed)
        self.wall_margin_bl = float(wall_margin_bl)
        k = int(n_fish)
        db = self.database
        self.default_length = float(db.body_length_m if body_length is None
                                    or np.ndim(body_length) else body_length)
        length = db.body_length_m if body_length is None else body_length
        self.body_length = np.broadcast_to(np.asarray(length, dtype=np.float64), (k,)).copy()
        self.scale = self.body_length / db.body_length_m
        self.lower, self.upper = self._box(self.body_length)
        # Orbits must fit the tank's inner box for the largest fish; fish added later may not be
        # larger (their recovery paths would not be proven).
        self.max_length = float(self.body_length.max(initial=self.default_length))
        lower, upper = self._box(np.array([self.max_length]))
        room = (upper - lower)[0] * db.body_length_m / self.max_length
        self.orbits = find_orbits(
            db, max_radius=float(room[[0, 2]].min() / 2), max_height=float(room[1])
        )
        if not len(self.orbits.first):
            scenery, no_scenery = ((" above its scenery", ", no scenery (the minimal scene)")
                                   if len(self.keep_out) else ("", ""))
            raise AquariumError(
                f"no cycle of the segment library turns tightly enough to circle inside the tank "
                f"{tank.width}x{tank.height}x{tank.depth} m{scenery} (needed to keep fish inside "
                f"it for ever); use a larger tank, smaller fish{no_scenery} or a library with "
                "more turns"
            )
        self.paths = build_paths(db, self.orbits, room=room)
        self.bounds = sector_bounds(db, self.paths)
        self.rule = TankRule(db, self.successors, self.bounds)
        # Free fish take each allowed move with weight 1 / (how often the rule allows it), so
        # that, over the tank, every move is taken about as often as its source took it.
        lower, upper = self._box(np.array([self.default_length]))
        rates = acceptance_rates(self.rule, lower[0], upper[0],
                                 self.default_length / db.body_length_m)
        self.acceptance = np.maximum(rates, MIN_ACCEPTANCE)
        capsules = Avoidance(db, tank.lower, tank.size) if avoidance or response else None
        self.avoidance = capsules if avoidance else None
        self.response = CollisionResponse(capsules) if response else None
        self._crowd_tested = -1  # the last frame a crowd's choosers were tested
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
        # How far pushes may still move the next placement, down and up each axis, with a
        # recovery path fitting there (NaN: not found yet for this segment).
        self._end_slack_low = np.full((k, 3), np.nan)
        self._end_slack_high = np.zeros((k, 3))
        # Packed pose row of each fish's current frame, and the row just past its segment.
        self._row = np.zeros(k, dtype=np.int64)
        self._end_row = np.zeros(k, dtype=np.int64)
        # Each fish's random stream (key) and how many numbers it has drawn.
        self._next_uid = k
        self._keys = fish_random.stream_keys(self.seed, np.arange(k))
        self._draws = np.zeros(k, dtype=np.uint64)
        self._make_buffers()
        self.queues = ControlQueues(k)
        self.steering = Steering(self.rule, ARRIVE_RADIUS_M, "lookahead")
        self._place_start(np.arange(k), start)
        self._update_pose()

    def _box(self, body_length: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The boxes (n, 3), (n, 3) G of fish of ``body_length`` (n,) m must stay in."""
        tank = self.tank
        margin = (self.wall_margin_bl * body_length)[:, None]
        lower, upper = clear_of_boxes(tank.lower + margin, tank.upper - margin, self.keep_out,
                                      margin[:, 0])
        if np.any(lower >= upper):
            raise AquariumError(
                f"tank {tank.width}x{tank.height}x{tank.depth} m is too small for fish of body "
                f"length {body_length.max():g} m"
            )
        return lower, upper

    def _make_buffers(self) -> None:
        k = self.n_fish
        # Two pose buffers used in turn, so the previous frame's array stays valid for one
        # more advance.
        self._pose_buffers = (np.zeros((k, 9)), np.zeros((k, 9)))
        self._poses = self._pose_buffers[self.frame_index % 2]

    def _uniform(self, fish: np.ndarray, n: int) -> np.ndarray:
        """(len(fish), n) uniform draws in [0, 1) from each fish's own stream."""
        u = fish_random.uniform(self._keys[fish], self._draws[fish], n)
        self._draws[fish] += np.uint64(n)
        return u

    # ---------------------------------------------------------------------------------------
    # public state

    @property
    def steering(self) -> Steering:
        """The planner seeking fish plan with; a new one drops the searches run ahead."""
        return self._steering

    @steering.setter
    def steering(self, steering: Steering) -> None:
        self._steering = steering
        # Each seeking fish's search for its next segment end, run ahead a step a frame, by its
        # stream key: (the request's key row, the search, the fish's row in it); see
        # _plan_ahead.
        self._searches: dict[int, tuple[np.ndarray, Search, int]] = {}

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

    @property
    def targets(self) -> np.ndarray:
        """(K, 3) the control point each fish heads for (m), NaN rows for free fish (a copy)."""
        return self.queues.targets.copy()

    @property
    def target(self) -> np.ndarray:
        """(K,) int64: the index of each fish's current target among all the points it has been
        given (the count it has reached), -1 for free fish. With ``set_control_points`` every
        fish is given the same points, so this indexes them."""
        return np.where(self.queues.seeking, self.queues.visited, -1)

    def set_control_points(
        self, points: np.ndarray, arrive_radius: float = ARRIVE_RADIUS_M,
        planner: str = "lookahead",
    ) -> None:
        """Make every fish seek ``points`` (m, 3) in order (paper 5.1), replacing their queues."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        for i, point in enumerate(points):
            self._check_point(np.arange(self.n_fish), point, f"control point {i}")
        self.steering = Steering(self.rule, arrive_radius, planner)
        self.queues.arrive_radius = float(arrive_radius)
        for fish in range(self.n_fish):
            self.queues.clear(fish)
            for point in points:
                self.queues.push(fish, point, self.frame_index)
        self._check_arrivals()

    def queue_point(self, fish: int, point: np.ndarray) -> None:
        """Append ``point`` (3,) m to the queue of ``fish``; AquariumError (one line) when it lies
        outside that fish's swimmable space ``[lower[fish], upper[fish]]`` (never moved)."""
        fish = self._fish_index(fish)
        point = np.asarray(point, dtype=np.float64).reshape(3)
        self._check_point(np.array([fish]), point, "control point")
        self.queues.push(fish, point, self.frame_index)
        self._check_arrivals()

    def remove_last_point(self, fish: int) -> None:
        """Drop the last point queued for ``fish`` (nothing when its queue is empty)."""
        self.queues.pop_last(self._fish_index(fish), self.frame_index)

    def clear_points(self, fish: int) -> None:
        """Empty the queue of ``fish``: it swims freely from its next segment on."""
        self.queues.clear(self._fish_index(fish))

    def queued_points(self, fish: int) -> np.ndarray:
        """(m, 3) float64 the pending points of ``fish`` (m), the current target first."""
        return self.queues.points(self._fish_index(fish))

    def _fish_index(self, fish: int) -> int:
        if not 0 <= int(fish) < self.n_fish:
            raise AquariumError(f"fish {fish}: no such fish (there are {self.n_fish})")
        return int(fish)

    def _check_point(self, fish: np.ndarray, point: np.ndarray, name: str) -> None:
        inside = np.all((point >= self.lower[fish]) & (point <= self.upper[fish]), axis=1)
        if not np.all(np.isfinite(point)) or not inside.all():
            f = int(fish[np.argmin(inside)])
            lo, hi = self.lower[f], self.upper[f]
            box = ", ".join(f"{a:.3g}..{b:.3g}" for a, b in zip(lo, hi, strict=True))
            raise AquariumError(
                f"{name} ({', '.join(f'{v:g}' for v in point)}) is outside the swimmable space "
                f"of fish {f} (x, y, z in {box} m: the tank minus the wall margin"
                f"{' and the scenery' if len(self.keep_out) else ''})"
            )

    # ---------------------------------------------------------------------------------------
    # adding and removing fish

    def add_fish(self, count: int, body_length: float | None = None) -> np.ndarray:
        """Append ``count`` fish with seeded start states (as at construction); returns their
        indices (count,). Every other fish's state is untouched."""
        count = int(count)
        if count < 0:
            raise AquariumError(f"cannot add {count} fish")
        length = self.default_length if body_length is None else float(body_length)
        if not 0 < length <= self.max_length * (1 + 1e-12):
            raise AquariumError(
                f"fish of body length {length:g} m: this scheduler keeps fish of up to "
                f"{self.max_length:g} m inside the tank (its recovery orbits are built for them)"
            )
        k = self.n_fish
        new = np.arange(k, k + count)
        lengths = np.full(count, length)
        lower, upper = self._box(lengths)
        uid = np.arange(self._next_uid, self._next_uid + count)
        self._next_uid += count
        grown = {
            "body_length": lengths, "scale": lengths / self.database.body_length_m,
            "lower": lower, "upper": upper, "flip": np.ones(count), "cos": np.ones(count),
            "_keys": fish_random.stream_keys(self.seed, uid),
            "_end_slack_low": np.full((count, 3), np.nan),
        }
        for name in PER_FISH:
            old = getattr(self, name)
            extra = grown.get(name)
            if extra is None:
                extra = np.zeros((count, *old.shape[1:]), dtype=old.dtype)
            setattr(self, name, np.concatenate([old, extra]))
        self.queues.append(count, self.frame_index)
        self._make_buffers()
        self._place_start(new, None)
        self._update_pose()
        return new

    def remove_fish(self, indices: np.ndarray) -> None:
        """Remove the fish ``indices``; the others keep their relative order (compacted) and
        go on exactly as they would have."""
        indices = np.atleast_1d(np.asarray(indices, dtype=np.int64))
        if np.any((indices < 0) | (indices >= self.n_fish)):
            raise AquariumError(f"remove_fish: no fish {indices.tolist()} among {self.n_fish}")
        keep = np.ones(self.n_fish, dtype=bool)
        keep[indices] = False
        for name in PER_FISH:
            setattr(self, name, getattr(self, name)[keep])
        self.queues.keep(keep)
        previous = self._poses[keep]
        self._make_buffers()
        self._poses[:] = previous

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
            chosen = self._choose(ending, db.move_end_state(self._moves_of(ending)))
            self._enter(ending, chosen, first_frame=1)
        self.frame_index += 1
        self._update_pose()
        if self.response is not None:
            self._apply_pushes()
        self._check_arrivals()
        self._plan_ahead()
        return self._poses

    @property
    def moves(self) -> np.ndarray:
        """(K,) the moves the fish are in: ``2 * segment + mirrored``."""
        return self._moves_of(slice(None))

    def _moves_of(self, fish: np.ndarray | slice) -> np.ndarray:
        """(n,) the moves ``fish`` (n,) are in: ``2 * segment + mirrored``."""
        return 2 * self.segment[fish] + (self.flip[fish] < 0)

    # ---------------------------------------------------------------------------------------
    # internals

    def _update_pose(self) -> None:
        """Place every fish's current local pose (:func:`place_poses`): ``G = origin + scale
        R_y(heading) F p`` with F = diag(1, flip, 1), ``ry = heading + ry_local``,
        ``rz = flip rz_local``; the bends are taken as they are."""
        poses = self._pose_buffers[self.frame_index % 2]
        place_poses(self.database.poses, self._row, self.cos, self.sin, self.scale,
                    self._y_scale, self.flip, self.heading, self.origin, poses)
        self._poses = poses

    def _apply_pushes(self) -> None:
        """Part fish that are, or are about to be, too close
        (:mod:`aquarium.motion.collision_response`), after taking bodies off the glass
        (:mod:`aquarium.motion.glass_push`, in tanks where the response tests all pairs): each
        push moves the fish's current and next placement together, and with them the pose
        shown this frame, within the bounds of :meth:`_push_bounds`."""
        if self.n_fish <= RESPONSE_ALL_PAIRS_MAX:
            everyone = np.arange(self.n_fish)
            caps, _, valid, _, _ = self.response.plans(self.placements(), everyone)
            shift, through = glass_pushes(caps, valid, self.body_length,
                                          self.database.max_step * self.scale, self.tank)
            fish = np.flatnonzero(np.any(shift != 0, axis=1))
            if len(fish):
                least, most = self._push_bounds(fish, through[fish])
                self._shift(fish, np.clip(shift[fish], least, most))
        fish, shift = self.response.pushes(self.placements(), self._poses[:, POSITION],
                                           self.body_length, self.frame_index,
                                           self._push_bounds, self._centrelines)
        if len(fish):
            self._shift(fish, shift)

    def _shift(self, fish: np.ndarray, shift: np.ndarray) -> None:
        """Move the placements (current and next) of ``fish`` (n,) and their shown poses by
        ``shift`` (n, 3) m, out of the room their segment ends had."""
        self._end_slack_low[fish] += shift
        self._end_slack_high[fish] -= shift
        self.origin[fish] += shift
        self.next_origin[fish] += shift
        self._poses[fish, GX : GZ + 1] += shift

    def _centrelines(self, fish: np.ndarray) -> np.ndarray:
        """(n, J, 3) m the centrelines of ``fish`` (n,) as shown now: their segments' local
        joints placed like the poses (the same as ``skeleton.joint_positions`` of the shown
        poses, up to rounding)."""
        return place_points(self.response.avoidance.joints, self._row[fish], self.origin[fish],
                            self.cos[fish], self.sin[fish], self.scale[fish], self.flip[fish])

    def _push_bounds(self, fish: np.ndarray, contact: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The least and greatest shift (n, 3), (n, 3) m each of ``fish`` (n,) may be pushed by
        this frame (each side of 0): G over the rest of the segment stays in the fish's box
        (the box of the rest's local G, rotated, bounds it), and a recovery path still fits at
        the segment's end: the tank rule's guarantee holds for pushed fish too. Fish not in
        ``contact`` (n,) bool, only nudged, also keep their end off the glass (below)."""
        # The room the segment's end has (found once a segment, when the fish is first pushed
        # in it) is what the pushes may use up; at most SLACK_BUDGET fish a frame have it
        # found, the others stay put this frame.
        new = np.flatnonzero(np.isnan(self._end_slack_low[fish, 0]))
        unknown = fish[new[:SLACK_BUDGET]]
        if len(unknown):
            self._end_slack_low[unknown], self._end_slack_high[unknown] = recovery_slack(
                self.paths, self.lower[unknown], self.upper[unknown], self.next_origin[unknown],
                self.next_heading[unknown], self.database.move_end_state(self._moves_of(unknown)),
                self.scale[unknown],
            )
        # Nudges never take the segment's end within PUSH_WALL_KEEP_BL of a face: nudged to
        # the glass, fish found no move the tank rule allows there and circled away on
        # recovery paths, which is not how their source swam. Bodies in contact may come to
        # CONTACT_WALL_KEEP_BL (two fish by the glass have no other way apart).
        keep = np.where(contact, CONTACT_WALL_KEEP_BL, PUSH_WALL_KEEP_BL) * self.body_length[fish]
        response = self.response
        return push_bounds(
            response.remaining_low, response.remaining_high, self._row[fish], self.cos[fish],
            self.sin[fish], self.flip[fish], self.scale[fish], self.origin[fish],
            self.next_origin[fish], self.lower[fish], self.upper[fish], keep,
            self._end_slack_low[fish], self._end_slack_high[fish])

    def _check_arrivals(self) -> None:
        self.queues.arrive(self._poses[:, POSITION], self.frame_index)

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
        self._end_slack_low[fish] = np.nan

    def _choose(self, fish: np.ndarray, state: np.ndarray) -> np.ndarray:
        """Next move (n,) for ``fish`` (n,) at a segment end in ``state`` (n,)."""
        chosen = np.full(len(fish), -1, dtype=np.int64)
        steered = self.queues.seeking[fish]
        if steered.any():
            chosen[steered] = self._choose_steered(fish[steered], state[steered])
        free = np.flatnonzero(~steered)
        if len(free):
            chosen[free] = self._choose_random(fish[free], state[free])
        return chosen

    def plan_request(self, fish: np.ndarray, state: np.ndarray) -> PlanRequest:
        """The planner's view of seeking ``fish`` (n,) at their segment ends in ``state``."""
        return self._request(fish, self.origin[fish], self.heading[fish], state,
                             self.frame_index)

    def _request_ahead(self, fish: np.ndarray) -> PlanRequest:
        """The request :meth:`plan_request` will make for ``fish`` (n,) at their segment ends,
        as it stands now: the next placement and the state the current move ends in."""
        # The segment end is chosen in the step frames_left on, before that step counts.
        frames_left = self._end_row[fish] - self._row[fish]
        return self._request(fish, self.next_origin[fish], self.next_heading[fish],
                             self.database.move_end_state(self._moves_of(fish)),
                             self.frame_index + frames_left - 1)

    def _request(self, fish: np.ndarray, start: np.ndarray, heading: np.ndarray,
                 state: np.ndarray, frame: np.ndarray | int) -> PlanRequest:
        """The request of ``fish`` (n,) choosing at frame index ``frame`` from G ``start``
        (n, 3) m, ``heading`` (n,) rad, joint ``state`` (n,)."""
        q = self.queues
        return PlanRequest(
            start=start, heading=heading, state=state, target=q.targets[fish],
            scale=self.scale[fish], lower=self.lower[fish], upper=self.upper[fish],
            stalled=frame - q.since[fish] > STALL_FRAMES,
        )

    def _plan_ahead(self) -> None:
        """One step of each seeking fish's search for its next segment end. That end's start
        state is known once the segment is placed, so the look-ahead's levels run one a frame
        over the segment instead of all in the step where it ends (a hitch of 10-30 ms a fish
        in the window). A search starts again whenever its request changes in more than
        where it starts (the fish reached its point, its box changed), and when pushes have
        moved that start by more than ``AHEAD_DRIFT`` arrival radii (see :meth:`_plans`)."""
        seeking = np.flatnonzero(self.queues.seeking)
        searches = {}
        if len(seeking):
            request = self._request_ahead(seeking)
            keys = request.keys()
            # A search is begun only as many steps before the end as it takes (its levels and
            # the step that returns the plan): begun earlier, it would more often be begun
            # again (pushes, arrivals) for nothing.
            late = self._end_row[seeking] - self._row[seeking] <= LOOKAHEAD_DEPTH + 1
            begin = []
            for row, f in enumerate(seeking):
                held = self._searches.get(int(self._keys[f]))
                if held is not None and self._still_holds(held[0], keys[row]):
                    searches[int(self._keys[f])] = held
                elif late[row]:
                    begin.append(row)
            # The fish beginning now share one search (a row each), as fish whose segments end
            # together share one plan.
            if begin:
                search = self.steering.search(request.rows(np.array(begin)))
                for i, row in enumerate(begin):
                    searches[int(self._keys[seeking[row]])] = (keys[row], search, i)
        for search in {id(held[1]): held[1] for held in searches.values()}.values():
            search.step()
        self._searches = searches

    def _still_holds(self, made: np.ndarray, key: np.ndarray) -> bool:
        """Whether a search made for the request key row ``made`` (16,) serves ``key`` (16,):
        the same but for a start moved by at most ``AHEAD_DRIFT`` arrival radii."""
        drift = made[:3] - key[:3]
        return bool(np.array_equal(made[3:], key[3:]) and drift @ drift
                    <= (AHEAD_DRIFT * self.queues.arrive_radius) ** 2)

    def _plans(self, fish: np.ndarray, request: PlanRequest) -> Plan:
        """The plans for ``request`` of seeking ``fish`` (n,) at their segment ends: a search
        run ahead where it still holds, the others planned now. Planning from a start moved
        by d is planning for a target moved by -d (a fifth of the arrival radius at most);
        the moves of a search run ahead are tested against the tank rule again at the true
        start, so every move the plan offers is allowed there."""
        keys = request.keys()
        found = [None] * len(fish)
        moved = []  # rows whose search began from a start pushed since
        for row, f in enumerate(fish):
            held = self._searches.pop(int(self._keys[f]), None)
            if held is not None and self._still_holds(held[0], keys[row]):
                plan, i = held[1].result(), held[2]
                found[row] = Plan(plan.moves[i : i + 1], plan.score[i : i + 1])
                if not np.array_equal(held[0][:3], keys[row, :3]):
                    moved.append(row)
        now = np.array([row for row, plan in enumerate(found) if plan is None], dtype=np.int64)
        if len(now) == len(fish):
            return self.steering.plan(request)
        if len(now):
            fresh = self.steering.plan(request.rows(now))
            for i, row in enumerate(now):
                found[row] = Plan(fresh.moves[i : i + 1], fresh.score[i : i + 1])
        moves = np.concatenate([p.moves for p in found])
        score = np.concatenate([p.score for p in found])
        if moved:
            r = request.rows(np.array(moved))
            ok = self.rule.allowed(r.lower, r.upper, r.scale, r.start, r.heading, moves[moved])
            score[moved] = np.where(ok, score[moved], np.inf)
        return Plan(moves, score)

    def _choose_steered(self, fish: np.ndarray, state: np.ndarray) -> np.ndarray:
        """The planner's best candidate (n,) for seeking ``fish`` (n,); fish with no candidate
        the tank rule's table allows take :meth:`_escape`'s move."""
        plan = self._plans(fish, self.plan_request(fish, state))
        n = len(fish)
        best = plan.score.argmin(axis=1)
        chosen = plan.moves[np.arange(n), best]
        stuck = np.flatnonzero(~np.isfinite(plan.score[np.arange(n), best]))
        if self.avoidance is not None:
            order = np.argsort(plan.score, axis=1, kind="stable")[:, :STEER_OPTIONS]
            rows = np.arange(n)[:, None]
            ranked = np.where(np.isfinite(plan.score[rows, order]), plan.moves[rows, order], -1)
            has = np.flatnonzero(ranked[:, 0] >= 0)
            if len(has):
                chosen[has] = self._clearest(fish[has], ranked[has], state[has])
        if len(stuck):
            chosen[stuck] = self._escape(fish[stuck], state[stuck], plan.moves[stuck])
        return chosen

    def _escape(self, fish: np.ndarray, state: np.ndarray, options: np.ndarray) -> np.ndarray:
        """Moves (n,) for seeking ``fish`` (n,) whose every option (n, W) the tank rule's table
        refuses: of the options that fit exactly (:func:`fits_exactly`), the one whose end is
        nearest the target (the paper's greedy choice); else a recovery move. Why: recovery
        paths are orbits that hold their height, so a fish started a few mm off the floor,
        where the table's pads refuse everything, circled there for good (a point 0.2 m above
        it was never reached); one exactly fitting move takes it clear."""
        n, width = options.shape
        rows = np.repeat(np.arange(n), width)
        f = fish[rows]
        move = np.where(options >= 0, options, 0).reshape(-1)
        fits = fits_exactly(self.database, self.paths, self.lower[f], self.upper[f],
                            self.origin[f], self.heading[f], move, self.scale[f])
        fits &= options.reshape(-1) >= 0
        end, _ = end_state(self.database, self.origin[f], self.heading[f], move, self.scale[f])
        gap = np.where(fits, np.linalg.norm(end - self.queues.targets[f], axis=1), np.inf)
        gap = gap.reshape(n, width)
        best = gap.argmin(axis=1)
        chosen = options[np.arange(n), best]
        none = np.flatnonzero(~np.isfinite(gap[np.arange(n), best]))
        if len(none):
            chosen[none] = self._fallback(fish[none], state[none], options[none])
        return chosen

    def placements(self) -> Placements:
        """The placed plans of every fish (views of the scheduler's arrays)."""
        return Placements(self.origin, self.cos, self.sin, self.scale, self.flip, self._row,
                          self._end_row)

    def _clearest(self, fish: np.ndarray, candidates: np.ndarray,
                  state: np.ndarray | None = None) -> np.ndarray:
        """Per fish (n,) the first of its candidates (n, W) (-1 padding, at least one real)
        that keeps clear of the other fish's plans; for a fish whose candidates are all
        blocked, the first clear one among up to ``BLOCKED_OPTIONS`` more random moves of its
        joint ``state`` (n,) that the tank rule allows (not in crowds of more than
        ``ALL_PAIRS_MAX`` fish), else the one with the most clearance.

        The first candidate alone is tested first: it is usually clear, and testing one
        instead of W is what keeps avoidance cheap."""
        rows = np.arange(len(fish))
        first = (candidates >= 0).argmax(axis=1)
        chosen = candidates[rows, first]
        if not self._clearance_due():
            return chosen
        self._crowd_tested = self.frame_index
        # In crowds of thousands only so many choosers a frame are tested (a different share
        # each frame, by a hash of fish and frame); the rest keep their first candidate.
        if len(fish) > CHOOSER_BUDGET:
            spread = (fish.astype(np.uint64) * np.uint64(2654435761)
                      + np.uint64(self.frame_index)) % np.uint64(2**32)
            tested = np.sort(np.argsort(spread, kind="stable")[:CHOOSER_BUDGET])
            chosen[tested] = self._clear_of_others(
                fish[tested], candidates[tested], chosen[tested],
                None if state is None else state[tested])
            return chosen
        return self._clear_of_others(fish, candidates, chosen, state)

    def _clearance_due(self) -> bool:
        """Whether :meth:`_clearest` tests its choosers now: always in a tank of at most
        ``ALL_PAIRS_MAX`` fish; in a crowd, at its first call in one frame of ``CROWD_EVERY``."""
        if self.n_fish <= ALL_PAIRS_MAX:
            return True
        return not (self.frame_index % CROWD_EVERY or self._crowd_tested == self.frame_index)

    def _clear_of_others(self, fish: np.ndarray, candidates: np.ndarray, chosen: np.ndarray,
                         state: np.ndarray | None) -> np.ndarray:
        """:meth:`_clearest`'s clearance test on every one of ``fish`` (n,), no gate and no
        budget; ``chosen`` (n,) are their first candidates, the answer where they are clear."""
        avoid = self.avoidance
        where = self.placements()
        crowd = self.n_fish > ALL_PAIRS_MAX
        near = avoid.neighbours(fish, where, self._poses[:, POSITION], self.frame_index,
                                self.database.max_step)
        if not near.shape[1]:
            return chosen
        args = (self.origin[fish], self.cos[fish], self.sin[fish], self.scale[fish])
        comfort = COMFORT_BL * self.body_length[fish]
        gap = avoid.clearance(*args, chosen[:, None], near, where, comfort)[:, 0]
        blocked = np.flatnonzero(gap < comfort)[:BLOCKED_BUDGET]
        if not len(blocked):
            return chosen
        b = fish[blocked]
        options = candidates[blocked]
        if state is not None and not crowd:
            db = self.database
            s = state[blocked]
            count = (db.state_start[s + 1] - db.state_start[s])[:, None]
            draw = (self._uniform(b, BLOCKED_OPTIONS) * count).astype(np.int64)
            extra = self.successors[s[:, None], draw]
            extra = np.where(self._candidates_allowed(b, extra), extra, -1)
            options = np.concatenate([options, extra], axis=1)
        gaps = avoid.clearance(self.origin[b], self.cos[b], self.sin[b], self.scale[b],
                               options, near[blocked], where, comfort[blocked],
                               self._give(b))
        # Clear with room, then clear; the first of the best kind (the candidates are in random
        # or planned order); else the least overlap.
        rank = np.where(gaps >= comfort[blocked, None], 2, np.where(gaps >= 0, 1, 0))
        top = rank.max(axis=1)
        pick = np.where(top > 0, (rank == top[:, None]).argmax(axis=1), gaps.argmax(axis=1))
        chosen[blocked] = options[np.arange(len(b)), pick]
        return chosen

    def _give(self, fish: np.ndarray) -> np.ndarray | None:
        """(n,) m a frame: how fast pushes part ``fish`` from another fish, counting its own
        share alone (the other may be pushing elsewhere); None without the response."""
        if self.response is None:
            return None
        return PUSH_BL_PER_S * self.body_length[fish] / self.database.fps

    def _start_clear(self, fish: np.ndarray, frames: int) -> np.ndarray:
        """(n,) bool: the first ``frames`` frames of the segments just entered by ``fish``
        (shown from frame 0 now) keep clear of every other fish's plan (fish not placed yet
        have none: rows past their ends)."""
        where = self.placements()
        near = self.avoidance.neighbours(fish, where, self.origin, self.frame_index,
                                         self.database.max_step)
        gap = self.avoidance.clearance(self.origin[fish], self.cos[fish], self.sin[fish],
                                       self.scale[fish], self._moves_of(fish)[:, None], near, where,
                                       first_frame=0, frames=frames)
        return gap[:, 0] >= 0

    def _candidates_allowed(self, fish: np.ndarray, candidates: np.ndarray) -> np.ndarray:
        """The tank rule (n, W) bool for candidate moves (n, W) of ``fish`` (n,) at their
        segment end (the placement in origin and heading)."""
        return move_allowed(self.bounds, *self._table_state(fish), candidates)

    def _table_state(self, fish: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What the table test reads of ``fish`` (n,) at their segment ends: the room (6, n)
        around their placement, their scales (n,) and heading sectors (n,)."""
        room = box_room(self.lower[fish], self.upper[fish], self.origin[fish])
        return room, self.scale[fish], heading_sector(self.heading[fish])

    def _first_allowed(self, fish: np.ndarray, candidates: np.ndarray,
                       keys: np.ndarray) -> np.ndarray:
        """For each of ``fish`` (n,) at its segment end, the candidate (n, W) of greatest
        ``keys`` (n, W) the tank rule allows (the first of equal keys), -1 where none is:
        what ``argmax`` over the allowed ones picks, testing only as many as it needs."""
        return first_allowed(self.bounds.table, self.bounds.n_sectors, *self._table_state(fish),
                             candidates, keys)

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
        first_member = db.state_start[state][:, None]
        counts = db.state_start[state + 1][:, None] - first_member
        # floor(u count) with u uniform in [0, 1) is uniform over 0..count-1 (and < count
        # in floating point).
        scaled = self._uniform(fish, REJECTION_DRAWS) * counts
        draw = scaled.astype(np.int64)
        moves = db.state_moves[first_member + draw]  # (n, REJECTION_DRAWS)
        # Weighted order (Efraimidis-Spirakis keys u ** (1 / weight), weight 1 / acceptance):
        # the first allowed draw is each one with probability proportional to its weight. The
        # key's uniform is the draw's fractional part, independent of which move it picked.
        key = (scaled - draw) ** self.acceptance[moves]
        if self.avoidance is not None and self._clearance_due():
            ok = self._candidates_allowed(fish, moves)
            key = np.where(ok, key, -1.0)
            order = np.argsort(-key, axis=1, kind="stable")
            moves = np.take_along_axis(moves, order, axis=1)
            ok = np.take_along_axis(ok, order, axis=1)
            chosen = moves[:, 0].copy()
            has = np.flatnonzero(ok[:, 0])
            if len(has):
                # In that order, the first clear allowed one is again weighted over the clear
                # allowed draws.
                chosen[has] = self._clearest(fish[has], np.where(ok[has], moves[has], -1),
                                             state[has])
            rest = np.flatnonzero(~ok.any(axis=1))
        else:
            # No clearance test now: only the first allowed in that order is needed (argmax
            # takes the first of equal keys, as the stable sort does).
            chosen = self._first_allowed(fish, moves, key)
            rest = np.flatnonzero(chosen < 0)
        if len(rest):
            chosen[rest] = self._choose_any(fish[rest], state[rest])
        return chosen

    def _choose_any(self, fish: np.ndarray, state: np.ndarray) -> np.ndarray:
        """A uniform random allowed move (n,) of either kind, for fish whose preferred picks
        all failed (near the glass, where few moves are allowed).

        A bin with at most ``SEARCH_MOVES`` moves is searched whole, in random order. In a
        larger one (captured libraries have hundreds of segments per bin, too many to test for
        every such fish) ``SEARCH_MOVES`` uniform draws with replacement are tested and the
        first allowed one is taken, which is again uniform over the allowed moves. Both kinds
        of fish are tested together. A fish with nothing found takes a recovery move
        (:meth:`_fallback`), which the rule guarantees.
        """
        db = self.database
        n_moves = db.state_start[state + 1] - db.state_start[state]
        small = n_moves <= SEARCH_MOVES
        # Small bins' moves all lie in the first SEARCH_MOVES columns of the table.
        options = self.successors[state, :SEARCH_MOVES].copy()
        # Each option's rank: a random key in a small bin, the draw's order in a large one.
        width = options.shape[1]  # SEARCH_MOVES, or fewer where no bin has as many moves
        keys = np.broadcast_to(np.arange(width, 0, -1, dtype=np.float64), options.shape).copy()
        big = np.flatnonzero(~small)
        if len(big):
            draw = (self._uniform(fish[big], SEARCH_MOVES) * n_moves[big, None]).astype(np.int64)
            options[big] = self.successors[state[big, None], draw]
        few = np.flatnonzero(small)
        if len(few):
            keys[few] = self._uniform(fish[few], width)
        if self.avoidance is not None and self._clearance_due():
            ok = self._candidates_allowed(fish, np.maximum(options, 0)) & (options >= 0)
            keys = np.where(ok, keys, -1.0)
            allowed = np.where(ok, options, -1)
            order = np.argsort(-keys, axis=1, kind="stable")
            ranked = np.take_along_axis(allowed, order, axis=1)
            chosen = ranked[:, 0].copy()
            has = np.flatnonzero(chosen >= 0)
            if len(has):
                # The allowed options in that order: the first clear one is again uniform
                # over them.
                chosen[has] = self._clearest(fish[has], ranked[has])
        else:
            chosen = self._first_allowed(fish, options, keys)  # as in _choose_random
        stuck = np.flatnonzero(chosen < 0)
        if len(stuck):
            chosen[stuck] = self._fallback(fish[stuck], state[stuck], options[stuck])
        return chosen

    def _fallback(
        self, fish: np.ndarray, state: np.ndarray, options: np.ndarray
    ) -> np.ndarray:
        """No option passes the table test (it is conservative, so a state recoverable by a
        narrow margin can get here). A fish that got here by the rule is in a recoverable state:
        the first move of a recovery path that fits, checked exactly, is safe and keeps it
        recoverable (the provable fallback). Only a state the rule never produces (no path
        fits) takes the option whose footprint keeps G deepest inside the tank on this segment;
        ``fallbacks`` counts those."""
        chosen = recovery_move(
            self.paths, self.lower[fish], self.upper[fish], self.origin[fish],
            self.heading[fish], state, self.scale[fish],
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
        g = place_move_points(db.footprint[seg], move, self.origin[rows], self.cos[rows],
                              self.sin[rows], self.scale[rows])  # (n W, S, 3)
        clearance = np.minimum(
            (g - self.lower[rows, None, :]).min(axis=(1, 2)),
            (self.upper[rows, None, :] - g).min(axis=(1, 2)),
        ) - self.scale[rows] * db.footprint_radius[seg]
        clearance = np.where(options.reshape(-1) >= 0, clearance, -np.inf).reshape(n, width)
        return options[np.arange(n), clearance.argmax(axis=1)]

    def _place_start(self, fish: np.ndarray, start: np.ndarray | None) -> None:
        """Seeded start states (G, heading, joint state) of ``fish`` (n,), from which an allowed
        segment exists; each fish draws them from its own stream."""
        k = len(fish)
        fixed = start is not None
        if fixed:
            start = np.broadcast_to(np.asarray(start, dtype=np.float64), (k, 3)).copy()
            inside = np.all((start >= self.lower[fish]) & (start <= self.upper[fish]), axis=1)
            if not inside.all():
                i = int(np.flatnonzero(~inside)[0])
                raise AquariumError(
                    f"start {', '.join(f'{v:g}' for v in start[i])} is outside the tank or "
                    "closer to the glass than the wall margin"
                )
        has_start = np.flatnonzero(np.diff(self.database.state_start) > 0)
        pending = np.arange(k)
        for try_ in range(START_TRIES):
            f = fish[pending]
            u = self._uniform(f, 5)
            if fixed:
                self.origin[f] = start[pending]
            else:
                self.origin[f] = self.lower[f] + u[:, :3] * (self.upper[f] - self.lower[f])
            self.heading[f] = np.pi * (2 * u[:, 3] - 1)
            self.cos[f] = np.cos(self.heading[f])
            self.sin[f] = np.sin(self.heading[f])
            state = has_start[(u[:, 4] * len(has_start)).astype(np.int64)]
            # A recoverable start always has a choice (an allowed one or a recovery path).
            found = recovery_move(
                self.paths, self.lower[f], self.upper[f], self.origin[f],
                self.heading[f], state, self.scale[f],
            ) >= 0
            if found.any():
                pick = self._choose_random(f[found], state[found])
                self._enter(f[found], pick, first_frame=0)
                if self.avoidance is not None and try_ < 2 * START_AVOID_TRIES:
                    # The whole first segment clear, else at least the first pose (in a
                    # crowd the plans of a second or two leave little room), else anywhere.
                    found[found] = self._start_clear(
                        f[found], AVOID_HORIZON if try_ < START_AVOID_TRIES else 1)
            pending = pending[~found]
            if not len(pending):
                return
        raise AquariumError(
            "no segment of the library fits inside the tank from the start position "
            f"(fish {int(fish[pending[0]])}); use a larger tank, smaller fish or another start"
        )
