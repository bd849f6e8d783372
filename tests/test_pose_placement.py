"""The compiled placement of poses and body points against the placement written out with
rotation matrices and the skeleton's own joints."""

from __future__ import annotations

import numpy as np

from aquarium.body.skeleton import joint_positions
from aquarium.motion.pose_placement import place_poses
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import read_default_library
from aquarium.pose import rotation_y, wrap_angle


def test_poses_are_placed_as_origin_plus_scaled_rotated_mirrored_local_pose(rng):
    library = rng.uniform(-1.0, 1.0, (40, 9))
    library[:, 3] = rng.uniform(-np.pi, np.pi, 40)
    k = 200
    row = rng.integers(0, 40, k)
    # Headings of any number of turns: the shown ry must still come out in [-pi, pi).
    heading = rng.uniform(-9.0, 9.0, k)
    scale = rng.uniform(0.2, 3.0, k)
    flip = rng.choice([-1.0, 1.0], k)
    origin = rng.uniform(-0.5, 0.5, (k, 3))
    out = np.full((k, 9), np.nan)
    place_poses(library, row, np.cos(heading), np.sin(heading), scale, scale * flip, flip,
                heading, origin, out)

    local = library[row]
    mirrored = local[:, :3] * np.stack([np.ones(k), flip, np.ones(k)], axis=1)
    g = origin + scale[:, None] * np.einsum("kij,kj->ki", rotation_y(heading), mirrored)
    # Values of order 1 through a handful of float64 operations: rounding is ~1e-15.
    np.testing.assert_allclose(out[:, :3], g, rtol=0, atol=1e-12)
    ry = out[:, 3]
    assert np.all((ry >= -np.pi) & (ry < np.pi))
    np.testing.assert_allclose(wrap_angle(ry - (heading + local[:, 3])), 0.0, atol=1e-12)
    np.testing.assert_array_equal(out[:, 4], flip * local[:, 4])
    np.testing.assert_array_equal(out[:, 5:], local[:, 5:])


def test_centrelines_are_the_skeletons_joints_of_the_shown_poses():
    # The segments' local joints placed like the poses, against the skeleton's own joints of
    # the poses shown (pushes included): 30 fish of the packaged library, which climb and
    # dive (mirrored moves change y), in contact often enough to be pushed.
    s = Scheduler(read_default_library(), 30, seed=4, body_length=0.2)
    for _ in range(60):
        s.advance()
    assert np.any(s.flip < 0)
    fish = np.arange(30)
    np.testing.assert_allclose(s._centrelines(fish),
                               joint_positions(s.poses, s.body_length), rtol=0, atol=1e-12)
