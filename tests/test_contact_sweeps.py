"""The collision response's compiled sweeps against the numpy geometry of body_clearance."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.motion.avoidance import bounding_spheres
from aquarium.motion.body_clearance import centreline_distance, segment_distance
from aquarium.motion.contact_sweeps import (
    ALL_CLEAR,
    NEEDS_JOINTS,
    NO_CONTACT,
    PARTED,
    body_sweep,
    clamped,
    contact_sweep,
    first_pushed,
    planned_gaps,
    retested,
)


def capsules(caps: np.ndarray, pads: np.ndarray) -> tuple[np.ndarray, ...]:
    """What the kernels read: bounding spheres, ends and pads, contiguous."""
    centre, radius = bounding_spheres(caps, pads)
    return tuple(np.ascontiguousarray(x) for x in (centre, radius, caps, pads))


def exact_gaps(caps, pads, a, b, shift_a=None):
    """(P, H) the least capsule gap of each pair, by numpy: every capsule pair exactly."""
    ca = caps[a] if shift_a is None else caps[a] + shift_a[:, None, None, :]
    out = np.full((len(a), caps.shape[1]), np.inf)
    for p in range(2):
        for q in range(2):
            d = segment_distance(ca[:, :, p], ca[:, :, p + 1], caps[b, :, q], caps[b, :, q + 1])
            out = np.minimum(out, d - pads[a, :, p] - pads[b, :, q])
    return out


def straight_fish(x: np.ndarray, z: np.ndarray, length: float = 0.2) -> np.ndarray:
    """(n, 1, 3, 3) capsule ends of fish lying along +x at (x, 0.2, z) (n,), one frame."""
    along = np.array([0.0, 0.5, 1.0])[:, None] * np.array([length, 0.0, 0.0])
    base = np.stack([x, np.full_like(x, 0.2), z], axis=1)
    return (base[:, None, :] + along[None])[:, None]


def test_planned_gaps_are_exact_below_the_clearance_and_bounds_above(rng):
    n, horizon, n_pairs = 40, 6, 300
    caps = rng.uniform(0, 0.15, (n, horizon, 1, 3)) + np.cumsum(
        rng.uniform(-0.05, 0.05, (n, horizon, 3, 3)), axis=2)
    pads = rng.uniform(0.005, 0.02, (n, horizon, 2))
    a = rng.integers(0, n, n_pairs)
    b = (a + rng.integers(1, n, n_pairs)) % n
    clear = rng.uniform(0.0, 0.1, n_pairs)
    valid = rng.uniform(size=(n_pairs, horizon)) < 0.8
    gap, direction = planned_gaps(a, b, clear, valid, *capsules(caps, pads))
    exact = exact_gaps(caps, pads, a, b)
    below = valid & (exact < clear[:, None])
    assert below.sum() > 100 and (valid & ~below).sum() > 100
    np.testing.assert_allclose(gap[below], exact[below], rtol=0, atol=1e-12)
    assert np.all(gap[valid & ~below] <= exact[valid & ~below] + 1e-12)
    assert np.all(np.isinf(gap[~valid])) and not np.any(direction[~valid])
    # The direction parts the pair fastest: moving a along it by d widens the least gap by d
    # (to first order; d small beside the capsules' lengths).
    d = 1e-5
    for t in range(horizon):
        rows = np.flatnonzero(below[:, t] & (exact[:, t] > 0))
        moved = exact_gaps(caps, pads, a[rows], b[rows], d * direction[rows, t])[:, t]
        np.testing.assert_allclose(np.linalg.norm(direction[rows, t], axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(moved - exact[rows, t], d, rtol=0, atol=1e-8)


def test_contact_sweep_parts_side_by_side_fish_by_their_deficit():
    # Two parallel fish 3 cm apart (axes), pads 1 cm: a gap of 1 cm, 2 cm short of 3.
    caps = straight_fish(np.zeros(2), np.array([0.0, 0.03]))
    pads = np.full((2, 1, 2), 0.01)
    a, b = np.array([1]), np.array([0])
    clear, share, limit = np.array([0.03]), np.array([0.25]), np.full(2, 1.0)
    shift = np.zeros((2, 3))
    parted, short = contact_sweep(shift, a, b, clear, share, np.array([0]),
                                  *capsules(caps, pads), limit)
    np.testing.assert_array_equal(short, [0])
    # a (fish 1) takes a quarter of the 2 cm along +z, b the rest along -z; then exactly clear.
    np.testing.assert_allclose(parted, [[0, 0, -0.015], [0, 0, 0.005]], atol=1e-15)
    np.testing.assert_allclose(exact_gaps(caps + parted[:, None, None], pads, a, b), 0.03,
                               atol=1e-12)
    # Held to a limit of 1 mm a fish, and nothing to do once clear.
    held, _ = contact_sweep(shift, a, b, clear, share, np.array([0]), *capsules(caps, pads),
                            np.full(2, 0.001))
    np.testing.assert_allclose(np.linalg.norm(held, axis=1), 0.001, atol=1e-15)
    again, none = contact_sweep(parted, a, b, clear - 1e-9, share, np.array([0]),
                                *capsules(caps, pads), limit)
    assert len(none) == 0 and np.array_equal(again, parted)


def joints_of(caps: np.ndarray) -> np.ndarray:
    """(n, 6, 3) centrelines along the fish's capsules (one frame), for body_sweep."""
    ends = caps[:, 0]
    u = np.linspace(0, 1, 6)[:, None]
    return np.ascontiguousarray(ends[:, None, 0] + u * (ends[:, None, 2] - ends[:, None, 0]))


