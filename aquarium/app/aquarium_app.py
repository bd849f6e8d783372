"""The aquarium window's frame loop: events, simulation, scene, panel, capture, present.

One frame, in order (the loop of imgui-bundle's backend examples):

1. ``poll_events``; the queued events are flushed once.
2. ImGui gets the events and starts its frame; only then are its capture flags current, so the
   events it does not want go to the camera, picking and placement (``controls``).
3. The scene, markers, plane grid and trail are drawn into an offscreen colour target (where the
   scene keeps its cached tank); screenshots and recording read it there, without the panel.
   The commands are flushed, so a software rasteriser draws them on its threads while:
4. the simulation advances by the wall time that passed (a fixed-step clock), for the next
   frame: what is drawn is one frame behind the simulation, and clicks pick what was drawn;
5. the panel is laid out (on the CPU); it returns commands, carried out here (they show from
   the next frame on).
6. The target is copied into the window, ImGui draws on top (the docked panel from its kept
   pixels, redrawn a few times a second or when the user acts: ``panel_cache``), and the
   window is swapped.

Steps 2 and 5 are ImGui's frame; it runs only when something it shows can have changed (input,
a new view or size, or a tenth of a second), otherwise the window shows the kept panel and
ImGui's last labels.

The panel is opaque and covers the window's left edge, so outside captures the scene and the
copy skip the pixels under it (on llvmpipe every pixel costs).

Drawing into a target and copying it costs one full-screen pass (~1.3 ms at 720p on llvmpipe),
where drawing into the window directly would copy the cached tank *and its depth* into the
window's formats every frame (~4.5 ms) (docs/GL-NOTES.md).
"""

from __future__ import annotations

import signal
import time
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np
from imgui_bundle import imgui, implot

from aquarium.app.camera_control import CameraControl
from aquarium.app.controls import Controls
from aquarium.app.imgui_input import ImGuiInput
from aquarium.app.imgui_renderer import ImGuiRenderer
from aquarium.app.panel import (
    PANEL_WIDTH,
    Command,
    FrameStats,
    draw_panel,
    opaque_panel_style,
)
from aquarium.app.panel_cache import PanelCache, split_panel_lists
from aquarium.app.picking import Picker
from aquarium.app.placement import PlacementPlane
from aquarium.app.simulation import Simulation
from aquarium.app.ui_state import UiState
from aquarium.app.window import Window
from aquarium.motion.library import SegmentLibrary
from aquarium.pose import POSITION
from aquarium.render.appearance import FishAppearance, fish_appearance
from aquarium.render.context import RenderTarget
from aquarium.render.features import SceneFeatures
from aquarium.render.present_pass import PresentPass
from aquarium.render.scene import Scene
from aquarium.render.scenery.layout import scene_keep_out
from aquarium.tank import DEFAULT_TANK, Tank

MINIMISED_SLEEP_S = 0.05  # a minimised window polls at 20 Hz instead of spinning
LOOK_POOL = 1024  # fish ids share the looks of id % LOOK_POOL
MARKER_SIZE_M = 0.014
TARGET_COLOUR = (1.0, 0.85, 0.2, 1.0)
QUEUED_COLOUR = (1.0, 0.55, 0.15, 1.0)
OTHER_FISH_COLOUR = (0.6, 0.6, 0.65, 1.0)
TRAIL_COLOUR = (0.95, 0.95, 0.6, 1.0)
GRID_COLOUR = (0.75, 0.9, 1.0, 0.18)


@dataclass(frozen=True)
class AppOptions:
    """What ``aquarium app`` was asked for (checked before the window opens)."""

    library: SegmentLibrary
    library_path: str
    fish: int = 10
    size: tuple[int, int] = (1280, 720)
    camera: str = "perspective"
    seed: int = 0
    fish_length: float | None = None
    screenshot_dir: Path = Path(".")
    record_poses: Path | None = None
    frames: int | None = None
    tank: Tank = DEFAULT_TANK
    orbit_per_frame: float = 0.0  # radians the camera turns each frame (benchmarks)
    profile: bool = False  # wait for the GL at each stage, so the breakdown is true
    # --scene (whose default is full); the bare tank when built directly, as tests and
    # benchmarks do, so that their fish swim the whole tank as before.
    features: SceneFeatures = SceneFeatures.minimal()


