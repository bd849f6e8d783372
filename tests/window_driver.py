"""Scenarios that drive the real aquarium window with real X input (xdotool), for
``test_app_window.py``.

Each scenario runs in a process of its own, ``python window_driver.py SCENARIO OUT_DIR``, under
the Xvfb the test started: a GLX window context cannot be made current in a process that already
holds the tests' EGL offscreen context (docs/GL-NOTES.md, Contexts). The scenario pumps the
app's frames itself, with a fixed wall time per frame, so the simulation is deterministic; it
sends xdotool events between frames (X queues them until the next ``poll_events``) and writes
what it observed to ``OUT_DIR/result.json`` for the test to judge.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from aquarium.app.aquarium_app import AppOptions, AquariumApp
from aquarium.motion.synthetic_library import read_default_library
from aquarium.pose import POSITION

SIZE = (800, 480)
FRAME_S = 1 / 30


def xdotool(*args: str) -> str:
    return subprocess.run(["xdotool", *args], check=True, capture_output=True,
                          text=True).stdout.strip()


class Driver:
    """An app in this process and its window's X id."""

    def __init__(self, title: str, out: Path, **options):
        library = read_default_library()
        self.app = AquariumApp(AppOptions(library=library, library_path="default", size=SIZE,
                                          screenshot_dir=out, **options), title=title)
        self.pump(3)
        self.window = xdotool("search", "--sync", "--name", f"^{title}$").split()[0]

    def pump(self, frames: int = 3) -> None:
        for _ in range(frames):
            self.app.frame(FRAME_S)

    def click(self, x: float, y: float) -> None:
        xdotool("mousemove", "--window", self.window, str(int(x)), str(int(y)), "click", "1")
        self.pump()

    def key(self, name: str) -> None:
        xdotool("key", "--window", self.window, name)
        self.pump()

    def drag(self, start: tuple[float, float], end: tuple[float, float], steps: int = 6) -> None:
        xdotool("mousemove", "--window", self.window, *map(str, map(int, start)))
        self.pump(2)
        xdotool("mousedown", "1")
        self.pump(1)
        for t in np.linspace(0, 1, steps)[1:]:
            p = np.asarray(start) + t * (np.asarray(end) - np.asarray(start))
            xdotool("mousemove", "--window", self.window, *map(str, map(int, p)))
            self.pump(1)
        xdotool("mouseup", "1")
        self.pump(2)

    def fish_pixel(self) -> tuple[int, tuple[float, float]]:
        """A fish and the window pixel of its G, chosen clear of the panel and of the other
        fish (so the click can only mean that fish)."""
        app = self.app
        camera = app.camera.camera(app.window.framebuffer_size)
        poses = app._drawn_poses
        pixels = camera.project(poses[:, POSITION])
        for fish in np.argsort(pixels[:, 0])[::-1]:
            x, y = pixels[fish]
            others = np.delete(pixels, fish, axis=0)
            clear = len(others) == 0 or np.min(np.linalg.norm(others - pixels[fish], axis=1)) > 60
            if 360 < x < SIZE[0] - 20 and 20 < y < SIZE[1] - 20 and clear:
                return int(fish), (float(x), float(y))
        raise RuntimeError("no fish stands clear of the others and the panel")

    def close(self) -> None:
        self.app.finish()


