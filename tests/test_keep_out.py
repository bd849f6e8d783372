"""Clearing fish boxes of keep-out boxes, and the scheduler keeping fish out of the scenery."""

import numpy as np
import pytest

from aquarium.body.skeleton import joint_positions
from aquarium.errors import AquariumError
from aquarium.motion.keep_out import clear_of_boxes
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import read_default_library
from aquarium.render.scenery.layout import keep_out_boxes, scenery_layout
from aquarium.tank import DEFAULT_TANK

LOWER, UPPER = np.array([[-0.4, 0.05, -0.2]]), np.array([[0.4, 0.4, 0.2]])


def test_a_low_rock_raises_the_floor_and_a_plant_moves_the_back():
    rock = np.array([[[-0.1, 0.0, -0.05], [0.1, 0.06, 0.05]]])
    lo, hi = clear_of_boxes(LOWER, UPPER, rock, np.array([0.02]))
    np.testing.assert_allclose(lo, [[-0.4, 0.08, -0.2]])
    np.testing.assert_allclose(hi, UPPER)
    plant = np.array([[[-0.1, 0.0, -0.25], [0.1, 0.3, -0.17]]])
    lo, hi = clear_of_boxes(LOWER, UPPER, plant, np.array([0.02]))
    np.testing.assert_allclose(lo, [[-0.4, 0.05, -0.15]])
    np.testing.assert_allclose(hi, UPPER)


def test_a_box_far_away_changes_nothing():
    far = np.array([[[1.0, 0.0, 0.0], [1.1, 0.1, 0.1]]])
    lo, hi = clear_of_boxes(LOWER, UPPER, far, np.array([0.05]))
    np.testing.assert_array_equal(lo, LOWER)
    np.testing.assert_array_equal(hi, UPPER)


def test_cleared_boxes_keep_the_clearance_from_every_keep_out_box():
    rng = np.random.default_rng(11)
    n = 20
    lower = np.tile(LOWER, (n, 1))
    upper = np.tile(UPPER, (n, 1))
    clearance = rng.uniform(0.0, 0.05, n)
    corner = rng.uniform(-0.4, 0.35, (30, 3)) * [1, 0.5, 0.5] + [0, 0.1, 0]
    boxes = np.stack([corner, corner + rng.uniform(0.01, 0.08, (30, 3))], axis=1)
    lo, hi = clear_of_boxes(lower, upper, boxes, clearance)
    assert np.all(lo >= lower) and np.all(hi <= upper)
    for f in range(n):
        if np.any(lo[f] >= hi[f]):
            continue
        grown_lo, grown_hi = boxes[:, 0] - clearance[f], boxes[:, 1] + clearance[f]
        overlap = np.all((grown_lo < hi[f]) & (grown_hi > lo[f]), axis=1)
        assert not overlap.any()


@pytest.fixture(scope="module")
def library():
    return read_default_library()


def test_no_fish_enters_the_scenery_over_a_long_seeded_run(library):
    layout = scenery_layout(DEFAULT_TANK, seed=0)
    boxes = keep_out_boxes(layout)
    hard = boxes[:len(boxes) - len(layout.plants)]  # rocks, driftwood, air stone
    for n_fish, length, seed in ((10, None, 3), (30, 0.1, 4)):
        scheduler = Scheduler(library, n_fish, seed=seed, body_length=length, keep_out=boxes)
        for _ in range(1500):
            scheduler.advance()
            g = scheduler.poses[:, :3]
            in_box = np.all((g[:, None] > boxes[:, 0]) & (g[:, None] < boxes[:, 1]), axis=2)
            assert not in_box.any()
            # Nor does any point of a body's centreline (snout to tail) enter a rock.
            joints = joint_positions(scheduler.poses, scheduler.body_length).reshape(-1, 3)
            in_rock = np.all((joints[:, None] > hard[:, 0]) & (joints[:, None] < hard[:, 1]),
                             axis=2)
            assert not in_rock.any()
        assert scheduler.fallbacks == 0


def test_a_control_point_in_a_rock_is_refused(library):
    layout = scenery_layout(DEFAULT_TANK, seed=0)
    rock = layout.rocks[0]
    point = rock.centre + [0.0, rock.radii[1] * 0.5, 0.0]  # under the rock's top
    assert point[1] > 0.0
    scheduler = Scheduler(library, 2, seed=1, keep_out=keep_out_boxes(layout))
    with pytest.raises(AquariumError, match="the wall margin and the scenery"):
        scheduler.queue_point(0, point)
    free = Scheduler(library, 2, seed=1)
    free.queue_point(0, free.lower[0] + [0.1, 0.05, 0.1])  # the same tank without scenery


def test_fish_too_large_for_the_space_above_the_scenery_are_one_line_naming_it(library):
    boxes = keep_out_boxes(scenery_layout(DEFAULT_TANK, seed=0))
    Scheduler(library, 1, body_length=0.4)  # the bare tank has room to circle
    with pytest.raises(AquariumError, match="above its scenery.*no scenery"):
        Scheduler(library, 1, body_length=0.4, keep_out=boxes)