def body_sweep_of(shift, caps, pads, joints, need, touch, share, limit):
    a, b = np.array([1]), np.array([0])
    gap = exact_gaps(caps, pads, a, b)[:, 0]
    return body_sweep(shift, a, b, gap, need - touch, need, touch, share, np.array([0]),
                      *capsules(caps, pads), joints, limit)


def test_body_sweep_asks_for_the_centrelines_only_where_capsules_meet():
    pads = np.full((2, 1, 2), 0.01)
    need, touch, share, limit = np.array([0.02]), np.array([0.018]), np.array([0.5]), np.ones(2)
    none = np.zeros((0, 0, 3))
    far = straight_fish(np.zeros(2), np.array([0.0, 0.2]))
    assert body_sweep_of(np.zeros((2, 3)), far, pads, none, need, touch, share, limit)[0] == (
        NO_CONTACT)
    near = straight_fish(np.zeros(2), np.array([0.0, 0.01]))
    assert body_sweep_of(np.zeros((2, 3)), near, pads, none, need, touch, share, limit)[0] == (
        NEEDS_JOINTS)
    # Capsules meet, bodies clear of each other: their centrelines are need apart already.
    apart = straight_fish(np.zeros(2), np.array([0.0, 0.0205]))
    what, shift, short, overlapping, depth = body_sweep_of(
        np.zeros((2, 3)), apart, pads, joints_of(apart), need, touch, share, limit)
    assert (what, len(short), overlapping, depth) == (ALL_CLEAR, 0, 0, 0.0)


def test_body_sweep_parts_overlapping_bodies_along_their_closest_points(rng):
    # Random bent centrelines close to each other; a takes the whole push (share 1) and the
    # need is 1 cm beyond each pair's distance, so a's shift is 1 cm along the offset between
    # the closest points: moving a back by the distance along it makes the two touch.
    for _ in range(30):
        joints = np.cumsum(rng.uniform(-0.04, 0.04, (2, 6, 3)), axis=1)
        joints[1] += rng.uniform(-0.02, 0.02, 3)
        caps = np.ascontiguousarray(joints[:, None, [0, 3, 5]])
        pads = np.full((2, 1, 2), 0.05)  # capsules wide enough to hold the bends
        dist = centreline_distance(joints[1], joints[0])
        need, touch = np.array([dist + 0.01]), np.array([dist + 0.005])
        what, shift, short, overlapping, depth = body_sweep_of(
            np.zeros((2, 3)), caps, pads, joints, need, touch, np.array([1.0]), np.ones(2))
        assert what == PARTED and list(short) == [0] and overlapping == 1
        assert depth == pytest.approx(0.005, abs=1e-15)
        assert not np.any(shift[0])
        np.testing.assert_allclose(np.linalg.norm(shift[1]), 0.01, atol=1e-15)
        back = joints[1] - shift[1] / 0.01 * dist
        assert centreline_distance(back, joints[0]) == pytest.approx(0.0, abs=1e-9)


def test_sweep_bookkeeping_matches_numpy(rng):
    shift = np.where(rng.random((80, 3)) < 0.5, rng.normal(0, 0.01, (80, 3)), 0.0)
    shift[:10] = 0.0
    known = rng.random(80) < 0.3
    np.testing.assert_array_equal(first_pushed(shift, known),
                                  np.flatnonzero(~known & np.any(shift != 0, axis=1)))
    least, most = -rng.uniform(0, 0.01, (80, 3)), rng.uniform(0, 0.01, (80, 3))
    np.testing.assert_array_equal(clamped(shift, least, most), np.clip(shift, least, most))
    after = shift.copy()
    after[rng.random(80) < 0.2] += 0.001
    a, b = rng.integers(0, 80, 300), rng.integers(0, 80, 300)
    short = np.sort(rng.choice(300, 20, replace=False))
    moved = np.any(after != shift, axis=1)
    expected = moved[a] | moved[b]
    expected[short] = True
    assert 0 < expected.sum() < len(expected)
    np.testing.assert_array_equal(retested(shift, after, a, b, short), np.flatnonzero(expected))
