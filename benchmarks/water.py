"""What each light-and-water addition costs a frame: the bare tank, then each of the water's
flags alone on top of it, then all of them, at 1280x720 with the camera moving every frame
(the tank drawn afresh each time) and the clock running, so everything animates.

Cases are interleaved round by round (the machine is shared and noisy), each round a few
seconds per case; prints ONE JSON line with best and median fps per case and fish count, and
the frame time each addition adds over the bare tank (from the best and the median fps, and
from the process's CPU time per frame).

    python benchmarks/water.py [--seconds 0.5] [--rounds 8]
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
FISH = {"100": (100, 0.2), "1000": (1000, 0.05)}
WATER_FLAGS = ("caustics", "shafts", "surface", "bubbles", "fish_detail")
ORBIT_RAD_PER_FRAME = 0.003  # as benchmarks/render.py's moving camera
FRAME_S = 1 / 30  # the clock's step per frame


def cases() -> dict[str, SceneFeatures]:
    bare = SceneFeatures.minimal()
    out = {"minimal": bare}
    out.update({f"+{flag}": dataclasses.replace(bare, **{flag: True}) for flag in WATER_FLAGS})
    out["all_water"] = dataclasses.replace(bare, **{flag: True for flag in WATER_FLAGS})
    return out


def run(scene, target, camera, swimmer, seconds: float, state: dict) -> tuple[float, float]:
    """Frames per second over ``seconds`` and the process's CPU ms per frame (all threads:
    llvmpipe's rasteriser threads are the GPU here; on a shared machine this is steadier than
    the wall clock), the camera and clock going on from ``state``."""
    frames, start, cpu = 0, time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:
        state["step"] += 1
        view = dataclasses.replace(camera, yaw=camera.yaw + ORBIT_RAD_PER_FRAME * state["step"])
        scene.render(target, view, swimmer.step(), swimmer.lengths,
                     time_s=state["step"] * FRAME_S)
        target.read_rgba()
        frames += 1
    return frames / (time.perf_counter() - start), 1000 * (time.process_time() - cpu) / frames


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=0.5)
    parser.add_argument("--rounds", type=int, default=8)
    args = parser.parse_args()

    ctx = create_offscreen_context()
    scene = Scene(ctx)
    target = RenderTarget(ctx, SIZE)
    camera = OrbitCamera.fit_tank(SIZE)
    results: dict[str, dict] = {}
    for name, (n_fish, length) in FISH.items():
        swimmer = Swimmer(n_fish, body_length=length, seed=0)
        scene.set_fish_looks(n_fish, seed=0)
        state = {"step": 0}
        rates: dict[str, list[float]] = {case: [] for case in cases()}
        cpu: dict[str, list[float]] = {case: [] for case in cases()}
        for features in cases().values():  # warm: build every pass once
            scene.set_features(features)
            run(scene, target, camera, swimmer, 0.2, state)
        for _ in range(args.rounds):
            for case, features in cases().items():
                scene.set_features(features)
                fps, cpu_ms = run(scene, target, camera, swimmer, args.seconds, state)
                rates[case].append(fps)
                cpu[case].append(cpu_ms)
        check_gl_error(ctx, "benchmark")
        best = {case: max(r) for case, r in rates.items()}
        median = {case: float(np.median(r)) for case, r in rates.items()}
        results[name] = {
            "fps_best": {case: round(v, 1) for case, v in best.items()},
            "fps_median": {case: round(v, 1) for case, v in median.items()},
            "ms_added_best": {case: round(1000 / best[case] - 1000 / best["minimal"], 2)
                              for case in best if case != "minimal"},
            "ms_added_median": {case: round(1000 / median[case] - 1000 / median["minimal"], 2)
                                for case in median if case != "minimal"},
            "cpu_ms_added_best": {case: round(min(c) - min(cpu["minimal"]), 2)
                                  for case, c in cpu.items() if case != "minimal"},
            "cpu_ms_added_median": {
                case: round(float(np.median(c) - np.median(cpu["minimal"])), 2)
                for case, c in cpu.items() if case != "minimal"},
            "cpu_ms_minimal": {"best": round(min(cpu["minimal"]), 2),
                               "median": round(float(np.median(cpu["minimal"])), 2)},
        }
    print(json.dumps({"benchmark": "water", "size": list(SIZE), "moving_camera": True,
                      "rounds": args.rounds, "fish": results,
                      "renderer": ctx.info["GL_RENDERER"]}))


if __name__ == "__main__":
    main()
