"""Collision response: bodies that are, or are about to be, too close are pushed apart.

Avoidance (:mod:`aquarium.motion.avoidance`) chooses moves that keep clear of the other fish's
plans, but a fish already beside another when it chooses may have no clear move, and every
overlap begins in such a move. So each frame, after the choices, every pair of fish whose
bodies come closer than the clearance (``CLEARANCE_BL`` body lengths between the capsules that
hold the bodies, the avoidance's capsules) over the next ``HORIZON`` planned frames is parted:
each fish's current placement (its segment's origin and the next segment's origin together,
so the chain of segments stays continuous) is displaced along the direction that parts the two
capsules fastest at the frame of closest approach, at the rate that clears them by that frame.

The push is limited to ``PUSH_BL_PER_S`` body lengths a second. Fish of the libraries here
cruise at 0.5-1.0 body lengths a second (10th-90th percentile of G's speed in the default and
the other benchmark library), so a push of a quarter body length a second changes a pushed
fish's velocity by less than half that spread and turns its track by at most atan(0.25 / 0.5),
about 27 degrees, at the slowest cruise: a nudge, which a fish gives with its pectoral fins,
not a teleport. Shown poses move by at most that much more a frame than the library's own
steps (continuity). A pair's push is shared inversely to mass (body length cubed, fish of one
shape): the bigger fish gives way less.

Last, bodies that still overlap (their centrelines, not the capsules, which hold each body
with room to spare) are parted by up to ``EXACT_STEPS`` more of the library's largest steps: a
tail swept into a neighbour as a segment starts closes faster than the capsule pushes part.
Bodies overlapping even after that get ``LAST_STEPS`` more, over further sweeps for as long as
each leaves the bodies less deep in each other: beside a fish held at the glass, the other
fish gives way alone, and a fish squeezed between two held ones works its way out.

Which pairs are tested: with up to ``ALL_PAIRS_MAX`` fish, every pair whose G are close enough
to meet within the horizon; beyond, ``CROWD_SLICE`` fish in turn on one frame in
``CROWD_EVERY``, each against its neighbours on the avoidance's spatial grid (in crowds of
thousands, denser than bodies can keep apart, the response thins out with avoidance instead of
costing more than the frame).

The scheduler clamps each push to the swimmable box and keeps the guarantee of its tank rule
(:meth:`aquarium.motion.scheduler.Scheduler._apply_pushes`); before these pushes it takes
bodies off the glass (:mod:`aquarium.motion.glass_push`).
"""

from __future__ import annotations

import numpy as np

from aquarium.motion.avoidance import Avoidance, Placements, bounding_spheres
from aquarium.motion.body_clearance import HALF_WIDTH_BL
from aquarium.motion.contact_sweeps import (
    NEEDS_JOINTS,
    PARTED,
    body_sweep,
    clamped,
    contact_sweep,
    first_pushed,
    planned_gaps,
    retested,
)
from aquarium.motion.pair_finding import boxes_meet, near_pairs
from aquarium.motion.placed_plans import placed_plans
from aquarium.motion.scheduler_database import SegmentDatabase

