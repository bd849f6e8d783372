"""Steering fish towards control points (paper 5.1): the planners.

The scheduler keeps each fish's queue (:mod:`aquarium.motion.control_points`). At a segment end
it hands the planner a :class:`PlanRequest` (the start states, targets and boxes of the seeking
fish, plain arrays) and gets back a :class:`Plan`: candidate first moves with scores, every one
allowed by the tank rule. The scheduler takes the best-scored candidate that keeps clear of the
other fish (:mod:`aquarium.motion.avoidance`). The planners read nothing else of the scheduler.

- ``greedy``: the paper's baseline: the move whose end brings G closest to the target.
- ``lookahead``: a beam search ``LOOKAHEAD_DEPTH`` segments deep over the graph. A chain that passes
  within the radius at any of its frames scores the frame it arrives at; any other chain an
  estimated arrival time from its end, ``t + k max(d_xz / v + |bearing| / w, T_s(d_y))``
  (frames so far; horizontal distance over the typical speed plus heading error over the best
  turn rate; or the frames a chain of moves from the chain's end state ``s`` needs to change
  the height by ``d_y``, :mod:`aquarium.motion.steering_climb`, whichever is longer). Why per
  state: the strong climbs lie in the steep pitch classes, so from a level or diving state a
  climb starts slowly; one best rate for every state promised every chain a climb no real one
  makes, and since a chain's own frames count and the promise does not, the search preferred
  the chains that ended soonest (short near-level moves, taken again and again) to real
  climbs. The estimate is still optimistic (straight line, best rates), so it is weighted by
  ``k = ESTIMATE_WEIGHT`` > 1: a chain that really arrives beats one that only promises to
  arrive a little earlier.
  The first segment of the best chain is taken, and the search is redone at the next
  segment end. The estimate can be optimistic for a point close to the glass, where the tank
  rule leaves only a narrow approach: the deterministic search then repeats the same near
  miss, lap after lap. So a fish that has sought the same point for ``STALL_FRAMES`` frames
  plans by closest approach until it gets there: the move that brings G closest to the target
  anywhere along it, the earliest arrival winning when several arrive (measuring the whole
  segment, not only its end, breaks the cycle).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.motion.planners import PLANNERS
from aquarium.motion.scheduler_database import move_flip, move_segment
from aquarium.motion.scheduler_tank import TankRule, end_state
from aquarium.motion.steering_climb import ClimbTable
from aquarium.pose import POSITION, RY, rotate_y, wrap_angle

# Six moves (about 100 frames) span a climb of 0.2 m (the default library's climbs are 4.2 cm
# a move at most). Measured (fidelity's depth trials, seeds 3, 6, 9, mean frames up or down /
# level): 3 -> 150.0 / 57.9, 4 -> 143.4, 6 -> 140.9 / 57.2, 8 -> 139.4 (with the climb table).
LOOKAHEAD_DEPTH = 6
LOOKAHEAD_BEAM = 8
# Weight of the optimistic remaining-time estimate (see the module docstring). Measured on the
# benchmark's point sets: 1.0 -> lookahead 3314 / 997 frames (constructed / swimmer-derived
# default library), 1.25 -> 2689 / 975, 1.5 and 2.0 no better; with the climb table and six
# moves deep (fidelity's depth trials, seeds 3, 6, 9, mean frames up or down): 1.1 -> 142.1,
# 1.25 -> 140.9, 1.5 -> 142.3.
ESTIMATE_WEIGHT = 1.25
# A lookahead fish still seeking the same point after this many frames (30 s at 30 fps, three
# times a typical lookahead leg of the benchmark sets, ~300 frames) plans greedily.
STALL_FRAMES = 900


@dataclass(frozen=True)
class PlanRequest:
    """What a planner may read about n seeking fish at their segment ends.

    Attributes
    ----------
    start : (n, 3) float64, G where the next move starts (m). heading : (n,) float64, rad.
    state : (n,) int64, the joint state the fish is in (speed bin and pitch class).
    target : (n, 3) float64, the control point each fish seeks (m).
    scale : (n,) float64, body length over the library's.
    lower, upper : (n, 3) float64, the box G must stay in (the tank minus the wall margin).
    stalled : (n,) bool, the fish has sought this target for more than ``STALL_FRAMES``.
    """

    start: np.ndarray
    heading: np.ndarray
    state: np.ndarray
    target: np.ndarray
    scale: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    stalled: np.ndarray

    def rows(self, index: np.ndarray) -> PlanRequest:
        """The request restricted to ``index`` (its rows)."""
        return PlanRequest(**{k: getattr(self, k)[index] for k in self.__dataclass_fields__})

    def keys(self) -> np.ndarray:
        """(n, 16) float64: each fish's whole request as a row, its fields in order (start
        first), so that two rows are equal exactly where the requests are."""
        return np.column_stack([getattr(self, k) for k in self.__dataclass_fields__])


@dataclass(frozen=True)
class Plan:
    """A planner's answer: candidate first moves (n, W) int64 (-1 padding) and their scores
    (n, W) float64, lower is better, ``inf`` for padding and for moves the tank rule refuses."""

    moves: np.ndarray
    score: np.ndarray


class Search:
    """A plan being found: ``levels`` is a generator that yields after each step of the work
    and returns the :class:`Plan`."""

    def __init__(self, levels):
        self._levels = levels
        self._plan: Plan | None = None

    def step(self) -> None:
        """Run the next step of the search (nothing once it is done)."""
        if self._plan is None:
            try:
                next(self._levels)
            except StopIteration as done:
                self._plan = done.value

    def result(self) -> Plan:
        """The plan, running whatever of the search is left."""
        while self._plan is None:
            self.step()
        return self._plan


def _at_once(find):
    """``find()`` (returning a Plan) as a search of one step."""
    yield from ()
    return find()


class Steering:
    """The planners over one segment database.

    Attributes
    ----------
    rule : the tank rule. arrive_radius : m. planner : one of PLANNERS.
    track : (C, L, 3) local G of every core segment frame, padded with the last frame.
    track_ry : (C, L) local heading per frame, padded likewise.
    track_centre : (C, 3), track_radius : (C,) a sphere (m, library scale) about each track.
    """

    def __init__(self, rule: TankRule, arrive_radius: float, planner: str):
        if planner not in PLANNERS:
            raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
        self.rule = rule
        self.arrive_radius = float(arrive_radius)
        self.planner = planner
        db = rule.database
        width = int(db.length.max())
        frame = np.minimum(np.arange(width)[None, :], db.length[:, None] - 1)  # (C, L)
        rows = db.offset[:, None] + frame
        self.track = db.poses[rows][..., POSITION]
        self.track_ry = db.poses[rows][..., RY]
        # A sphere about each segment's track (its box's centre; the radius padded against
        # rounding): a target farther than the radius plus the arrival radius is not reached.
        lo, hi = self.track.min(axis=1), self.track.max(axis=1)
        self.track_centre = (lo + hi) / 2
        self.track_radius = np.linalg.norm(self.track - self.track_centre[:, None], axis=2).max(
            axis=1) + 1e-9
        # Typical speed (m per frame at library scale) and turn rate (rad per frame).
        steps = np.linalg.norm(np.diff(db.poses[:, POSITION], axis=0), axis=1)
        self.step = float(np.median(steps[steps > 0]))
        self.turn_rate = float(np.max(np.abs(db.end_heading) / (db.length - 1)))
        # Climbing is much slower than swimming ahead, and fastest in the steep pitch classes.
        self.climb = ClimbTable(db)

    def search(self, request: PlanRequest) -> Search:
        """The plan of :meth:`plan` for ``request`` as a search to run a level at a time: the
        look-ahead's levels one per :meth:`Search.step`, any other planner all at once in
        :meth:`Search.result`. The plan is the same however it is run."""
        if self.planner == "lookahead" and not request.stalled.any():
            return Search(self._lookahead_levels(request))
        return Search(_at_once(lambda: self.plan(request)))

    def plan(self, request: PlanRequest) -> Plan:
        """Candidate first moves and scores for the fish of ``request``."""
        if self.planner == "greedy":
            return self._greedy(request)
        stalled = request.stalled
        if not stalled.any():
            return self._lookahead(request)
        width = self.rule.successors.shape[1]
        moves = np.full((len(stalled), width), -1, dtype=np.int64)
        score = np.full((len(stalled), width), np.inf)
        for rows, planner in ((np.flatnonzero(stalled), self._closest_approach),
                              (np.flatnonzero(~stalled), self._lookahead)):
            if len(rows):
                part = planner(request.rows(rows))
                moves[rows], score[rows] = part.moves, part.score
        return Plan(moves, score)

    # -------------------------------------------------------------------------------------

    def _local_targets(self, target, scale, start, heading, move):
        """(n, 3) the targets (n, 3) m of moves (n,) placed at start states (G (n, 3) m, heading
        (n,) rad) of fish of scales (n,), in each move's local frame at library scale: one
        point per move moved in, where moving the move's L frames out to the world cost L."""
        cos, sin = np.cos(heading), np.sin(heading)
        local = rotate_y((target - start) / scale[:, None], cos, -sin)  # R(-heading)
        local[:, 1] *= move_flip(move)  # a mirrored move's frames are F p
        return local

    def _squared_distances(self, local_target, move):
        """(n, L) squared distances from each move's (n,) frames to its local target (n, 3)
        (library scale; frames past a segment's end repeat its last)."""
        to_target = local_target[:, None, :] - self.track[move_segment(move)]
        return np.einsum("nli,nli->nl", to_target, to_target)

    def _first_inside(self, d2, scale):
        """Whether each move arrives (n,), some frame within the arrival radius of its target,
        and the first such frame (n,) (-1 if none), from squared distances (n, L)."""
        inside = d2 <= (self.arrive_radius / scale[:, None]) ** 2
        arrived = inside.any(axis=1)
        return arrived, np.where(arrived, inside.argmax(axis=1), -1)

    def _arrivals(self, target, scale, start, heading, move):
        """Whether moves (n,) arrive and their first arriving frames (n,) (see _first_inside),
        for targets (n, 3) m, scales (n,) and start states (n, 3), (n,). Only moves whose
        track's bounding sphere comes within the radius of the target are tested frame by
        frame: most candidates of a chain pass far from the point."""
        local = self._local_targets(target, scale, start, heading, move)
        segment = move_segment(move)
        off = local - self.track_centre[segment]
        reach = self.track_radius[segment] + self.arrive_radius / scale
        near = np.flatnonzero(np.einsum("ni,ni->n", off, off) <= reach * reach)
        arrived = np.zeros(len(move), dtype=bool)
        first = np.full(len(move), -1)
        if len(near):
            arrived[near], first[near] = self._first_inside(
                self._squared_distances(local[near], move[near]), scale[near])
        return arrived, first

    def _greedy(self, req: PlanRequest) -> Plan:
        return self._one_segment(req, along=False)

    def _closest_approach(self, req: PlanRequest) -> Plan:
        return self._one_segment(req, along=True)

    def _one_segment(self, req: PlanRequest, along: bool) -> Plan:
        """Score every allowed move by the distance from G to the target at its end
        (``along`` false, the paper) or at its closest frame, arrivals first by time."""
        rule = self.rule
        options, ok = rule.options(req.lower, req.upper, req.scale, req.start, req.heading,
                                   req.state)
        n, width = options.shape
        rows = np.repeat(np.arange(n), width)
        move = np.where(options >= 0, options, 0).reshape(-1)
        target, scale = req.target[rows], req.scale[rows]
        if not along:
            end, _ = end_state(self.rule.database, req.start[rows], req.heading[rows], move,
                               scale)
            off = target - end
            score = np.sqrt(np.einsum("ni,ni->n", off, off)).reshape(n, width)
            return Plan(options, np.where(ok, score, np.inf))
        d2 = self._squared_distances(
            self._local_targets(target, scale, req.start[rows], req.heading[rows], move), move)
        arrived, first = self._first_inside(d2, scale)
        closest = scale * np.sqrt(d2.min(axis=1))  # padding repeats a segment's last frame
        # Arriving beats not arriving, and earlier arrival beats later.
        score = np.where(arrived, -1e9 + first, closest).reshape(n, width)
        return Plan(options, np.where(ok, score, np.inf))

    def _lookahead(self, req: PlanRequest) -> Plan:
        return Search(self._lookahead_levels(req)).result()

    def _lookahead_levels(self, req: PlanRequest):
        """The look-ahead as a generator: it yields after each level of the beam search and
        returns the Plan (see :class:`Search`)."""
        rule = self.rule
        db = rule.database
        scale_step = self.step * req.scale
        options, ok = rule.options(req.lower, req.upper, req.scale, req.start, req.heading,
                                   req.state)
        n, width = options.shape
        best = np.full((n, width), np.inf)  # best chain score per (fish, first move column)
        # Beam entries: owner (row into the request), first move column, state, elapsed frames.
        owner = np.arange(n)
        first_col = np.zeros(n, dtype=np.int64)
        start, heading = req.start.copy(), req.heading.copy()
        states, elapsed = req.state.copy(), np.zeros(n)
        for level in range(LOOKAHEAD_DEPTH):
            level_options = options if level == 0 else rule.successors[states]
            w = level_options.shape[1]
            rows = np.repeat(np.arange(len(owner)), w)
            seg = level_options.reshape(-1)  # moves
            cols = np.tile(np.arange(w), len(owner))
            keep = seg >= 0
            rows, seg, cols = rows[keep], seg[keep], cols[keep]
            f = owner[rows]
            allowed = rule.allowed(req.lower[f], req.upper[f], req.scale[f], start[rows],
                                   heading[rows], seg)
            rows, seg, cols, f = rows[allowed], seg[allowed], cols[allowed], f[allowed]
            if not len(rows):
                break
            end, end_heading = end_state(db, start[rows], heading[rows], seg, req.scale[f])
            arrived, first = self._arrivals(req.target[f], req.scale[f], start[rows],
                                            heading[rows], seg)
            # Estimated arrival from the chain's end: how far it must still turn to face the
            # target, swim ahead and climb.
            last = req.target[f] - end
            end_ry = heading[rows] + self.track_ry[move_segment(seg), -1]
            bearing = np.abs(wrap_angle(np.arctan2(-last[:, 2], last[:, 0]) - end_ry))
            end_t = elapsed[rows] + db.length[move_segment(seg)] - 1
            ahead = np.hypot(last[:, 0], last[:, 2]) / scale_step[f]
            climb = self.climb.frames(db.move_end_state(seg), last[:, 1] / req.scale[f])
            rest = np.maximum(ahead + bearing / self.turn_rate, climb)
            eta = end_t + ESTIMATE_WEIGHT * rest
            t_arrive = elapsed[rows] + first
            score = np.where(arrived, t_arrive, eta)
            chain_first = cols if level == 0 else first_col[rows]
            np.minimum.at(best, (f, chain_first), score)
            # A segment's two moves (captured, mirrored) keep only the better one, so that near
            # twins (a segment that barely climbs) do not crowd the beam.
            twin = rows * db.n_segments + move_segment(seg)
            order = np.lexsort((score, twin))
            keep = order[np.r_[True, twin[order][1:] != twin[order][:-1]]]
            rows, seg, end, end_heading = rows[keep], seg[keep], end[keep], end_heading[keep]
            arrived, score, chain_first = arrived[keep], score[keep], chain_first[keep]
            own = owner[rows]
            # Expand the best not-yet-arrived chains of each fish.
            order = np.lexsort((score, own))
            order = order[~arrived[order]]
            own_sorted = own[order]
            rank = np.arange(len(order)) - np.searchsorted(own_sorted, own_sorted)
            order = order[rank < LOOKAHEAD_BEAM]
            if not len(order):
                break
            owner = own[order]
            first_col = chain_first[order]
            start, heading = end[order], end_heading[order]
            states = db.move_end_state(seg[order])
            elapsed = elapsed[rows[order]] + db.length[move_segment(seg[order])] - 1
            yield
        return Plan(options, np.where(ok, best, np.inf))
