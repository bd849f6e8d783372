"""Frames per second of the full scene at 1280x720 with a readback every frame.

Tank + fish, the perspective camera that shows the whole tank, poses advanced by the swimmer
every frame as the app does, one ``read_rgba`` per frame (which waits for the GPU). Prints ONE
JSON line: fps per fish count (and the empty tank), fish triangles drawn per frame, fish per
level of detail, and where a frame's time goes (swimmer, ring frames, GL submission, readback).

``fps`` holds the camera still, as a viewer mostly does: the scene then reuses the shaded tank
from the previous frame. ``fps_moving_camera`` orbits the camera a little every frame, so the
tank is drawn afresh each time: the figures for a viewer dragging the view. Both draw the
minimal scene (the bare tank); ``fps_full_scene_moving`` draws the full scene (``--scene full``:
scenery, plants, room and the water's effects, everything animated) with the camera moving.

    python benchmarks/render.py [--seconds 2.0] [--repeats 3]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

from aquarium.render.cameras import OrbitCamera
from aquarium.render.context import RenderTarget, check_gl_error, create_offscreen_context
from aquarium.render.features import SceneFeatures
from aquarium.render.scene import Scene
from aquarium.swimmer.swimmer import Swimmer

SIZE = (1280, 720)
CASES = {"empty": (0, 0.2), "1": (1, 0.2), "10": (10, 0.2), "100": (100, 0.2), "1000": (1000, 0.05)}
FULL_SCENE_CASES = ("100", "1000")
FPS = 30.0  # the animation's clock: frame n is drawn at time n / FPS


ORBIT_RAD_PER_FRAME = 0.003  # the moving camera's yaw step


def measure(scene, target, camera, n_fish, length, seconds, repeats, moving=False):
    """Best and median fps over ``repeats`` runs of ``seconds`` each, plus a time breakdown;
    ``moving`` turns the camera by ``ORBIT_RAD_PER_FRAME`` every frame."""
    swimmer = Swimmer(n_fish, body_length=length, seed=0) if n_fish else None
    if n_fish:
        scene.set_fish_looks(n_fish, seed=0)
    fish = scene.fish
    frames_time = 0.0
    original = fish._upload_frames

    def timed_frames(*args, **kwargs):
        nonlocal frames_time
        start = time.perf_counter()
        out = original(*args, **kwargs)
        frames_time += time.perf_counter() - start
        return out

    fish._upload_frames = timed_frames
    step = 0
    try:
        def frame(clock):
            nonlocal step
            start = time.perf_counter()
            poses = swimmer.step() if swimmer else None
            lengths = swimmer.lengths if swimmer else None
            clock["swim"] += time.perf_counter() - start
            view = camera
            step += 1
            if moving:
                view = dataclasses.replace(camera, yaw=camera.yaw + ORBIT_RAD_PER_FRAME * step)
            start = time.perf_counter()
            scene.render(target, view, poses, lengths, time_s=step / FPS)
            clock["submit"] += time.perf_counter() - start
            start = time.perf_counter()
            target.read_rgba()
            clock["readback"] += time.perf_counter() - start

        warm = {"swim": 0.0, "submit": 0.0, "readback": 0.0}
        for _ in range(5):
            frame(warm)
        rates, clocks = [], []
        for _ in range(repeats):
            clock = {"swim": 0.0, "submit": 0.0, "readback": 0.0}
            frames_time = 0.0
            frames, start = 0, time.perf_counter()
            while time.perf_counter() - start < seconds:
                frame(clock)
                frames += 1
            elapsed = time.perf_counter() - start
            rates.append(frames / elapsed)
            clock["frames"] = frames_time
            clocks.append({k: round(1000 * v / frames, 3) for k, v in clock.items()})
        check_gl_error(scene.ctx, "benchmark")
    finally:
        del fish._upload_frames  # back to the class's method
    best = int(np.argmax(rates))
    return {
        "best": round(max(rates), 1),
        "median": round(float(np.median(rates)), 1),
        "triangles": fish.triangles_drawn,
        "per_level": fish.fish_per_level.tolist(),
        "ms": clocks[best],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    ctx = create_offscreen_context()
    scene = Scene(ctx)
    target = RenderTarget(ctx, SIZE)
    camera = OrbitCamera.fit_tank(SIZE)
    results = {name: measure(scene, target, camera, n, length, args.seconds, args.repeats)
               for name, (n, length) in CASES.items()}
    moving = {name: measure(scene, target, camera, n, length, args.seconds, args.repeats,
                            moving=True)
              for name, (n, length) in CASES.items()}
    scene.set_features(SceneFeatures.full())
    full = {name: measure(scene, target, camera, *CASES[name], args.seconds, args.repeats,
                          moving=True)
            for name in FULL_SCENE_CASES}
    print(json.dumps({
        "benchmark": "render",
        "size": list(SIZE),
        "fps": {name: r["best"] for name, r in results.items()},
        "triangles": {name: r["triangles"] for name, r in results.items() if name != "empty"},
        "fps_median": {name: r["median"] for name, r in results.items()},
        "fps_moving_camera": {name: r["best"] for name, r in moving.items()},
        "fps_moving_camera_median": {name: r["median"] for name, r in moving.items()},
        "fps_full_scene_moving": {name: r["best"] for name, r in full.items()},
        "fps_full_scene_moving_median": {name: r["median"] for name, r in full.items()},
        "fish_per_level": {name: r["per_level"] for name, r in results.items() if name != "empty"},
        "ms_per_frame": {name: r["ms"] for name, r in results.items()},
        "renderer": ctx.info["GL_RENDERER"],
    }))


if __name__ == "__main__":
    main()
