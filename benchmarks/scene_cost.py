"""What each addition of the full scene costs a frame: interleaved A/B runs at 1280x720.

The bare tank (the minimal scene), each SceneFeatures flag alone on top of it, and the full
scene, with 100 fish of 0.2 m and 1000 of 0.05 m swum by the swimmer and the clock running (so
everything animates), the camera orbiting a little every frame (so nothing comes from the
background cache) and, for 100 fish, held still. One readback a frame. Within each repeat the
variants take turns in a seeded random order (a fixed order measured the last one slower), so
load from elsewhere hits them alike. Prints ONE JSON line: per case and variant the wall and CPU
ms per frame (the process's CPU, llvmpipe's threads included: steadier than the wall clock on a
shared machine), best and median over the repeats, and what each adds over the bare tank.

    python benchmarks/scene_cost.py [--seconds 1.0] [--repeats 5]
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
ORBIT_RAD_PER_FRAME = 0.003  # as benchmarks/render.py's moving camera
FRAME_S = 1 / 30  # the clock's step per frame
CASES = {"100_moving": (100, 0.2, True), "1000_moving": (1000, 0.05, True),
         "100_still": (100, 0.2, False)}


def variants() -> dict[str, SceneFeatures]:
    bare = SceneFeatures.minimal()
    out = {"minimal": bare}
    out.update({f"+{f.name}": dataclasses.replace(bare, **{f.name: True})
                for f in dataclasses.fields(SceneFeatures)})
    out["full"] = SceneFeatures.full()
    return out


def run(scene, target, camera, swimmer, seconds, moving, step0) -> tuple[float, float, int]:
    """Wall and CPU ms per frame over ``seconds``, and the next frame number."""
    frames, step, start, cpu = 0, step0, time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:
        step += 1
        view = camera
        if moving:
            view = dataclasses.replace(camera, yaw=camera.yaw + ORBIT_RAD_PER_FRAME * step)
        scene.render(target, view, swimmer.step(), swimmer.lengths, time_s=step * FRAME_S)
        target.read_rgba()
        frames += 1
    return (1000 * (time.perf_counter() - start) / frames,
            1000 * (time.process_time() - cpu) / frames, step)


def summary(values: dict[str, list[float]]) -> dict[str, dict[str, float]]:
    """Best and median of each variant, and what it adds over the bare tank (ms)."""
    best = {name: min(v) for name, v in values.items()}
    median = {name: float(np.median(v)) for name, v in values.items()}
    return {name: {"best": round(best[name], 2), "median": round(median[name], 2),
                   "added_best": round(best[name] - best["minimal"], 2),
                   "added_median": round(median[name] - median["minimal"], 2)}
            for name in values}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    ctx = create_offscreen_context()
    scene = Scene(ctx)
    target = RenderTarget(ctx, SIZE)
    camera = OrbitCamera.fit_tank(SIZE)
    cases = variants()
    results = {}
    for case, (n_fish, length, moving) in CASES.items():
        swimmer = Swimmer(n_fish, body_length=length, seed=0)
        scene.set_fish_looks(n_fish, seed=0)
        wall: dict[str, list[float]] = {name: [] for name in cases}
        cpu: dict[str, list[float]] = {name: [] for name in cases}
        step = 0
        for features in cases.values():  # warm: build every pass once
            scene.set_features(features)
            *_, step = run(scene, target, camera, swimmer, 0.2, moving, step)
        order = np.random.default_rng(0)
        for _ in range(args.repeats):
            for name in order.permutation(list(cases)):
                scene.set_features(cases[name])
                ms, cpu_ms, step = run(scene, target, camera, swimmer, args.seconds, moving, step)
                wall[name].append(ms)
                cpu[name].append(cpu_ms)
        results[case] = {"wall_ms": summary(wall), "cpu_ms": summary(cpu)}
    check_gl_error(ctx, "benchmark")
    print(json.dumps({
        "benchmark": "scene_cost",
        "size": list(SIZE),
        "ms_per_frame": results,
        "scenery_triangles": scene.scenery.triangles,
        "renderer": ctx.info["GL_RENDERER"],
    }))


if __name__ == "__main__":
    main()
