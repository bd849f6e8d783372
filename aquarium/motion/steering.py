"""Steering fish through control points C_0..C_m (paper 5.1).

Each fish seeks its current target; when G comes within ``arrive_radius`` of it at ANY frame the
target moves to the next point, and to -1 once all are reached. At a segment end a seeking fish
chooses among the moves (successors, as captured or mirrored vertically) the tank rule allows
(never an unsafe one):

- ``greedy``: the segment that brings G closest to the target anywhere along it (the paper's
  "closest position"; measuring the whole segment, not only its end, keeps a fish from
  circling a point it keeps overshooting), the earliest arrival winning when several arrive.
- ``lookahead``: a beam search ``depth`` segments deep over the graph. A chain that passes
  within the radius at any of its frames scores the frame it arrives at; any other chain an
  estimated arrival time from its end, ``t + k max(d_xz / v + |bearing| / w, |d_y| / c)``
  (frames so far; horizontal distance over the typical speed plus heading error over the best
  turn rate; or the height still to climb over the best climb rate, whichever is longer). The
  estimate is optimistic (straight line, best rates), so it is weighted by
  ``k = ESTIMATE_WEIGHT`` > 1: a chain that really arrives beats one that only promises to
  arrive a little earlier.
  The first segment of the best chain is taken, and the search is redone at the next
  segment end. The estimate can be optimistic for a point close to the glass, where the tank
  rule leaves only a narrow approach: the deterministic search then repeats the same near
  miss, lap after lap. So a fish that has sought the same point for ``STALL_FRAMES`` frames
  plans greedily until it gets there (closest approach along whole segments breaks the cycle).
"""

from __future__ import annotations

import numpy as np

from aquarium.motion.scheduler_database import move_flip, move_segment
from aquarium.motion.scheduler_tank import rotate_y
from aquarium.pose import POSITION, RY, wrap_angle

PLANNERS = ("lookahead", "greedy")
LOOKAHEAD_DEPTH = 3
LOOKAHEAD_BEAM = 8
# Weight of the optimistic remaining-time estimate (see the module docstring). Measured on the
# benchmark's point sets: 1.0 -> lookahead 3314 / 997 frames (constructed / swimmer-derived
# default library), 1.25 -> 2689 / 975, 1.5 and 2.0 no better.
ESTIMATE_WEIGHT = 1.25
# A lookahead fish still seeking the same point after this many frames (30 s at 30 fps, three
# times a typical lookahead leg of the benchmark sets, ~300 frames) plans greedily.
STALL_FRAMES = 900


