"""The ImGui panel: a function of the UI state and the simulation that returns commands.

The panel never touches GL or the window: what it can change directly is plain state (the
clock's time scale and pause, the toggles in :class:`~aquarium.app.ui_state.UiState`); anything
that needs the window (a screenshot, recording, a new fish count, the camera) comes back as a
command for the frame loop to carry out. It is docked at the left edge, so it never covers the
tank's centre, and it can be collapsed to its title bar. Its background is opaque
(:func:`opaque_panel_style`), so the frame loop need not draw the 3D view under it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from imgui_bundle import imgui, implot

from aquarium.app.camera_control import VIEWS
from aquarium.app.simulation import MAX_FISH, Simulation
from aquarium.app.ui_state import UiState
from aquarium.pose import A0, A3, GX, RY, RZ

PANEL_WIDTH = 330  # window pixels
PANEL_TITLE = "Aquarium"  # the ImGui window's name: its draw lists are owned by it
# The stage times are the app thread's wall times, taken without waiting for the GL, which
# draws on threads of its own (the rasteriser's, and Mesa's glthread): its work shows where
# the frame first waits for it, in presenting.
STAGES_TOOLTIP = ("Time of each stage on the app's thread.\n"
                  "The GL draws on threads of its own: the frame\n"
                  "waits for it when presenting. benchmarks/app.py\n"
                  "waits after each stage for the true split.")
# Combined once: an enum flag's "|" costs microseconds of Python every frame.
_PANEL_FLAGS = imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
PLOT_HEIGHT = 110
FISH_SLIDER_MAX = 1000  # the slider's range; more can be typed (ctrl+click)
# The scene's features the panel toggles: (SceneFeatures field, checkbox label).
FEATURE_TOGGLES = (("plants", "plants"), ("scenery", "rocks"), ("room", "room"),
                   ("caustics", "caustics"), ("shafts", "shafts"), ("bubbles", "bubbles"))


@dataclass(frozen=True)
class Command:
    """Something the frame loop must do: ``name`` is one of ``screenshot``, ``record``,
    ``fish_count`` (``value`` the new count), ``camera`` (``value`` a view name), ``reset_camera``,
    ``clear_queue`` (``value`` a fish index), ``scene_options``."""

    name: str
    value: object = None


@dataclass
class FrameStats:
    """Timings of the last frame (ms): its wall time and its stages; ``shown`` is a smoothed
    copy for the panel, whose numbers would flicker too fast to read otherwise."""

    frame_ms: float = 0.0
    simulate_ms: float = 0.0
    upload_ms: float = 0.0
    draw_ms: float = 0.0
    ui_ms: float = 0.0
    present_ms: float = 0.0
    recording: bool = False
    shown: dict = field(default_factory=dict)

    STAGES = ("frame_ms", "simulate_ms", "upload_ms", "draw_ms", "ui_ms", "present_ms")

    def smooth(self, weight: float = 0.1) -> None:
        """Fold this frame's values into ``shown`` (exponential smoothing)."""
        for name in self.STAGES:
            value = getattr(self, name)
            self.shown[name] = self.shown.get(name, value) + weight * (value - self.shown.get(
                name, value))


def opaque_panel_style() -> None:
    """Make the current ImGui style's window background opaque (the dark style's is 94 %)."""
    style = imgui.get_style()
    colour = style.color_(imgui.Col_.window_bg)
    style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(colour.x, colour.y, colour.z, 1.0))


