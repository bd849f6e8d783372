"""What each addition of the scenery costs a frame: interleaved A/B runs at 1280x720.

The bare tank (the minimal scene) against it plus the scenery (rocks, driftwood, air stone),
plus the plants, plus the room, and plus all three, with 100 fish of 0.2 m and 1000 of
0.05 m swum by the swimmer, the camera orbiting a little every frame (so nothing comes from
the background cache) or held still, one readback a frame. Variants take turns within each
repeat, in a seeded random order (a fixed order measured the last variant slower), so machine
load shifts hit them alike. Prints ONE JSON line: wall ms per frame and
CPU ms per frame (the process's, llvmpipe's threads included: steadier than the wall clock on a
shared machine), best and median over the repeats, per case and variant.

    python benchmarks/scenery.py [--seconds 1.5] [--repeats 5]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from dataclasses import replace

import numpy as np

from aquarium.render.cameras import OrbitCamera
from aquarium.render.context import RenderTarget, check_gl_error, create_offscreen_context
from aquarium.render.features import SceneFeatures
from aquarium.render.scene import Scene
from aquarium.swimmer.swimmer import Swimmer

SIZE = (1280, 720)
ORBIT_RAD_PER_FRAME = 0.003
FPS = 30.0
NONE = SceneFeatures.minimal()
VARIANTS = {
    "minimal": NONE,
    "scenery": replace(NONE, scenery=True),
    "plants": replace(NONE, plants=True),
    "room": replace(NONE, room=True),
    "all_three": replace(NONE, scenery=True, plants=True, room=True),
}
CASES = {"100_moving": (100, 0.2, True), "1000_moving": (1000, 0.05, True),
         "100_still": (100, 0.2, False)}


def run(scene, target, camera, swimmer, seconds, moving, step0) -> tuple[float, float, int]:
    """Wall and CPU ms per frame over ``seconds``, and the next frame number."""
    frames, step, start, cpu = 0, step0, time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:
        step += 1
        view = camera
        if moving:
            view = dataclasses.replace(camera, yaw=camera.yaw + ORBIT_RAD_PER_FRAME * step)
        scene.render(target, view, swimmer.step(), swimmer.lengths, time_s=step / FPS)
        target.read_rgba()
        frames += 1
    return (1000 * (time.perf_counter() - start) / frames,
            1000 * (time.process_time() - cpu) / frames, step)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.5)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    ctx = create_offscreen_context()
    scene = Scene(ctx)
    target = RenderTarget(ctx, SIZE)
    camera = OrbitCamera.fit_tank(SIZE)
    results = {}
    for case, (n_fish, length, moving) in CASES.items():
        swimmer = Swimmer(n_fish, body_length=length, seed=0)
        scene.set_fish_looks(n_fish, seed=0)
        wall: dict[str, list[float]] = {name: [] for name in VARIANTS}
        cpu: dict[str, list[float]] = {name: [] for name in VARIANTS}
        step = 0
        for features in VARIANTS.values():  # warm every program and buffer
            scene.set_features(features)
            *_, step = run(scene, target, camera, swimmer, 0.2, moving, step)
        order = np.random.default_rng(0)
        for _ in range(args.repeats):
            for name in order.permutation(list(VARIANTS)):
                scene.set_features(VARIANTS[name])
                ms, cpu_ms, step = run(scene, target, camera, swimmer, args.seconds, moving, step)
                wall[name].append(ms)
                cpu[name].append(cpu_ms)
        results[case] = {name: {"best": round(min(wall[name]), 2),
                                "median": round(float(np.median(wall[name])), 2),
                                "cpu_best": round(min(cpu[name]), 2),
                                "cpu_median": round(float(np.median(cpu[name])), 2)}
                         for name in VARIANTS}
    check_gl_error(ctx, "benchmark")
    print(json.dumps({
        "benchmark": "scenery",
        "size": list(SIZE),
        "ms_per_frame": results,
        "triangles": scene.scenery.triangles,
        "renderer": ctx.info["GL_RENDERER"],
    }))


if __name__ == "__main__":
    main()