class AquariumApp:
    """The window, its scene and simulation; :meth:`run` is the loop."""

    def __init__(self, options: AppOptions, *, title: str = "Aquarium"):
        self.options = options
        self.sim = Simulation(options.library, options.fish, tank=options.tank,
                              fish_length=options.fish_length, seed=options.seed,
                              record=options.record_poses is not None,
                              keep_out=scene_keep_out(options.features, options.tank,
                                                      options.seed))
        self.window = Window(options.size, title)
        self.ctx = self.window.ctx
        self.scene = Scene(self.ctx, options.tank, seed=options.seed, features=options.features)
        self.looks_pool: FishAppearance = fish_appearance(LOOK_POOL, seed=options.seed)
        self.camera = CameraControl(tank=options.tank, mode=options.camera)
        self.ui = UiState(features=options.features)
        self.picker = Picker(self.scene)
        self.present = PresentPass(self.ctx)
        self.target: RenderTarget | None = None
        self.recorder = None  # a VideoRecorder while recording
        self.stats = FrameStats()
        self._interrupted = False
        self._screenshot_pending = False  # P or the button: written after this frame's draw
        self._looks_key: tuple | None = None
        self._drawn_poses = np.zeros((0, 9))
        self._draw_data = None  # ImGui's last, drawn again on frames without a layout
        self._ui_seconds = 0.0  # wall time since ImGui's last frame

        imgui.create_context()
        implot.create_context()
        io = imgui.get_io()
        io.set_ini_filename("")  # no imgui.ini beside the user's files
        opaque_panel_style()
        self.imgui_input = ImGuiInput(io)
        self.imgui_renderer = ImGuiRenderer(self.ctx)
        self.panel_cache = PanelCache(self.ctx, self.imgui_renderer, self.present)
        self.controls = Controls(self)

    # -- the loop --------------------------------------------------------------------------

    def run(self) -> int:
        """Draw until the window closes, ``--frames`` are drawn, or Ctrl+C; then finish the
        recording and the pose log. Returns the exit code."""
        previous = signal.signal(signal.SIGINT, self._on_interrupt)
        try:
            print(f"aquarium app: {self.sim.n_fish} fish from {self.options.library_path}; "
                  "P screenshot, V video, Ctrl+C or close the window to quit", flush=True)
            last = time.perf_counter()
            drawn = 0
            while not (self.window.should_close or self._interrupted):
                now = time.perf_counter()
                self.frame(now - last)
                last = now
                drawn += 1
                if self.options.frames is not None and drawn >= self.options.frames:
                    break
        finally:
            signal.signal(signal.SIGINT, previous)
            self.finish()
        return 0

    def _on_interrupt(self, _signum, _frame) -> None:
        self._interrupted = True

    def frame(self, wall_seconds: float) -> None:
        """One frame of the loop (see the module docstring)."""
        t0 = time.perf_counter()
        self.window.poll()
        events = self.window.events.flush()
        size = self.window.framebuffer_size
        if 0 in size:  # minimised: nothing to draw into, but the fish swim on
            self.sim.update(wall_seconds)
            time.sleep(MINIMISED_SLEEP_S)
            return
        inset = self._panel_inset(size)
        self.camera.inset_left = inset
        if self.options.orbit_per_frame:
            self.camera.orbit(self.options.orbit_per_frame)
        capturing = self._screenshot_pending or self.recorder is not None
        # ImGui's frame (layout and the panel's pixels) only when something it shows can have
        # changed (``panel_cache``); otherwise the window shows the kept panel and last
        # frame's labels, and the events are none, so there is nothing to capture.
        self._ui_seconds += wall_seconds
        now, ui_key = time.perf_counter(), self._ui_key(size, inset)
        lay_out = (self._draw_data is None or inset == 0 or self.ui.panel_in_screenshot
                   or self.panel_cache.due(now, bool(events) or self.imgui_input.pending,
                                           ui_key))
        wants_mouse = wants_keyboard = False
        if lay_out:
            self.imgui_input.set_display(self.window.window_size, size, self._ui_seconds)
            self._ui_seconds = 0.0
            self.imgui_input.feed(events)
            imgui.new_frame()
            io = imgui.get_io()
            wants_mouse, wants_keyboard = io.want_capture_mouse, io.want_capture_keyboard
        self.controls.handle(events, wants_mouse, wants_keyboard)
        t1 = time.perf_counter()
        # A capture reads the whole 3D view; otherwise what the opaque panel covers is left
        # undrawn (the panel's rectangle is last frame's: it only moves when it is collapsed
        # or the window is resized, and either shows at most one frame late).
        visible = (None if capturing or self.ui.panel_in_screenshot
                   else beside_panel(inset, size))
        self._draw_scene(size, visible)
        # The rasteriser draws the scene on its threads while the simulation steps on.
        self.window.flush()
        self._finish_gl()
        t2 = time.perf_counter()
        self.sim.update(wall_seconds)
        t3 = time.perf_counter()
        if lay_out:
            commands = draw_panel(self.ui, self.sim, self.stats, self.camera.mode,
                                  self.options.library_path, io.display_size[1])
            for command in commands:
                self.execute(command)
            self._draw_labels(size)
            imgui.render()
            # Valid until the next new_frame: frames without one draw it again.
            self._draw_data = imgui.get_draw_data()
            if self.ui.panel_in_screenshot:
                self.imgui_renderer.render(self._draw_data, self.target.framebuffer)
        self._capture()
        self._finish_gl()
        t4 = time.perf_counter()
        self.present.draw(self.target.colour, self.ctx.screen, visible)
        self._finish_gl()
        t5 = time.perf_counter()
        if not self.ui.panel_in_screenshot:
            self._draw_ui(self._draw_data, size, inset, (now, ui_key) if lay_out else None)
            self._finish_gl()
        t6 = time.perf_counter()
        self.window.swap()
        self._finish_gl()
        t7 = time.perf_counter()
        self._update_stats(wall_seconds, t1 - t0 + t4 - t3 + t6 - t5, t3 - t2, t2 - t1,
                           t5 - t4 + t7 - t6)

    def _draw_ui(self, draw_data, size: tuple[int, int], inset: int,
                 redraw: tuple[float, tuple] | None) -> None:
        """ImGui over the copied scene in the window: a panel docked over the left ``inset``
        pixels from its kept pixels (drawn anew when ``redraw`` gives the time and key of a
        fresh layout, :mod:`aquarium.app.panel_cache`), everything else live."""
        if inset == 0:  # collapsed to its title bar: little to keep
            self.imgui_renderer.render(draw_data, self.ctx.screen)
            self.panel_cache.forget()
            return
        panel, rest = split_panel_lists(draw_data)
        if redraw is not None:
            self.panel_cache.redraw(draw_data, panel, size, *redraw)
        self.panel_cache.draw(self.ctx.screen, (0, 0, inset, size[1]))
        self.imgui_renderer.render(draw_data, self.ctx.screen, rest)

    def _ui_key(self, size: tuple[int, int], inset: int) -> tuple:
        """What ImGui's drawing depends on beyond its own state: the sizes, the panel's
        place, the camera's mode, the view while queue numbers are drawn (they follow the
        markers, :meth:`_draw_labels`), the selected fish's queue and whether it records.
        A camera orbiting with no numbers drawn leaves the panel kept."""
        selected = self.ui.selected
        queued = (len(self.sim.scheduler.queued_points(selected))
                  if selected is not None and selected < self.sim.n_fish else 0)
        view = (self.camera.view_key() if queued and self.ui.show_markers
                else self.camera.mode)
        return (size, self.window.window_size, inset, view, selected, queued,
                self.recorder is None)

    def _panel_inset(self, size: tuple[int, int]) -> int:
        """How many framebuffer pixels at the left the panel covers from top to bottom (0
        when it is collapsed to its title bar). Before the first layout: its full width."""
        window = self.window.window_size
        if not window[0]:
            return 0
        if self.ui.panel_rect is None:
            right = PANEL_WIDTH
        else:
            x0, y0, right, y1 = self.ui.panel_rect
            if x0 > 0 or y0 > 0 or y1 < window[1]:
                return 0
        return min(int(right * size[0] / window[0]), size[0])  # pixels fully under it

    def _finish_gl(self) -> None:
        if self.options.profile:
            self.ctx.finish()

    def _update_stats(self, wall: float, ui: float, sim: float, draw: float,
                      present: float) -> None:
        s = self.stats
        upload = self.scene.fish.prepare_seconds
        s.frame_ms, s.simulate_ms, s.ui_ms, s.present_ms = (
            1000 * wall, 1000 * sim, 1000 * ui, 1000 * present)
        s.upload_ms, s.draw_ms = 1000 * upload, 1000 * (draw - upload)
        s.recording = self.recorder is not None
        s.smooth()

    # -- drawing ---------------------------------------------------------------------------

    def _draw_scene(self, size: tuple[int, int],
                    visible: tuple[int, int, int, int] | None) -> None:
        if self.target is None or self.target.size != size:
            if self.target is not None:
                self.target.release()
            self.target = RenderTarget(self.ctx, size)
        self._update_looks()
        camera = self.camera.camera(size)
        poses = self.sim.draw_poses()
        self._drawn_poses = poses
        self.scene.render(self.target, camera, poses if len(poses) else None,
                          self.sim.lengths if len(poses) else None, visible=visible,
                          time_s=self._draw_time())
        self._draw_markers()

    def _draw_time(self) -> float:
        """The simulated time (s) of the drawn poses, which the water moves by: it pauses and
        runs slow or fast with the simulation."""
        clock = self.sim.clock
        fraction = 1.0 if clock.paused else clock.fraction
        return (self.sim.frame - 1 + fraction) / clock.fps

    def _update_looks(self) -> None:
        self.scene.selected = self.ui.selected  # its halo
        key = self.sim.roster
        if key == self._looks_key or not self.sim.n_fish:
            return
        self.scene.fish.set_appearance(self.looks_pool.take(self.sim.fish_ids % LOOK_POOL))
        self._looks_key = key

    def _draw_markers(self) -> None:
        markers = self.scene.markers
        selected = self.ui.selected
        sched = self.sim.scheduler
        if self.ui.show_markers:
            centres, colours = [], []
            # Only fish with a target have a queue: no Python loop over a thousand free fish.
            for fish in np.flatnonzero(~np.isnan(sched.targets[:, 0])):
                queue = sched.queued_points(fish)
                centres.append(queue)
                if fish == selected:
                    colours.append(np.array([TARGET_COLOUR] + [QUEUED_COLOUR] * (len(queue) - 1)))
                else:
                    colours.append(np.tile(OTHER_FISH_COLOUR, (len(queue), 1)))
            if centres:
                markers.draw_cubes(np.concatenate(centres), np.concatenate(colours),
                                   size=MARKER_SIZE_M)
        if selected is None:
            return
        if self.ui.show_trails:
            markers.draw_polyline(self.sim.trail(selected), TRAIL_COLOUR)
        plane = PlacementPlane.for_view(self.camera.mode, self.ui.plane_y, self.ui.plane_z)
        markers.draw_lines(plane.grid(self.options.tank), GRID_COLOUR)

    def _draw_labels(self, size: tuple[int, int]) -> None:
        """The recording indicator, and queue numbers beside the selected fish's control
        points (ImGui's foreground list, in window pixels)."""
        draw_list = imgui.get_foreground_draw_list()
        if self.recorder is not None:
            width = self.window.window_size[0]
            red = imgui.color_convert_float4_to_u32((0.95, 0.15, 0.1, 1.0))
            draw_list.add_circle_filled((width - 70, 22), 8, red)
            draw_list.add_text((width - 56, 14), red, "REC")
        if self.ui.selected is None or not self.ui.show_markers:
            return
        queue = self.sim.scheduler.queued_points(self.ui.selected)
        if not len(queue):
            return
        camera = self.camera.camera(size)
        scale = np.asarray(self.window.window_size) / np.asarray(size)
        pixels = camera.project(queue) * scale
        colour = imgui.color_convert_float4_to_u32((1.0, 1.0, 1.0, 1.0))
        for number, (x, y) in enumerate(pixels, start=1):
            draw_list.add_text((float(x) + 8, float(y) - 8), colour, str(number))

    # -- commands --------------------------------------------------------------------------

    def execute(self, command: Command) -> None:
        """Carry out a panel or key command."""
        name = command.name
        if name == "screenshot":
            self._screenshot_pending = True
        elif name == "record":
            self._toggle_recording()
        elif name == "fish_count":
            self.sim.set_fish_count(int(command.value))
            self._forget_missing_selection()
        elif name == "camera":
            self.camera.set_mode(str(command.value))
        elif name == "reset_camera":
            self.camera.reset(self.window.framebuffer_size)
        elif name == "clear_queue":
            self.sim.scheduler.clear_points(int(command.value))
        elif name == "scene_options":
            self.scene.set_options(fog=self.ui.fog, glass=self.ui.glass)
        elif name == "scene_features":
            self.scene.set_features(self.ui.features)
        else:
            raise ValueError(f"unknown command {name!r}")

    def _capture(self) -> None:
        """Screenshot and recording read the target (the 3D view; with the panel when the
        panel is already drawn into it)."""
        if self._screenshot_pending:
            self._screenshot_pending = False
            from aquarium.app.recorder import write_screenshot

            path = write_screenshot(self.target.framebuffer, self.options.screenshot_dir)
            self.ui.last_screenshot = str(path)
            print(f"screenshot: {path}", flush=True)
        if self.recorder is not None:
            if self.recorder.size != self.target.size:
                self._stop_recording()  # a video keeps one size: the window was resized
                self.ui.message += " (stopped: the window changed size)"
            elif self.recorder.frame_due(time.perf_counter() - self._recording_started):
                # Paced by the wall clock: the video plays at the speed the window showed.
                self.recorder.capture(self.target.framebuffer)

    def _toggle_recording(self) -> None:
        if self.recorder is None:
            from aquarium.app.recorder import VideoRecorder, screenshot_name

            stem = screenshot_name(datetime.now()).removesuffix(".png")
            path = self.options.screenshot_dir / f"{stem}.mp4"
            self.recorder = VideoRecorder(self.ctx, self.window.framebuffer_size, path,
                                          fps=self.sim.clock.fps)
            self._recording_started = time.perf_counter()
            self.ui.message = f"recording to {path}"
        else:
            self._stop_recording()

    def _stop_recording(self) -> None:
        path = self.recorder.stop()
        self.recorder = None
        self.ui.last_recording = str(path)
        self.ui.message = f"video written: {path}"
        print(f"video: {path}", flush=True)

    def _forget_missing_selection(self) -> None:
        if self.ui.selected is not None and self.ui.selected >= self.sim.n_fish:
            self.ui.selected = None

    # -- selection and placement (called by Controls) --------------------------------------

    def select(self, fish: int | None) -> None:
        self.ui.selected = fish
        if fish is not None:
            g = self.sim.poses[fish, POSITION]
            self.ui.plane_y, self.ui.plane_z = float(g[1]), float(g[2])
            self.ui.message = ""

    def fish_at(self, pixel: tuple[float, float]) -> int | None:
        """The fish drawn at framebuffer pixel (col, row) in the last frame."""
        size = self.window.framebuffer_size
        if len(self._drawn_poses) != self.sim.n_fish:
            return None
        return self.picker.pick(self.camera.camera(size), self._drawn_poses, self.sim.lengths,
                                pixel)

    # -- the end ---------------------------------------------------------------------------

    def finish(self) -> None:
        """Complete the recording and write the pose log; then close the window."""
        try:
            if self.recorder is not None:
                self._stop_recording()
            if self.options.record_poses is not None:
                rows = self.sim.write_log(self.options.record_poses)
                print(f"poses: {self.options.record_poses} ({rows} rows)", flush=True)
        finally:
            self.picker.release()
            self.panel_cache.release()
            self.imgui_renderer.release()
            if self.target is not None:
                self.target.release()
            self.present.release()
            self.scene.release()
            implot.destroy_context()
            imgui.destroy_context()
            self.window.close()


def beside_panel(inset: int, size: tuple[int, int]) -> tuple[int, int, int, int] | None:
    """The pixels of a framebuffer of ``size`` right of a panel covering its left ``inset``
    pixels (GL x, y, width, height); None: the whole view is seen."""
    if inset == 0 or inset >= size[0]:
        return None
    return (inset, 0, size[0] - inset, size[1])
