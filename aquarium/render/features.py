"""Which parts of the scene are drawn: the full aquarium or the bare tank.

``--scene full|minimal`` on ``aquarium render`` and ``aquarium app`` picks one of the two
presets; the window's panel toggles single features of the full scene.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from aquarium.errors import AquariumError


@dataclass(frozen=True)
class SceneFeatures:
    """Each flag turns one addition to the bare tank on (True) or off."""

    scenery: bool = True  # rocks, driftwood and the air stone on the floor
    plants: bool = True  # swaying plants along the floor and the back glass
    room: bool = True  # the wall and the stand around the tank instead of a dark void
    caustics: bool = True  # moving light patterns on the floor, scenery and fish
    shafts: bool = True  # light shafts from the surface
    surface: bool = True  # the water surface seen from below
    bubbles: bool = True  # bubbles from the air stone and floating motes
    fish_detail: bool = True  # translucent rayed fins, wet sheen, contact shadows

    @classmethod
    def full(cls) -> SceneFeatures:
        return cls()

    @classmethod
    def minimal(cls) -> SceneFeatures:
        return cls(**{f.name: False for f in fields(cls)})


SCENE_NAMES = ("full", "minimal")


def scene_features(name: str) -> SceneFeatures:
    """The preset called ``name`` (one of :data:`SCENE_NAMES`)."""
    if name == "full":
        return SceneFeatures.full()
    if name == "minimal":
        return SceneFeatures.minimal()
    raise AquariumError(f"unknown scene {name!r}: expected one of {', '.join(SCENE_NAMES)}")