def select_and_place(out: Path) -> dict:
    """Top camera: click a fish, then water, then the panel; then let the fish swim there."""
    driver = Driver("Aquarium select", out, fish=3, camera="top", seed=4)
    app = driver.app
    app.sim.clock.paused = True
    driver.pump(2)
    fish, (x, y) = driver.fish_pixel()
    driver.click(x, y)
    result = {"fish": fish, "selected": app.ui.selected}
    # Water: a pixel 0.2-0.3 m from the fish's G, right of the panel, inside the swimmable
    # box and 0.1 m from every fish.
    view = app.camera.ortho_view(app.window.framebuffer_size)
    g = app.sim.poses[fish, POSITION]
    lower, upper = app.sim.swimmable(fish)
    for angle in np.linspace(0, 2 * np.pi, 24, endpoint=False):
        for reach in (0.3, 0.25, 0.2):
            aim = g + reach * np.array([np.cos(angle), 0.0, np.sin(angle)])
            col, row = view.project(aim)
            far = np.linalg.norm(app.sim.poses[:, [0, 2]] - aim[[0, 2]], axis=1).min() > 0.1
            if far and 360 < col < SIZE[0] - 10 and np.all((aim > lower) & (aim < upper)):
                break
        else:
            continue
        break
    col, row = int(col), int(row)
    driver.click(col, row)
    ppm, (cx, cz) = view.pixels_per_metre, view.centre
    result["water_pixel"] = [col, row]
    result["expected_point"] = [cx + (col - SIZE[0] / 2) / ppm, float(app.ui.plane_y),
                                cz + (row - SIZE[1] / 2) / ppm]
    result["queued"] = app.sim.scheduler.queued_points(fish).tolist()
    result["message"] = app.ui.message
    # Ctrl+wheel raises the placement plane (two notches); a second point lands on it, and
    # Backspace takes it back.
    plane_before = app.ui.plane_y
    xdotool("mousemove", "--window", driver.window, str(col), str(row - 30))
    xdotool("keydown", "ctrl", "click", "4", "click", "4", "keyup", "ctrl")
    driver.pump()
    result["plane_raised_by"] = app.ui.plane_y - plane_before
    driver.click(col, row - 30)
    second = app.sim.scheduler.queued_points(fish)
    result["second_point_y"] = float(second[-1, 1]) if len(second) == 2 else None
    driver.key("BackSpace")
    result["queued_after_backspace"] = len(app.sim.scheduler.queued_points(fish))
    driver.click(120, 300)  # on the panel
    result["queued_after_panel_click"] = len(app.sim.scheduler.queued_points(fish))
    result["selected_after_panel_click"] = app.ui.selected
    # The selected fish's queue numbers follow the view: each new view lays ImGui out again.
    before = app.panel_cache.redraws
    for notch in range(5):
        app.camera.zoom_by(1.0 if notch % 2 else -1.0, 700, 400, app.window.framebuffer_size)
        driver.pump(1)
    result["zoom_redraws"] = app.panel_cache.redraws - before
    # Swim: the scheduler alone, frame by frame, until the queue is empty.
    for frame in range(3000):
        if not len(app.sim.scheduler.queued_points(fish)):
            result["frames_to_reach"] = frame
            break
        app.sim.step()
    result["final_distance"] = float(np.linalg.norm(app.sim.poses[fish, POSITION]
                                                    - np.asarray(result["expected_point"])))
    driver.key("Escape")
    result["selected_after_escape"] = app.ui.selected
    driver.close()
    return result


def drag_orbits(out: Path) -> dict:
    """Perspective camera: a drag that starts on a fish orbits and selects nothing."""
    driver = Driver("Aquarium drag", out, fish=4, seed=2)
    app = driver.app
    app.sim.clock.paused = True
    driver.pump(2)
    fish, start = driver.fish_pixel()
    yaw, pitch = app.camera.yaw, app.camera.pitch
    driver.drag(start, (start[0] - 90, start[1] + 40))
    result = {"fish": fish, "yaw_change": app.camera.yaw - yaw,
              "pitch_change": app.camera.pitch - pitch, "selected": app.ui.selected}
    driver.key("3")
    result["mode_after_3"] = app.camera.mode
    xdotool("windowsize", driver.window, "640", "400")
    driver.pump(4)
    result["target_after_resize"] = list(app.target.size)
    # Idle: no input reaches the window, so the panel is redrawn only as time passes.
    before, started = app.panel_cache.redraws, time.perf_counter()
    driver.pump(20)
    result["idle_redraws"] = app.panel_cache.redraws - before
    result["idle_seconds"] = time.perf_counter() - started
    # Orbiting with no queue numbers on screen: nothing the panel shows changes either.
    driver.key("1")
    before, started = app.panel_cache.redraws, time.perf_counter()
    for _ in range(20):
        app.camera.orbit(0.01)
        driver.pump(1)
    result["orbit_redraws"] = app.panel_cache.redraws - before
    result["orbit_seconds"] = time.perf_counter() - started
    driver.close()
    return result


def capture(out: Path) -> dict:
    """P writes a screenshot, V twice a video; the pose log is written on exit."""
    log = out / "poses.csv"
    driver = Driver("Aquarium capture", out, fish=5, camera="top", seed=1, record_poses=log)
    app = driver.app
    driver.key("p")
    result = {"screenshot": app.ui.last_screenshot}
    driver.key("v")
    for _ in range(24):  # about 0.8 s of wall time: the recorder paces itself by the clock
        time.sleep(FRAME_S)
        driver.pump(1)
    result["captured"] = app.recorder.frames_captured
    driver.key("v")
    result["video"] = app.ui.last_recording
    result["simulated_frames"] = app.sim.frame + 1  # frame 0 is logged too
    driver.key("space")
    result["paused"] = app.sim.clock.paused
    driver.close()
    result["log"] = str(log)
    return result


SCENARIOS = {f.__name__: f for f in (select_and_place, drag_orbits, capture)}


if __name__ == "__main__":
    name, folder = sys.argv[1], Path(sys.argv[2])
    outcome = SCENARIOS[name](folder)
    (folder / "result.json").write_text(json.dumps(outcome))
