"""What the window's user has chosen, apart from the camera: selection, placement plane,
toggles, and the last messages. Plain data, so the panel and the input handling share it and
tests read it."""

from __future__ import annotations

from dataclasses import dataclass, field

from aquarium.render.features import SceneFeatures


@dataclass
class UiState:
    """The user's choices.

    ``selected`` is the scheduler index of the selected fish (None: none). The placement plane
    is horizontal at height ``plane_y`` (m) in the perspective and top views, vertical at depth
    ``plane_z`` (m) in the front view; both start at the selected fish's G.
    """

    selected: int | None = None
    plane_y: float = 0.0
    plane_z: float = 0.0
    show_trails: bool = True
    show_markers: bool = True
    fog: bool = True
    glass: bool = True
    # What the scene draws (--scene, then the panel's toggles; the fish keep out of the
    # scenery the window started with even when it is hidden).
    features: SceneFeatures = field(default_factory=SceneFeatures.minimal)
    panel_in_screenshot: bool = False
    panel_rect: tuple[float, float, float, float] | None = None  # x0, y0, x1, y1, window px
    message: str = ""  # the last refusal or notice, shown in the panel
    last_screenshot: str = ""
    last_recording: str = ""
