"""Frames per second of the real aquarium window at 1280x720, panel shown, scheduler live;
prints one JSON line.

Runs ``AquariumApp`` frame by frame under the display in ``DISPLAY`` (or an Xvfb it starts),
with a still camera and with the camera orbiting every frame, for 10, 100 and 1000 small fish
from the packaged library. The frame-time breakdown (scheduler, upload, draw, UI, present) is
measured in a second pass that waits for the GL after each stage (``profile``), so its stages
are true, and that simulates exactly one step a frame (the library's frame: what a frame that
steps costs); the rates come from the pass without waiting. Under Xvfb the swap interval does not
cap the rate (docs/GL-NOTES.md), so these are uncapped frame times. The window runs Mesa's GL
on a thread of its own, as ``aquarium app`` does (``mesa_glthread=false`` in the environment
measures without it). ``--scene`` picks the full aquarium (the default, what ``aquarium app``
opens) or the bare tank. ``fps_100_paused`` is 100 fish with a still camera and the simulation
paused: what the window's drawing alone allows.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import subprocess
import time

import numpy as np

SIZE = (1280, 720)
CASES = {"10": (10, None), "100": (100, None), "1000": (1000, 0.05)}
ORBIT_RAD_PER_FRAME = 0.003


@contextlib.contextmanager
def display():
    """A display for the window: the one in DISPLAY, else a private Xvfb."""
    if os.environ.get("DISPLAY"):
        yield
        return
    if shutil.which("Xvfb") is None:
        raise SystemExit("benchmarks/app.py needs a display or Xvfb (apt-get install xvfb)")
    number = 91
    server = subprocess.Popen(["Xvfb", f":{number}", "-screen", "0", "1920x1080x24",
                               "-nolisten", "tcp"], stderr=subprocess.DEVNULL)
    os.environ["DISPLAY"] = f":{number}"
    try:
        time.sleep(1.0)
        yield
    finally:
        del os.environ["DISPLAY"]
        server.terminate()
        server.wait()


def measure(n_fish, length, orbit, seconds, repeats, profile=False, scene="full",
            paused=False):
    """Best and median fps over ``repeats`` runs of ``seconds``, and the mean stage times;
    ``paused``: with the simulation paused (the window's own cost alone)."""
    from aquarium.app.aquarium_app import AppOptions, AquariumApp
    from aquarium.motion.synthetic_library import DEFAULT_LIBRARY_ASSET, read_default_library
    from aquarium.render.features import scene_features

    options = AppOptions(library=read_default_library(), library_path=DEFAULT_LIBRARY_ASSET,
                         fish=n_fish, size=SIZE, fish_length=length, seed=0,
                         orbit_per_frame=ORBIT_RAD_PER_FRAME if orbit else 0.0,
                         profile=profile, features=scene_features(scene))
    app = AquariumApp(options, title="Aquarium benchmark")
    app.sim.clock.paused = paused
    one_step = app.sim.clock.dt
    try:
        rates, stages = [], []
        last = time.perf_counter()
        for _ in range(30):  # warm up: textures, the cached tank, the scheduler's first picks
            now = time.perf_counter()
            app.frame(now - last)
            last = now
        for _ in range(repeats):
            frames, start = 0, time.perf_counter()
            totals = np.zeros(5)
            while time.perf_counter() - start < seconds:
                now = time.perf_counter()
                # The profile pass's frames are slowed by its waits: fed the wall time, the
                # clock would take more steps a frame to catch up than the rates' pass does.
                app.frame(one_step if profile else now - last)
                last = now
                frames += 1
                s = app.stats
                totals += [s.simulate_ms, s.upload_ms, s.draw_ms, s.ui_ms, s.present_ms]
            rates.append(frames / (time.perf_counter() - start))
            stages.append(totals / frames)
        stage = np.mean(stages, axis=0)
        return {
            "best": round(max(rates), 1),
            "median": round(float(np.median(rates)), 1),
            "ms": dict(zip(("scheduler", "upload", "draw", "ui", "present"),
                           (round(float(v), 2) for v in stage), strict=True)),
        }
    finally:
        app.finish()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--scene", choices=("full", "minimal"), default="full",
                        help="the scene drawn (default full, as `aquarium app` opens)")
    args = parser.parse_args()
    with display():
        still = {name: measure(n, length, False, args.seconds, args.repeats, scene=args.scene)
                 for name, (n, length) in CASES.items()}
        orbit = {name: measure(n, length, True, args.seconds, args.repeats, scene=args.scene)
                 for name, (n, length) in CASES.items()}
        breakdown = measure(100, None, False, args.seconds, 1, profile=True, scene=args.scene)
        paused = measure(100, None, False, args.seconds, args.repeats, scene=args.scene,
                         paused=True)
    print(json.dumps({
        "benchmark": "app",
        "size": list(SIZE),
        "scene": args.scene,
        "fps": {name: r["best"] for name, r in still.items()},
        "fps_orbit": {name: r["best"] for name, r in orbit.items()},
        "fps_median": {name: r["median"] for name, r in still.items()},
        "fps_orbit_median": {name: r["median"] for name, r in orbit.items()},
        "ms_per_frame_100_fish": breakdown["ms"],
        "fps_100_paused": paused["best"],
    }))


if __name__ == "__main__":
    main()
