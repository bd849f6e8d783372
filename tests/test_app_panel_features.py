"""The panel's scene toggles, driven headless through ImGui with synthetic mouse input."""

import pytest

# isort: off
from imgui_bundle import imgui
# isort: on

from aquarium.app import panel
from aquarium.app.ui_state import UiState
from aquarium.render.features import SceneFeatures

SIZE = (400, 600)


def view_frame(renderer, state: UiState) -> list:
    """One frame of the panel's View section; returns its commands."""
    commands: list = []
    imgui.get_io().display_size = SIZE
    imgui.new_frame()
    imgui.set_next_window_pos((0, 0))
    imgui.set_next_window_size(SIZE)
    imgui.begin("Panel", None, imgui.WindowFlags_.no_decoration)
    panel._view(state, "perspective", commands)
    imgui.end()
    imgui.render()
    renderer.update_textures(imgui.get_draw_data().textures)
    return commands


@pytest.mark.parametrize(("label", "flag"), [(label, flag)
                                             for flag, label in panel.FEATURE_TOGGLES])
def test_a_click_on_a_scene_toggle_flips_its_feature(ui, monkeypatch, label, flag):
    rects: dict = {}
    checkbox = imgui.checkbox

    def recording(name, value):
        out = checkbox(name, value)
        rects[name] = (imgui.get_item_rect_min(), imgui.get_item_rect_max())
        return out

    monkeypatch.setattr(imgui, "checkbox", recording)
    state = UiState(features=SceneFeatures.full())
    io = imgui.get_io()
    assert view_frame(ui, state) == []
    lo, hi = rects[label]
    centre = ((lo.x + hi.x) / 2, (lo.y + hi.y) / 2)
    io.add_mouse_pos_event(*centre)
    view_frame(ui, state)
    io.add_mouse_button_event(0, True)
    view_frame(ui, state)
    io.add_mouse_button_event(0, False)
    commands = view_frame(ui, state)
    assert [c.name for c in commands] == ["scene_features"]
    # That feature alone flips; the others, toggled here or not, are left as they were.
    expected = {f: True for f in SceneFeatures.__dataclass_fields__} | {flag: False}
    assert {f: getattr(state.features, f) for f in expected} == expected