def draw_panel(ui: UiState, sim: Simulation, stats: FrameStats, camera_mode: str,
               library_path: str, display_height: float) -> list[Command]:
    """Lay out the panel for this frame; returns the commands it was asked for."""
    commands: list[Command] = []
    imgui.set_next_window_pos((0, 0), imgui.Cond_.always)
    imgui.set_next_window_size((PANEL_WIDTH, display_height), imgui.Cond_.always)
    # No border: its anti-aliased edge would spill a pixel past the panel onto the scene,
    # outside the pixels the panel cache keeps.
    imgui.push_style_var(imgui.StyleVar_.window_border_size, 0.0)
    expanded, _ = imgui.begin(PANEL_TITLE, None, _PANEL_FLAGS)
    imgui.pop_style_var()
    (x, y), (width, height) = imgui.get_window_pos(), imgui.get_window_size()
    ui.panel_rect = (x, y, x + width, y + height)
    if expanded:
        _header(stats)
        _simulation(ui, sim, commands)
        _view(ui, camera_mode, commands)
        _capture(ui, stats, commands)
        if ui.selected is not None and ui.selected < sim.n_fish:
            _selected_fish(ui, sim, commands)
        else:
            imgui.text_disabled("Click a fish to select it.")
        if ui.message:
            imgui.separator()
            imgui.text_wrapped(ui.message)
        _library(sim, library_path)
    imgui.end()
    return commands


def _header(stats: FrameStats) -> None:
    ms = {name: stats.shown.get(name, 0.0) for name in FrameStats.STAGES}
    fps = 1000 / ms["frame_ms"] if ms["frame_ms"] > 0 else 0.0
    imgui.text(f"{fps:5.1f} fps   {ms['frame_ms']:5.2f} ms a frame")
    imgui.text_disabled(f"sim {ms['simulate_ms']:.1f}  upload {ms['upload_ms']:.1f}  draw "
                        f"{ms['draw_ms']:.1f} ms")
    imgui.set_item_tooltip(STAGES_TOOLTIP)
    imgui.text_disabled(f"ui {ms['ui_ms']:.1f}  present + wait {ms['present_ms']:.1f} ms")
    imgui.set_item_tooltip(STAGES_TOOLTIP)
    if stats.recording:
        imgui.text_colored((1.0, 0.25, 0.2, 1.0), "REC")


def _simulation(ui: UiState, sim: Simulation, commands: list[Command]) -> None:
    if not imgui.collapsing_header("Fish and time", imgui.TreeNodeFlags_.default_open):
        return
    changed, count = imgui.slider_int("fish", sim.n_fish, 0, FISH_SLIDER_MAX)
    if changed:
        commands.append(Command("fish_count", int(np.clip(count, 0, MAX_FISH))))
    clock = sim.clock
    _, clock.time_scale = imgui.slider_float("time scale", clock.time_scale, 0.05, 4.0, "%.2fx",
                                             imgui.SliderFlags_.logarithmic)
    if imgui.button("Resume (Space)" if clock.paused else "Pause (Space)"):
        clock.paused = not clock.paused
    imgui.same_line()
    if imgui.button("Step (.)"):
        clock.request_step()
    imgui.text_disabled(f"frame {sim.frame}, {sim.frame / clock.fps:.1f} s simulated")


def _view(ui: UiState, camera_mode: str, commands: list[Command]) -> None:
    if not imgui.collapsing_header("View", imgui.TreeNodeFlags_.default_open):
        return
    for key, name in enumerate(VIEWS, start=1):
        if imgui.radio_button(f"{name} ({key})", camera_mode == name):
            commands.append(Command("camera", name))
        if key < len(VIEWS):
            imgui.same_line()
    if imgui.button("Reset camera (R)"):
        commands.append(Command("reset_camera"))
    _, ui.show_trails = imgui.checkbox("trail", ui.show_trails)
    imgui.same_line()
    _, ui.show_markers = imgui.checkbox("markers", ui.show_markers)
    fog_changed, ui.fog = imgui.checkbox("fog", ui.fog)
    imgui.same_line()
    glass_changed, ui.glass = imgui.checkbox("glass", ui.glass)
    if fog_changed or glass_changed:
        commands.append(Command("scene_options"))
    features_changed = False
    for number, (flag, label) in enumerate(FEATURE_TOGGLES):
        if number % 3:  # three to a row: the panel is narrow
            imgui.same_line()
        changed, on = imgui.checkbox(label, getattr(ui.features, flag))
        if changed:
            ui.features = replace(ui.features, **{flag: on})
            features_changed = True
    if features_changed:
        commands.append(Command("scene_features"))


