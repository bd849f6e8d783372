"""Keeping fish out of each other (beyond the paper, which had one fish).

Every fish's current segment is placed when it is chosen, so its frames until the segment ends
are known in advance: its *plan*. A fish choosing its next move tests each candidate, frame by
frame, against the plans of the other fish for as long as both are known, and prefers a move
that keeps clear; when none does, the one with the most clearance. A fish whose plan ends
earlier chooses later, against this fish's plan, so two committed plans cross only when one of
the fish had no clear move at all.

Bodies are tested as two capsules each: snout (joint 0) to joint 4, and joint 4 to the base
of the tail fin (joint 7), each grown by the half-width at the widest station plus the farthest
the bent centreline strays from that chord in that frame (precomputed per library frame; at
most 1.4 cm for a 0.2 m fish of the default library, against 5.4 cm for one chord). A capsule
holds its piece of the centreline tube, so capsules that keep clear mean bodies that do not
overlap (:mod:`aquarium.motion.body_clearance` measures the centrelines themselves). Pairs of
capsules whose bounding spheres keep clear need no exact distance (the spheres' gap is a lower
bound of theirs), which leaves the exact test to the few pairs that come close.

Neighbours: every other fish up to ``NEAREST``, else the ``NEAREST`` nearest ones now (a plan
is a second or two long, far fish cannot be met), up to ``ALL_PAIRS_MAX`` fish; beyond, the
fish in the 27 grid cells around the chooser (cells as large as the farthest two plans can
bring two fish together), at most ``MAX_NEIGHBOURS``, the chooser's own cell first, and fewer
when many fish choose at once (``PAIR_BUDGET``): in crowds of thousands, far denser than bodies
can keep apart, avoidance thins out instead of costing more than the rest of the frame. The grid is
rebuilt every ``GRID_EVERY`` frames; cells are grown by the distance fish can swim in that
time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.body.skeleton import local_joints, to_world
from aquarium.motion.body_clearance import HALF_WIDTH_BL
from aquarium.motion.candidate_gaps import candidate_gaps
from aquarium.motion.fish_grid import grid_cells, grid_neighbours
from aquarium.motion.placed_plans import placed_plans
from aquarium.motion.scheduler_database import SegmentDatabase, move_flip, move_segment

# Above this many fish avoidance runs on a budget (see the module docstring and the
# scheduler's crowd rules). In the default tank with fish of 0.2 m the full search costs ~35 ms
# a frame at 100 fish and leaves 2.2 % of pair-frames overlapping, the budget 0.7 ms and
# 2.6 % (none: 2.7 %); at 10 and 30 fish the full search takes 2.9 % to 0.9 % and 1.6 %.
ALL_PAIRS_MAX = 40
MAX_NEIGHBOURS = 4
# Chooser-neighbour pairs tested per call at most: with many choosers at once (thousands of
# fish) each gets fewer neighbours, the nearest cells first, down to none (see neighbours).
PAIR_BUDGET = 1200
# Neighbours a chooser tests at most (the nearest ones now, in a tank of up to ALL_PAIRS_MAX).
NEAREST = 12
GRID_EVERY = 8
# Longest stretch of a candidate tested (frames): the longest segments of the libraries here
# are 50 frames, so a whole candidate is tested.
HORIZON = 64


@dataclass(frozen=True)
class Placements:
    """The placed plans of all K fish, as the scheduler holds them (read only).

    origin (K, 3) m, cos / sin (K,) of the heading, scale (K,), flip (K,) +1 / -1, row (K,)
    the packed row shown now, end_row (K,) one past the plan's last row.
    """

    origin: np.ndarray
    cos: np.ndarray
    sin: np.ndarray
    scale: np.ndarray
    flip: np.ndarray
    row: np.ndarray
    end_row: np.ndarray


# Joints (indices into the skeleton's 6) that end the two capsules of a body.
CAPSULE_JOINTS = (0, 3, 5)


class Avoidance:
    """Clearance of candidate moves against the other fish's plans, over one database.

    Attributes
    ----------
    joints : (F, 6, 3) float64, the centreline's joints (0, 2, 3, 4, 5, 7) of every packed
        frame, in its segment's local frame at library scale (m).
    points : (F, 3, 3) float64, joints 0, 4 and 7 of them: the ends of the two capsules.
    pad : (F, 2) float64, each capsule's half-width plus its chord's distance to the farthest
        joint it covers (m).
    """

    def __init__(self, database: SegmentDatabase, tank_lower: np.ndarray, tank_size: np.ndarray):
        db = self.database = database
        local = np.zeros_like(db.poses)
        local[:, 3:] = db.poses[:, 3:]
        joints = to_world(local, local_joints(local, db.body_length_m))  # (F, 6, 3) about G
        g = db.poses[:, None, :3]
        self.joints = np.ascontiguousarray(g + joints)
        self.points = np.ascontiguousarray(self.joints[:, list(CAPSULE_JOINTS)])
        pads = []
        for first, last in zip(CAPSULE_JOINTS[:-1], CAPSULE_JOINTS[1:], strict=True):
            piece = joints[:, first : last + 1]
            chord = piece[:, -1] - piece[:, 0]
            u = np.einsum("fji,fi->fj", piece - piece[:, :1], chord) / np.einsum(
                "fi,fi->f", chord, chord)[:, None]
            nearest = piece[:, :1] + np.clip(u, 0, 1)[..., None] * chord[:, None]
            pads.append(np.linalg.norm(piece - nearest, axis=-1).max(axis=1))
        self.pad = HALF_WIDTH_BL * db.body_length_m + np.stack(pads, axis=1)
        # Grid: a fish's plan keeps it within reach of where it is now.
        self.reach = float(np.linalg.norm(self.points - g, axis=-1).max() + self.pad.max())
        self.tank_lower = np.asarray(tank_lower, dtype=np.float64)
        self.tank_size = np.asarray(tank_size, dtype=np.float64)
        self._grid_frame = -GRID_EVERY
        self._grid = None

    # -------------------------------------------------------------------------------------

    def neighbours(self, fish: np.ndarray, where: Placements, positions: np.ndarray,
                   frame: int, max_step: float) -> np.ndarray:
        """(n, M) int64 neighbours of ``fish`` (n,) (-1 padding), never the fish itself; at most
        ``PAIR_BUDGET`` pairs in all (M may be 0)."""
        k = len(where.row)
        cap = min(PAIR_BUDGET // max(len(fish), 1), NEAREST)
        if k - 1 <= cap:
            others = np.broadcast_to(np.arange(k), (len(fish), k))
            return np.where(others == fish[:, None], -1, others)
        if k <= ALL_PAIRS_MAX:
            # The nearest ``cap`` fish now: the ones a plan of a second or so can meet.
            d = np.linalg.norm(positions[fish][:, None] - positions[None], axis=-1)
            d[np.arange(len(fish)), fish] = np.inf
            return np.argpartition(d, cap - 1, axis=1)[:, :cap]
        if self._grid is None or frame - self._grid_frame >= GRID_EVERY or \
                self._grid[0] != k:
            self._build_grid(where, positions, frame, max_step)
        _, size, dims, order, start, _ = self._grid
        most = min(MAX_NEIGHBOURS, cap)
        return grid_neighbours(np.ascontiguousarray(fish, dtype=np.int64), positions,
                               self.tank_lower, size, dims, order, start, most)

    def _build_grid(self, where, positions, frame, max_step):
        k = len(where.row)
        size = 2 * (self.reach * where.scale.max() + GRID_EVERY * max_step * where.scale.max())
        dims = np.maximum(np.ceil(self.tank_size / size).astype(np.int64), 1)
        order, start = grid_cells(positions, self.tank_lower, float(size), dims)
        self._grid = (k, float(size), dims, order, start, frame)
        self._grid_frame = frame

    def clearance(
        self,
        start: np.ndarray,
        cos: np.ndarray,
        sin: np.ndarray,
        scale: np.ndarray,
        moves: np.ndarray,
        neighbours: np.ndarray,
        where: Placements,
        margin: np.ndarray | None = None,
        give: np.ndarray | None = None,
        first_frame: int = 1,
        frames: int = HORIZON,
    ) -> np.ndarray:
        """Clearance (n, W) float64 of each candidate move (n, W) of n choosers, placed at G
        ``start`` (n, 3) with heading cos / sin (n,) and ``scale`` (n,), against the plans of
        their ``neighbours`` (n, M), over the frames both are known: the least gap (m) where
        it is >= 0 (clear; +inf where nothing is known to meet); where capsules overlap, minus
        the sum over frames of the overlap depth (m frames), so that among blocked moves the
        one that overlaps least, and most briefly, scores highest (one already touching a
        fish when it chooses leaves it soonest). -inf for padding (moves -1). Gaps below
        ``margin`` (n,) m (default 0) are exact; larger ones may be lower bounds (from boxes and
        bounding spheres), which is all a choice between "clear by the margin" and not needs.

        ``give`` (n,) m a frame, when given, is how fast pushes can part the chooser from a
        plan (:mod:`aquarium.motion.collision_response`): the gap m frames on counts
        ``give (m + 1)`` more, so that a move whose overlap the pushes can undo before it
        happens counts as clear.

        The candidate's frames from ``first_frame`` on are tested, its frame ``first_frame + m``
        against the plans' rows ``m`` frames on from ``where.row``: 1 for a fish at a segment's
        end (frame 0 is the joint pose, shown already), 0 for one being placed; at most
        ``frames`` of them."""
        db = self.database
        n, w = moves.shape
        seg, flip = move_segment(np.maximum(moves, 0)), move_flip(np.maximum(moves, 0))
        length = db.length[seg]
        span = int(min(frames, length.max() - first_frame)) if n else 0
        j = np.maximum(neighbours, 0)  # (n, M)
        # Frames past the end of every neighbour's plan meet nothing known: only the first h
        # are tested. (The scores still reduce over all ``span`` frames, the rest +inf, so that
        # the sum of depths adds in the same order whatever h is.)
        known = np.where(neighbours >= 0, where.end_row[j] - where.row[j], 0)
        h = min(span, int(known.max(initial=0)))
        if h <= 0:
            return np.where(moves >= 0, np.inf, -np.inf)  # nothing known to meet
        m = np.arange(h)
        shown = first_frame + m  # the candidate's frames, m frames from now
        crow = db.offset[seg][..., None] + np.minimum(shown, length[..., None] - 1)  # (n, W, H)
        cvalid = (shown < length[..., None]) & (moves >= 0)[..., None]
        margin = np.zeros(n) if margin is None else margin
        # The candidates (n W plans) and the neighbours' plans (n M), each with its box (the
        # candidates' grown by the margin).
        c, cpad, c_lo, c_hi = placed_plans(
            self.points, self.pad, crow.reshape(n * w, h), cvalid.reshape(n * w, h),
            np.repeat(start, w, axis=0), np.repeat(cos, w), np.repeat(sin, w),
            np.repeat(scale, w), flip.reshape(-1), np.repeat(margin, w))
        c, cpad = c.reshape(n, w, h, 3, 3), cpad.reshape(n, w, h, 2)
        c_lo, c_hi = c_lo.reshape(n, w, 3), c_hi.reshape(n, w, 3)
        mm = j.shape[1]
        jrow = where.row[j][..., None] + m  # (n, M, H)
        jvalid = (jrow < where.end_row[j][..., None]) & (neighbours >= 0)[..., None]
        jrow = np.minimum(jrow, where.end_row[j][..., None] - 1)
        jj = j.reshape(-1)
        o, opad, o_lo, o_hi = placed_plans(
            self.points, self.pad, jrow.reshape(n * mm, h), jvalid.reshape(n * mm, h),
            where.origin[jj], where.cos[jj], where.sin[jj], where.scale[jj],
            where.flip[jj], np.zeros(n * mm))
        o, opad = o.reshape(n, mm, h, 3, 3), opad.reshape(n, mm, h, 2)
        o_lo, o_hi = o_lo.reshape(n, mm, 3), o_hi.reshape(n, mm, 3)
        per_frame = np.full((n, w, span), np.inf)
        # Whole-plan boxes first: a candidate and a plan whose boxes (grown by the pads) keep
        # apart cannot meet, and most pairs are such in a tank of a few dozen fish.
        meet = np.all((c_lo[:, :, None] <= o_hi[:, None]) & (o_lo[:, None] <= c_hi[:, :, None]),
                      axis=-1)  # (n, W, M)
        a, wc, b = np.nonzero(meet)
        candidate_gaps(a, wc, b, c, cpad, o, opad, cvalid, jvalid,
                       np.ascontiguousarray(margin, dtype=np.float64), per_frame, h)
        if give is not None:
            per_frame += give[:, None, None] * np.arange(1, span + 1)
        least = per_frame.min(axis=2, initial=np.inf)
        depth = np.minimum(per_frame, 0.0).sum(axis=2)
        score = np.where(least >= 0, least, depth)
        return np.where(moves >= 0, score, -np.inf)


def bounding_spheres(points: np.ndarray, pad: np.ndarray):
    """Centres (..., 2, 3) and radii (..., 2) m of the spheres around the two capsules with
    ends ``points`` (..., 3, 3) and pads (..., 2)."""
    axis = points[..., 1:, :] - points[..., :-1, :]
    return ((points[..., 1:, :] + points[..., :-1, :]) / 2,
            np.sqrt(np.einsum("...i,...i->...", axis, axis)) / 2 + pad)


