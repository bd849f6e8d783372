"""``--scene full|minimal`` for the window: what it draws and where its fish may swim."""

import numpy as np
import pytest

from aquarium.app.placement import refusal
from aquarium.app.simulation import Simulation
from aquarium.cli import build_parser
from aquarium.commands.app import options_from
from aquarium.errors import AquariumError
from aquarium.motion.synthetic_library import read_default_library
from aquarium.render.features import SceneFeatures
from aquarium.render.scenery.layout import floor_band_height, scene_keep_out
from aquarium.tank import DEFAULT_TANK


@pytest.mark.parametrize(("args", "features"), [
    ([], SceneFeatures.full()), (["--scene", "full"], SceneFeatures.full()),
    (["--scene", "minimal"], SceneFeatures.minimal()),
])
def test_app_scene_option(args, features):
    options = options_from(build_parser().parse_args(["app", *args]))
    assert options.features == features


def test_a_bad_scene_is_one_line_naming_the_option():
    with pytest.raises(AquariumError, match=r"^--scene: expected one of full, minimal"):
        options_from(build_parser().parse_args(["app", "--scene", "lush"]))


def test_the_full_scene_keeps_the_fish_above_the_scenery_and_the_minimal_does_not():
    library = read_default_library()
    assert scene_keep_out(SceneFeatures.minimal(), DEFAULT_TANK, 0) is None
    free = Simulation(library, 3, seed=1)
    kept = Simulation(library, 3, seed=1,
                      keep_out=scene_keep_out(SceneFeatures.full(), DEFAULT_TANK, 0))
    lower_free, _ = free.swimmable(0)
    lower_kept, upper_kept = kept.swimmable(0)
    margin = lower_free[1]  # the wall margin above the floor
    assert lower_kept[1] >= floor_band_height(DEFAULT_TANK) + margin - 1e-12
    assert lower_kept[2] > lower_free[2]  # the plants along the back glass
    # A point above a rock that the bare tank allows is refused, naming the scenery.
    point = np.array([0.2, (lower_free[1] + lower_kept[1]) / 2, 0.0])
    assert refusal(point, lower_free, free.swimmable(0)[1]) is None
    message = refusal(point, lower_kept, upper_kept, scenery=True)
    assert message is not None and "the glass and the scenery" in message