# Planned frames looked ahead (0.2 s at 30 fps): the nudges start a few frames before a
# contact, which the contact pushes then hold off (12 frames left as much overlap, at twice
# the cost).
HORIZON = 6
# Gap kept between capsules (body lengths): above zero so that rounding and the unknown frames
# past a plan's end leave the bodies clear.
CLEARANCE_BL = 0.06
PUSH_BL_PER_S = 0.25
ALL_PAIRS_MAX = 256
# ... beyond, CROWD_SLICE fish in turn, on one frame in CROWD_EVERY.
CROWD_SLICE = 32
CROWD_EVERY = 3
# Passes over the pairs still in contact after the first pushes (a fish between two others);
# none in crowds of more than ALL_PAIRS_MAX fish.
CONTACT_SWEEPS = 3
# Bodies in contact are pushed at most this many of the library's largest steps a frame.
CONTACT_STEPS = 1.0
# ... and bodies through the glass as many, before any of these pushes (glass_push.py).
GLASS_STEPS = CONTACT_STEPS
# ... and bodies (centrelines) still overlapping after that at most this many more.
EXACT_STEPS = 1.0
EXACT_SWEEPS = 3
# ... and bodies still overlapping after those sweeps, this many more steps over up to as many
# more sweeps, while each leaves them less deep in each other: by the glass a fish whose
# neighbour is held there must give way alone (at 30 fish of 0.2 m the overlaps left began
# so: a fish beside another under the surface turning its tail into it, the other unable to
# rise), and a fish squeezed between two held ones takes a few sweeps to find the way out.
LAST_STEPS = 1.0
LAST_SWEEPS = 8
# Gap kept between the bodies themselves in that last pass (body lengths): above rounding,
# far below what shows.
EXACT_CLEARANCE_BL = 0.01