class Steering:
    """Control points for the fish of one scheduler (created by ``set_control_points``).

    Attributes
    ----------
    points : (m, 3) float64, control points (m). arrive_radius : m. planner : one of PLANNERS.
    track : (C, L, 3) local G of every core segment frame, padded with the last frame.
    track_ry : (C, L) local heading per frame; valid : (C, L) bool, real frames.
    """

    def __init__(self, scheduler, points: np.ndarray, arrive_radius: float, planner: str):
        if planner not in PLANNERS:
            raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
        self.scheduler = scheduler
        self.points = points
        self.arrive_radius = float(arrive_radius)
        self.planner = planner
        db = scheduler.database
        width = int(db.length.max())
        frame = np.minimum(np.arange(width)[None, :], db.length[:, None] - 1)  # (C, L)
        rows = db.offset[:, None] + frame
        self.track = db.poses[rows][..., POSITION]
        self.track_ry = db.poses[rows][..., RY]
        self.valid = np.arange(width)[None, :] < db.length[:, None]
        # Typical speed (m per frame at library scale) and turn rate (rad per frame).
        steps = np.linalg.norm(np.diff(db.poses[:, POSITION], axis=0), axis=1)
        self.step = float(np.median(steps[steps > 0]))
        self.turn_rate = float(np.max(np.abs(db.end_heading) / (db.length - 1)))
        # Climbing is much slower than swimming ahead: the best height change per frame.
        self.climb_rate = float(np.max(np.abs(db.end_position[:, 1]) / (db.length - 1)))
        self.climb_rate = max(self.climb_rate, 1e-3 * self.step)
        self.since = np.full(scheduler.n_fish, scheduler.frame_index)  # frame the target was set

    def check_arrivals(self, positions: np.ndarray) -> None:
        """Advance the target of every fish whose G (K, 3) lies within the radius of it."""
        sched = self.scheduler
        seeking = np.flatnonzero(sched.target >= 0)
        if not len(seeking):
            return
        d = np.linalg.norm(positions[seeking] - self.points[sched.target[seeking]], axis=1)
        arrived = seeking[d <= self.arrive_radius]
        nxt = sched.target[arrived] + 1
        self.since[arrived] = sched.frame_index
        sched.target[arrived] = np.where(nxt < len(self.points), nxt, -1)

    # -------------------------------------------------------------------------------------

    def _evaluate(self, fish, start, heading, move, elapsed):
        """Distances, times and arrivals along moves (n,) placed at start states (n, 3), (n,):
        d (n, L) to the target, frame times t (n, L), valid (n, L), arrived (n,), first
        arrival frame (n,) (-1 if none), heading per frame (n, L), to_target (n, L, 3)."""
        sched = self.scheduler
        scale = sched.scale[fish]
        target = self.points[sched.target[fish]]
        segment = move_segment(move)
        local = self.track[segment]
        local[..., 1] *= move_flip(move)[:, None]  # fancy indexing made a copy
        cos, sin = np.cos(heading)[:, None], np.sin(heading)[:, None]
        g = start[:, None, :] + scale[:, None, None] * rotate_y(local, cos, sin)
        to_target = target[:, None, :] - g
        d = np.linalg.norm(to_target, axis=-1)  # (n, L)
        t = elapsed[:, None] + np.arange(g.shape[1])[None, :]
        valid = self.valid[segment]
        inside = (d <= self.arrive_radius) & valid
        arrived = inside.any(axis=1)
        first = np.where(arrived, inside.argmax(axis=1), -1)
        return d, t, valid, arrived, first, heading[:, None] + self.track_ry[segment], to_target

    def _greedy(self, fish, speed_bin):
        sched = self.scheduler
        options, ok = sched.options(fish, speed_bin)
        n, width = options.shape
        rows = np.repeat(np.arange(n), width)
        f = fish[rows]
        move = np.where(options >= 0, options, 0).reshape(-1)
        d, t, valid, arrived, first, _, _ = self._evaluate(
            f, sched.origin[f], sched.heading[f], move, np.zeros(len(f))
        )
        closest = np.where(valid, d, np.inf).min(axis=1)
        # Arriving beats not arriving, and earlier arrival beats later.
        score = np.where(arrived, -1e9 + first, closest).reshape(n, width)
        score = np.where(ok, score, np.inf)
        best = options[np.arange(n), score.argmin(axis=1)]
        stuck = ~ok.any(axis=1)
        if stuck.any():
            best[stuck] = sched.pick_allowed(fish[stuck], speed_bin[stuck], options[stuck],
                                             ok[stuck])
        return best

    def _lookahead(self, fish, speed_bin):
        sched = self.scheduler
        db = sched.database
        scale_step = self.step * sched.scale
        n = len(fish)
        # Beam entries: owner (row into fish), first move, state, elapsed frames, best score.
        owner = np.arange(n)
        first_seg = np.full(n, -1, dtype=np.int64)
        start, heading = sched.origin[fish].copy(), sched.heading[fish].copy()
        bins, elapsed = speed_bin.copy(), np.zeros(n)
        best_score = np.full(n, np.inf)
        best_first = np.full(n, -1, dtype=np.int64)
        for level in range(LOOKAHEAD_DEPTH):
            options = sched.successors[bins]
            width = options.shape[1]
            rows = np.repeat(np.arange(len(owner)), width)
            seg = options.reshape(-1)  # moves
            keep = seg >= 0
            rows, seg = rows[keep], seg[keep]
            f = fish[owner[rows]]
            ok, end, end_heading = sched.allowed(f, start[rows], heading[rows], seg)
            rows, seg, f, end, end_heading = rows[ok], seg[ok], f[ok], end[ok], end_heading[ok]
            if not len(rows):
                break
            d, t, valid, arrived, first, ry, to_target = self._evaluate(
                f, start[rows], heading[rows], seg, elapsed[rows]
            )
            bearing = np.abs(wrap_angle(np.arctan2(-to_target[..., 2], to_target[..., 0]) - ry))
            # Estimated arrival from the chain's end (padding repeats the last frame).
            end_t = elapsed[rows] + db.length[move_segment(seg)] - 1
            ahead = np.hypot(to_target[:, -1, 0], to_target[:, -1, 2]) / scale_step[f]
            climb = np.abs(to_target[:, -1, 1]) / (self.climb_rate * sched.scale[f])
            rest = np.maximum(ahead + bearing[:, -1] / self.turn_rate, climb)
            eta = end_t + ESTIMATE_WEIGHT * rest
            t_arrive = elapsed[rows] + first
            score = np.where(arrived, t_arrive, eta)
            chain_first = np.where(level == 0, seg, first_seg[rows])
            # A segment's two moves (captured, mirrored) keep only the better one, so that near
            # twins (a segment that barely climbs) do not crowd the beam.
            twin = rows * db.n_segments + move_segment(seg)
            order = np.lexsort((score, twin))
            keep = order[np.r_[True, twin[order][1:] != twin[order][:-1]]]
            rows, seg, end, end_heading = rows[keep], seg[keep], end[keep], end_heading[keep]
            arrived, score, chain_first = arrived[keep], score[keep], chain_first[keep]
            own = owner[rows]
            # Best finished or estimated chain per fish so far.
            order = np.lexsort((score, own))
            own_sorted = own[order]
            head = np.r_[True, own_sorted[1:] != own_sorted[:-1]]
            top = order[head]
            better = score[top] < best_score[own[top]]
            best_score[own[top[better]]] = score[top[better]]
            best_first[own[top[better]]] = chain_first[top[better]]
            # Expand the best not-yet-arrived chains of each fish.
            open_ = np.flatnonzero(~arrived[order])
            order = order[open_]
            own_sorted = own[order]
            rank = np.arange(len(order)) - np.searchsorted(own_sorted, own_sorted)
            order = order[rank < LOOKAHEAD_BEAM]
            owner = own[order]
            first_seg = chain_first[order]
            start, heading = end[order], end_heading[order]
            bins = db.move_end_state(seg[order])
            elapsed = elapsed[rows[order]] + db.length[move_segment(seg[order])] - 1
            if not len(order):
                break
        missing = best_first < 0
        if missing.any():
            options, ok = sched.options(fish[missing], speed_bin[missing])
            best_first[missing] = sched.pick_allowed(fish[missing], speed_bin[missing], options,
                                                     ok)
        return best_first

    def choose(self, fish: np.ndarray, speed_bin: np.ndarray) -> np.ndarray:
        """Next move (n,) for seeking ``fish`` (n,) at a segment end in ``speed_bin``."""
        if self.planner == "greedy":
            return self._greedy(fish, speed_bin)
        chosen = np.empty(len(fish), dtype=np.int64)
        stalled = self.scheduler.frame_index - self.since[fish] > STALL_FRAMES
        if stalled.any():
            chosen[stalled] = self._greedy(fish[stalled], speed_bin[stalled])
        if not stalled.all():
            chosen[~stalled] = self._lookahead(fish[~stalled], speed_bin[~stalled])
        return chosen
