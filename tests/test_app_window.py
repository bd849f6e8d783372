"""The aquarium window under a private Xvfb, driven by real X input events (xdotool).

The scenarios run in processes of their own (``window_driver.py``: a GLX window cannot share a
process with the session's EGL context); these tests start the X server, run them, and judge
what they report and the files they wrote.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from aquarium.app.panel_cache import REFRESH_S
from aquarium.pose import read_poses, track_by_fish
from aquarium.tank import DEFAULT_TANK
from aquarium.views import OrthoView

TESTS = Path(__file__).resolve().parent
DRIVER = TESTS / "window_driver.py"
SIZE = (800, 480)  # window_driver.SIZE
AQUARIUM = [sys.executable, "-P", "-m", "aquarium.cli"]  # -P: see conftest

pytestmark = pytest.mark.skipif(
    shutil.which("Xvfb") is None or shutil.which("xdotool") is None,
    reason="window tests need Xvfb and xdotool (apt-get install xvfb xdotool)",
)


@pytest.fixture(scope="module")
def display():
    """A private X server for this module's windows; its DISPLAY value."""
    read, write = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        pass_fds=(write,), stderr=subprocess.DEVNULL,
    )
    os.close(write)
    with os.fdopen(read) as pipe:
        number = pipe.readline().strip()
    assert number, "Xvfb did not report a display"
    yield f":{number}"
    server.terminate()
    server.wait(timeout=10)