class CollisionResponse:
    """Per-frame pushes that part fish over one database's capsules (see the module)."""

    def __init__(self, avoidance: Avoidance):
        self.avoidance = avoidance
        db: SegmentDatabase = avoidance.database
        self.fps = db.fps
        self.max_step = db.max_step
        self.remaining_low, self.remaining_high = remaining_boxes(db)

    def pushes(self, where: Placements, positions: np.ndarray, body_length: np.ndarray,
               frame: int, bounds=None, centrelines=None) -> tuple[np.ndarray, np.ndarray]:
        """Fish to push (n,) int64 and their displacements (n, 3) m this frame; ``positions``
        (K, 3) are the G shown this frame, ``body_length`` (K,) m. ``bounds(fish, contact)``,
        when given, answers the least and greatest shift (m, 3), (m, 3) each of ``fish`` (m,)
        may take, ``contact`` (m,) bool where it is in contact (each side of 0: the scheduler's
        box and tank rule); a fish held back by them
        leaves the rest of a contact to the other fish of the pair (the sweeps).
        ``centrelines(fish)``, when given, answers the centrelines (m, J, 3) m of ``fish``
        (m,) as shown this frame, for the last, exact pass over bodies in contact."""
        none = np.zeros(0, dtype=np.int64), np.zeros((0, 3))
        i, j = self._pairs(where, positions, body_length, frame)
        if not len(i):
            return none
        # np.unique's fish and inverse, by counting (its sort was a tenth of a crowd's pushes).
        ends = np.concatenate([i, j])
        fish = np.flatnonzero(np.bincount(ends, minlength=len(positions)))
        place = np.empty(len(positions), dtype=np.int64)
        place[fish] = np.arange(len(fish))
        back = place[ends]
        caps, pads, valid, lo, hi = self.plans(where, fish)
        a, b = back[: len(i)], back[len(i):]
        # Plans' boxes first: most candidate pairs do not come near within the horizon.
        clear = CLEARANCE_BL * (body_length[i] + body_length[j]) / 2
        meet = boxes_meet(lo, hi, a, b, clear)
        a, b, clear = a[meet], b[meet], clear[meet]
        if not len(a):
            return none
        bodies = _capsules(caps, pads)
        # (P, H) m, (P, H, 3)
        gap, direction = planned_gaps(a, b, clear, valid[a] & valid[b], *bodies)
        # the pairs a shift can bring into contact, their gaps now
        near = a, b, np.ascontiguousarray(gap[:, 0])
        # Closing the deficit at frame m by then takes deficit / (m + 1) a frame from now.
        rate = (clear[:, None] - gap) / np.arange(1, gap.shape[1] + 1)
        worst = rate.argmax(axis=1)
        rows = np.arange(len(a))
        speed = rate[rows, worst]
        push = speed > 0
        if not push.any():
            return none
        touching = gap[push, 0] < clear[push]
        a, b, clear = a[push], b[push], clear[push]
        part = speed[push, None] * direction[rows[push], worst[push]]  # (P, 3), moves a off b
        share_a = _share(body_length[fish], a, b)
        shift = np.zeros((len(fish), 3))
        _part(shift, a, b, part, share_a)
        # Bodies in contact now are kept from entering each other at up to the fastest a fish
        # swims (CONTACT_STEPS of the library's largest step): two bodies that meet slide
        # along each other rather than pass through; the anticipating nudge is held to
        # PUSH_BL_PER_S.
        contact = np.zeros(len(fish), dtype=bool)
        contact[a[touching]] = contact[b[touching]] = True
        step = self.max_step * where.scale[fish]  # the library's largest step, per fish
        limit = np.where(contact, CONTACT_STEPS * step,
                         PUSH_BL_PER_S * body_length[fish] / self.fps)
        shift = limited(shift, limit)
        clamp = _Clamp(bounds, fish)
        shift = clamp(shift, contact)
        a, b, clear, share_a = a[touching], b[touching], clear[touching], share_a[touching]
        if len(positions) <= ALL_PAIRS_MAX:
            shift = _contact_sweeps(shift, bodies, a, b, clear, share_a[:, 0].copy(), limit,
                                    clamp)
            if centrelines is not None:
                shift = self._part_bodies(shift, bodies, *near, fish, centrelines, body_length,
                                          limit + step * EXACT_STEPS, step * LAST_STEPS,
                                          clamp)
        moved = np.flatnonzero(np.any(shift != 0, axis=1))
        return fish[moved], shift[moved]

    def _part_bodies(self, shift, bodies, a, b, gap, fish, centrelines, body_length, limit,
                     last, clamp):
        """``shift`` (n, 3) m of ``fish`` (n,) with those of the pairs ``a``, ``b`` (P,)
        (indices into fish) whose bodies, as shown after it, still overlap parted by their
        centrelines' deficit, each fish's shift held to ``limit`` (n,) m over EXACT_SWEEPS
        sweeps, then to ``limit + last`` (n,) m over up to LAST_SWEEPS more while bodies
        still overlap and each sweep leaves them less deep, and always to its bounds
        (``clamp``, a :class:`_Clamp`). Only pairs whose shifted capsules (``bodies``, frame
        0) meet can overlap, and only pairs whose capsules' ``gap`` (P,) m (a lower bound)
        before the shift is within the two fish's shifts can meet.

        The capsules hold each body with room to spare (pads for the bend), so pushes that
        part capsules at up to CONTACT_STEPS a frame can fall short only where the capsules
        close faster (a tail swept into a neighbour as a segment starts, at up to a third of
        a body length a frame in the libraries here); the bodies themselves are then a few
        millimetres apart from touching, which one more library step (EXACT_STEPS) parts, or,
        where one fish of the pair is held at the glass, ``last`` more for the other."""
        lengths = body_length[fish]
        need = (HALF_WIDTH_BL + EXACT_CLEARANCE_BL / 2) * (lengths[a] + lengths[b])
        share_a = _share(lengths, a, b)[:, 0]
        # A capsule holds its piece of the body's tube (half-width plus the bend's stray), so
        # the centrelines are at least the capsules' gap plus both half-widths apart.
        touch = HALF_WIDTH_BL * (lengths[a] + lengths[b])
        room = need - touch
        joints = np.zeros((0, 0, 3))  # found when first needed
        overlapping = len(a)
        active = np.arange(len(a))  # the pairs whose answer can change (retested)
        last_depth = np.inf
        for sweep in range(EXACT_SWEEPS + LAST_SWEEPS):
            cap = limit if sweep < EXACT_SWEEPS else limit + last
            if sweep == EXACT_SWEEPS and not overlapping:
                # The last sweeps run only where bodies still overlap (not merely come within
                # the clearance), which the first sweeps leave in few frames of a crowd.
                break
            found = body_sweep(shift, a, b, gap, room, need, touch, share_a, active,
                               *bodies, joints, cap)
            if found[0] == NEEDS_JOINTS:
                joints = np.ascontiguousarray(centrelines(fish))  # (n, J, 3)
                found = body_sweep(shift, a, b, gap, room, need, touch, share_a, active,
                                   *bodies, joints, cap)
            what, parted, short, overlapping, depth = found
            if what != PARTED:
                break
            if sweep > EXACT_SWEEPS and depth >= last_depth:
                # A last sweep that left them no less deep in each other: what is left is
                # held (by the glass, the box), and more sweeps would find it so again.
                break
            last_depth = depth
            parted = clamp(parted)
            active = retested(shift, parted, a, b, short)
            shift = parted
        return shift

    def largest_push(self, scale: np.ndarray) -> np.ndarray:
        """(n,) m: the most a fish of ``scale`` (n,) (body length over the library's) is pushed
        in a frame, in contact and off the glass (:mod:`aquarium.motion.glass_push`); the
        anticipating nudges are smaller. A shown pose moves at most this much more a frame than
        the library's own steps."""
        steps = GLASS_STEPS + CONTACT_STEPS + EXACT_STEPS + LAST_STEPS
        return steps * self.max_step * np.asarray(scale)

    def plans(self, where: Placements, fish: np.ndarray):
        """Capsule ends (n, H, 3, 3), pads (n, H, 2) m, validity (n, H) and boxes' lower and
        upper corners (n, 3) m of the planned frames of ``fish`` (n,) from the one shown now."""
        rows = where.row[fish, None] + np.arange(HORIZON)
        end = where.end_row[fish, None]
        valid = rows < end
        rows = np.minimum(rows, end - 1)
        avoidance = self.avoidance
        caps, pads, lo, hi = placed_plans(
            avoidance.points, avoidance.pad, rows, valid, where.origin[fish], where.cos[fish],
            where.sin[fish], where.scale[fish], where.flip[fish], np.zeros(len(fish)))
        return caps, pads, valid, lo, hi

    def _pairs(self, where: Placements, positions: np.ndarray, body_length: np.ndarray,
               frame: int) -> tuple[np.ndarray, np.ndarray]:
        """Candidate pairs (P,), (P,) of fish that may come within the clearance."""
        k = len(positions)
        if k > ALL_PAIRS_MAX:
            return self._crowd_pairs(where, positions, frame)
        # A fish's capsules stay within reach of its G over the horizon (each frame's capsules
        # within reach of that frame's G, which moves at most max_step a frame).
        reach = where.scale * (self.avoidance.reach + HORIZON * self.max_step) + (
            CLEARANCE_BL * body_length)
        return near_pairs(positions, reach)

    def _crowd_pairs(self, where: Placements, positions: np.ndarray, frame: int):
        k = len(positions)
        # Not in the frame of the avoidance's crowd tests (those choose while the frame index
        # is a multiple of CROWD_EVERY, one less than the index this frame is shown at), so
        # that the two never add up in one frame.
        if frame % CROWD_EVERY != 2:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        slices = -(-k // CROWD_SLICE)
        fish = np.arange(frame // CROWD_EVERY % slices, k, slices)
        near = self.avoidance.neighbours(fish, where, positions, frame, self.max_step)
        i = np.repeat(fish, near.shape[1])
        j = near.reshape(-1)
        keep = j >= 0
        return i[keep], j[keep]


class _Clamp:
    """Shifts (n, 3) m of ``fish`` (n,) clipped to their bounds (``pushes``'s ``bounds``; none
    when it is None), each fish's found when it is first pushed this frame: in the first
    pushes, in contact or not as they say; in a sweep, in contact (only contacts are swept).
    So a fish first pushed in a sweep, the third of a squeeze, can give way too."""

    def __init__(self, bounds, fish: np.ndarray):
        self.bounds, self.fish = bounds, fish
        self.least, self.most = np.zeros((len(fish), 3)), np.zeros((len(fish), 3))
        self.known = np.zeros(len(fish), dtype=bool)

    def __call__(self, shift: np.ndarray, contact: np.ndarray | None = None) -> np.ndarray:
        if self.bounds is None:
            return shift
        new = first_pushed(shift, self.known)
        if len(new):
            touching = np.ones(len(new), dtype=bool) if contact is None else contact[new]
            self.least[new], self.most[new] = self.bounds(self.fish[new], touching)
            self.known[new] = True
        return clamped(shift, self.least, self.most)


def _share(lengths: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(P, 1) the share of each pair's push that fish ``a`` (P,) takes, fish of ``lengths``
    (n,) m: inversely to mass (length cubed, fish of one shape), b takes the rest."""
    mass = lengths ** 3
    return (mass[b] / (mass[a] + mass[b]))[:, None]


def _part(shift: np.ndarray, a: np.ndarray, b: np.ndarray, part: np.ndarray,
          share_a: np.ndarray) -> None:
    """Add each pair's ``part`` (P, 3) m, which moves fish ``a`` (P,) off fish ``b`` (P,), to
    ``shift`` (n, 3) in place: ``share_a`` (P, 1) of it to a, the rest against b."""
    np.add.at(shift, a, part * share_a)
    np.add.at(shift, b, part * (share_a - 1))


def _contact_sweeps(shift, bodies, a, b, clear, share_a, limit, clamp):
    """``shift`` (n, 3) m with the pairs ``a``, ``b`` (P,) whose capsules (``bodies``, of
    :func:`_capsules`; the first frame's) are in contact parted over CONTACT_SWEEPS
    sweeps: a fish pushed off one body may be pushed into another, so what is still closer
    than ``clear`` (P,) m after the shifts so far is parted again, ``share_a`` (P,) of it
    moving a, each fish's shift held to ``limit`` (n,) m and its bounds (``clamp``)."""
    active = np.arange(len(a))  # the pairs whose answer can change (retested)
    for _ in range(CONTACT_SWEEPS):
        parted, short = contact_sweep(shift, a, b, clear, share_a, active, *bodies, limit)
        if not len(short):
            break
        parted = clamp(parted)
        active = retested(shift, parted, a, b, short)
        shift = parted
    return shift


def limited(shift: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """``shift`` (n, 3) scaled down where longer than ``limit`` (n,)."""
    size = np.linalg.norm(shift, axis=1)
    return shift * np.minimum(1.0, limit / np.maximum(size, 1e-300))[:, None]


def _capsules(caps: np.ndarray, pads: np.ndarray) -> tuple[np.ndarray, ...]:
    """The two capsules of each of n fish over H frames, as :mod:`contact_sweeps` reads them:
    their bounding spheres' centres (n, H, 2, 3) and radii (n, H, 2), their ends ``caps``
    (n, H, 3, 3) and pads (n, H, 2) m; found once a frame for every pair the fish is in."""
    centre, radius = bounding_spheres(caps, pads)
    return tuple(np.ascontiguousarray(x) for x in (centre, radius, caps, pads))


def remaining_boxes(db: SegmentDatabase) -> tuple[np.ndarray, np.ndarray]:
    """(F, 3), (F, 3) the lowest and highest local G (m, library scale) over each packed frame
    and the frames after it in its segment: the room the rest of a segment needs."""
    low = np.empty((len(db.poses), 3))
    high = np.empty((len(db.poses), 3))
    for start, length in zip(db.offset, db.length, strict=True):
        g = db.poses[start : start + length, :3][::-1]
        low[start : start + length] = np.minimum.accumulate(g, axis=0)[::-1]
        high[start : start + length] = np.maximum.accumulate(g, axis=0)[::-1]
    return low, high