def _capture(ui: UiState, stats: FrameStats, commands: list[Command]) -> None:
    if not imgui.collapsing_header("Capture", imgui.TreeNodeFlags_.default_open):
        return
    if imgui.button("Screenshot (P)"):
        commands.append(Command("screenshot"))
    imgui.same_line()
    if imgui.button("Stop recording (V)" if stats.recording else "Record (V)"):
        commands.append(Command("record"))
    _, ui.panel_in_screenshot = imgui.checkbox("include the panel", ui.panel_in_screenshot)
    for label, path in (("screenshot", ui.last_screenshot), ("video", ui.last_recording)):
        if path:
            imgui.text_wrapped(f"{label}: {path}")


def _selected_fish(ui: UiState, sim: Simulation, commands: list[Command]) -> None:
    fish = ui.selected
    sched = sim.scheduler
    if not imgui.collapsing_header(f"Fish {int(sim.fish_ids[fish])}",
                                   imgui.TreeNodeFlags_.default_open):
        return
    imgui.text(f"segment {int(sched.segment_ids[fish])}: {sched.labels[fish]}")
    lower, upper = sim.swimmable(fish)
    _, ui.plane_y = imgui.slider_float("plane height", ui.plane_y, float(lower[1]),
                                       float(upper[1]), "%.3f m")
    _, ui.plane_z = imgui.slider_float("plane depth", ui.plane_z, float(lower[2]),
                                       float(upper[2]), "%.3f m")
    queue = sched.queued_points(fish)
    imgui.text(f"{len(queue)} control point{'s' if len(queue) != 1 else ''} queued")
    for i, point in enumerate(queue):
        imgui.text_disabled(f"  {i + 1}: {point[0]:+.3f} {point[1]:+.3f} {point[2]:+.3f} m")
    if len(queue) and imgui.button("Clear queue"):
        commands.append(Command("clear_queue", fish))
    _plots(sim, fish)


def _plots(sim: Simulation, fish: int) -> None:
    past = sim.history.fish(fish)
    if len(past) < 2:
        return
    t = (np.arange(len(past)) - (len(past) - 1)) / sim.clock.fps  # seconds before now
    groups = (
        ("position (m)", [(name, past[:, GX + i]) for i, name in enumerate(("gx", "gy", "gz"))]),
        ("heading, pitch (deg)", [("ry", np.degrees(past[:, RY])),
                                  ("rz", np.degrees(past[:, RZ]))]),
        ("bends (deg)", [(f"a{i}", np.degrees(past[:, A0 + i])) for i in range(A3 - A0 + 1)]),
    )
    axis_flags = implot.AxisFlags_.auto_fit
    for title, lines in groups:
        if implot.begin_plot(title, (-1, PLOT_HEIGHT), implot.Flags_.no_mouse_text):
            implot.setup_axes("s", "", axis_flags, axis_flags)
            implot.setup_axis_limits(implot.ImAxis_.x1, float(t[0]), 0.0, implot.Cond_.always)
            for name, values in lines:
                implot.plot_line(name, t, np.ascontiguousarray(values))
            implot.end_plot()


def _library(sim: Simulation, library_path: str) -> None:
    if not imgui.collapsing_header("Library"):
        return
    library = sim.library
    imgui.text_wrapped(library_path)
    labels, counts = np.unique([s.label for s in library.segments], return_counts=True)
    imgui.text(f"{len(library.segments)} segments at {library.fps:g} fps")
    for label, count in zip(labels, counts, strict=True):
        imgui.text_disabled(f"  {label}: {count}")