def run_scenario(name: str, display: str, out: Path) -> dict:
    env = {**os.environ, "DISPLAY": display}
    done = subprocess.run([sys.executable, str(DRIVER), name, str(out)], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads((out / "result.json").read_text())


def test_a_click_selects_the_fish_and_a_click_on_water_places_its_point(display, tmp_path):
    result = run_scenario("select_and_place", display, tmp_path)
    assert result["selected"] == result["fish"]
    # The point is where the top camera's pixel mapping puts the clicked pixel, on the
    # placement plane at the fish's height (float32-free arithmetic: exact to rounding).
    assert len(result["queued"]) == 1
    np.testing.assert_allclose(result["queued"][0], result["expected_point"], atol=1e-9)
    # Ctrl+wheel moved the plane up two 0.01 m notches; the next point lies on the raised
    # plane; Backspace removed it again.
    assert result["plane_raised_by"] == pytest.approx(0.02)
    assert result["second_point_y"] == pytest.approx(result["expected_point"][1] + 0.02)
    assert result["queued_after_backspace"] == 1
    # A click on the panel neither places a point nor changes the selection.
    assert result["queued_after_panel_click"] == 1
    assert result["selected_after_panel_click"] == result["fish"]
    assert result["zoom_redraws"] == 5  # its queue numbers move with every view
    # The fish swims to it: G within the 0.05 m arrival radius, well inside 100 s.
    assert result.get("frames_to_reach") is not None
    assert result["final_distance"] <= 0.05 + 1e-9
    assert result["selected_after_escape"] is None


def test_a_drag_orbits_and_selects_nothing(display, tmp_path):
    result = run_scenario("drag_orbits", display, tmp_path)
    assert result["selected"] is None
    # Dragged 90 px left and 40 px down: the camera swings right and climbs (0.006 rad/px).
    assert result["yaw_change"] == pytest.approx(90 * 0.006, abs=4 * 0.006)
    assert result["pitch_change"] == pytest.approx(40 * 0.006, abs=4 * 0.006)
    assert result["mode_after_3"] == "front"
    assert result["target_after_resize"] == [640, 400]  # drawn at the new framebuffer size
    # Idle, the panel's kept pixels are redrawn once per REFRESH_S at most (the first of
    # them may fall due at once).
    assert result["idle_redraws"] <= result["idle_seconds"] / REFRESH_S + 1
    # Orbiting with no queue numbers drawn changes nothing the panel shows: as idle.
    assert result["orbit_redraws"] <= result["orbit_seconds"] / REFRESH_S + 1


def test_screenshot_video_and_pose_log(display, tmp_path):
    result = run_scenario("capture", display, tmp_path)
    shot = cv2.imread(result["screenshot"])
    assert shot.shape == (SIZE[1], SIZE[0], 3)
    # The top view shows the tank where OrthoView.fit_tank puts it: gravel inside its
    # rectangle, the dark background outside.
    view = OrthoView.fit_tank("top", SIZE, DEFAULT_TANK)
    (c0, r0), (c1, r1) = view.project(np.array([[-0.45, 0, -0.225], [0.45, 0, 0.225]]))
    inside = shot[int(r0) + 4 : int(r1) - 4, int(c0) + 4 : int(c1) - 4]
    outside = np.concatenate([shot[: int(r0) - 2].reshape(-1, 3),
                              shot[int(r1) + 2 :].reshape(-1, 3)])
    assert outside.mean() < 20 and inside.mean() > outside.mean() + 25
    assert inside.std() > 10  # gravel and fish, not a flat fill

    video = cv2.VideoCapture(result["video"])
    frames = 0
    while True:
        ok, frame = video.read()
        if not ok:
            break
        assert frame.shape == (SIZE[1], SIZE[0], 3)
        frames += 1
    video.release()
    # Every frame the recorder took is in the file; over ~0.8 s at 30 fps that is several.
    assert frames == result["captured"] and frames >= 5

    track = read_poses(result["log"])
    poses = track_by_fish(track, result["log"])
    assert poses.shape == (result["simulated_frames"], 5, 9)
    assert set(track.extra) >= {"fish", "segment_id", "label", "target_x", "target_y",
                                "target_z"}
    assert result["paused"] is True


def test_frames_exits_zero_and_no_display_is_one_line(display, tmp_path):
    env = {**os.environ, "DISPLAY": display}
    for command in (["app"], []):
        done = subprocess.run([*AQUARIUM, *command, "--frames", "5",
                               "--fish", "3", "--size", "640x360"], env=env, cwd=tmp_path,
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
    env.pop("DISPLAY")
    env.pop("WAYLAND_DISPLAY", None)
    # Plain `aquarium`, with app's options or none, is `aquarium app`.
    for command in (["app", "--frames", "5"], [], ["--fish", "3"]):
        done = subprocess.run([*AQUARIUM, *command], env=env,
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == 2
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and "no display" in lines[0] and "aquarium render" in lines[0]


# Opens a window and reports its GL, the names of the process's threads and the two variables.
GL_THREAD_PROBE = """
import json, os
from aquarium.app.window import Window
window = Window((320, 180), title="glthread probe", visible=False)
threads = [open(f"/proc/self/task/{task}/comm").read().strip()
           for task in os.listdir("/proc/self/task")]
print(json.dumps({"version": window.ctx.info["GL_VERSION"], "threads": threads,
                  "environment": [os.environ.get(n) for n in ("mesa_glthread", "MESA_DEBUG")]}))
window.close()
"""


def probe_gl_thread(env: dict) -> tuple[dict, str]:
    done = subprocess.run([sys.executable, "-P", "-c", GL_THREAD_PROBE], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout), done.stderr


def test_the_window_runs_mesas_gl_on_a_thread_of_its_own_unless_told_not_to(display):
    env = {**os.environ, "DISPLAY": display}
    for name in ("mesa_glthread", "MESA_DEBUG"):
        env.pop(name, None)
    asked, err = probe_gl_thread(env)
    if "Mesa" not in asked["version"]:
        pytest.skip(f"glthread is Mesa's; this GL is {asked['version']}")
    # Mesa names its GL thread "<process>:gl0"; the environment is left as it was, and Mesa
    # says nothing about the option it was given.
    assert any(name.endswith(":gl0") for name in asked["threads"]), asked["threads"]
    assert asked["environment"] == [None, None]
    assert "mesa_glthread" not in err
    # A user's own setting wins.
    declined, _ = probe_gl_thread({**env, "mesa_glthread": "false"})
    assert not any(name.endswith(":gl0") for name in declined["threads"])


def test_ctrl_c_completes_the_recording_and_the_pose_log(display, tmp_path):
    env = {**os.environ, "DISPLAY": display}
    log = tmp_path / "poses.csv"
    app = subprocess.Popen([*AQUARIUM, "app", "--fish", "4",
                            "--size", "640x360", "--record-poses", str(log)], env=env,
                           cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    try:
        started = app.stdout.readline()  # printed when the frame loop starts
        assert started.startswith("aquarium app: 4 fish"), started
        window = subprocess.run(["xdotool", "search", "--sync", "--name", "^Aquarium$"],
                                env=env, capture_output=True, text=True, timeout=60,
                                check=True).stdout.split()[0]
        subprocess.run(["xdotool", "key", "--window", window, "v"], env=env, check=True)
        time.sleep(2.0)
        app.send_signal(signal.SIGINT)
        out, err = app.communicate(timeout=60)
    finally:
        app.kill()
    assert app.returncode == 0, err
    videos = list(tmp_path.glob("aquarium-*.mp4"))
    assert len(videos) == 1 and f"video: {videos[0]}" in out
    capture = cv2.VideoCapture(str(videos[0]))
    assert capture.read()[0]
    capture.release()
    frames = track_by_fish(read_poses(log), log)
    assert frames.shape[1] == 4 and len(frames) >= 2
    assert not list(tmp_path.glob("*.tmp*"))  # nothing half-written left behind


@pytest.mark.parametrize("args, words", [
    (["--fish", "-2"], "--fish"),
    (["--camera", "side"], "--camera"),
    (["--library", "missing.json"], "missing.json"),
    (["--screenshot-dir", "nowhere"], "nowhere"),
    (["--size", "10x10"], "--size"),
    (["--scene", "lush"], "--scene"),
])
def test_bad_arguments_are_one_line_before_a_window_opens(display, tmp_path, args, words):
    env = {**os.environ, "DISPLAY": display}
    done = subprocess.run([*AQUARIUM, "app", "--frames", "1", *args],
                          env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0]
    assert not list(tmp_path.iterdir())
