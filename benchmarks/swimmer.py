"""Cost of ``Swimmer.step()`` per frame, and what the swimming looks like by the numbers.

Times ``step()`` for 1, 100 and 1000 fish in the default tank (0.2 m fish, and 0.05 m fish for
1000 as the render benchmark uses), best and median of several repeats. Also measures, from the
output of 20 fish over 100 s, the share of frames in basic posture, the mean speed in body
lengths per second, the closest approach of G to the margin, and what the segmentation makes of
it: the median and quartiles of the turn sizes, the share of U-turns (>= 120 degrees) among the
turns and of accelerations among the vibrations. Prints ONE JSON line.

    python benchmarks/swimmer.py [--frames 300] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from aquarium.motion.segmentation import segment_track
from aquarium.pose import PoseTrack
from aquarium.swimmer.swimmer import Swimmer
from aquarium.tank import DEFAULT_TANK

CASES = {"1": (1, 0.2), "100": (100, 0.2), "1000": (1000, 0.2), "1000_small": (1000, 0.05)}


def time_steps(n_fish: int, length: float, frames: int, repeats: int) -> dict:
    """Milliseconds per ``step()``: best and median over ``repeats`` runs of ``frames`` steps."""
    swimmer = Swimmer(n_fish, body_length=length, seed=0)
    swimmer.run(30)  # past the first frames, when every fish starts its first burst
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(frames):
            swimmer.step()
        runs.append((time.perf_counter() - start) / frames * 1e3)
    return {"best": round(min(runs), 4), "median": round(float(np.median(runs)), 4)}


def behaviour() -> dict:
    """Figures from 20 fish over 3000 frames at 30 fps in the default tank."""
    swimmer = Swimmer(20, seed=0)
    poses = swimmer.run(3000)
    basic = np.all(np.abs(np.degrees(poses[:, :, 5:9])) <= 4.0, axis=-1)
    speed = np.linalg.norm(np.diff(poses[:, :, :3], axis=0), axis=-1) * swimmer.fps
    inside = np.minimum(
        poses[:, :, :3] - (DEFAULT_TANK.lower + swimmer.margins[None, :, None]),
        (DEFAULT_TANK.upper - swimmer.margins[None, :, None]) - poses[:, :, :3],
    )
    n_frames, k = poses.shape[:2]
    frame = np.repeat(np.arange(n_frames), k)
    fish = {"fish": np.tile(np.arange(k), n_frames)}
    track = PoseTrack(poses.reshape(-1, 9), frame / swimmer.fps, frame, fish)
    segments = segment_track(track, "swum.csv").segments
    turns = np.array([abs(s.poses[-1, 3]) for s in segments if s.label.endswith("_turn")])
    turns = np.degrees(turns)
    accelerations = sum(s.label == "acceleration" for s in segments)
    return {
        "turn_deg_quartiles": [round(float(q), 1) for q in np.percentile(turns, [25, 50, 75])],
        "u_turn_share": round(float(np.mean(turns >= 120.0)), 3),
        "acceleration_share": round(accelerations / (accelerations + len(turns)), 3),
        "basic_posture_share": round(float(basic.mean()), 3),
        "speed_body_lengths_per_s": round(float((speed / swimmer.lengths).mean()), 3),
        "closest_to_margin_body_lengths": round(
            float((inside.min(axis=(0, 2)) / swimmer.lengths).min()), 3
        ),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    results = {
        name: time_steps(n, length, args.frames, args.repeats)
        for name, (n, length) in CASES.items()
    }
    print(
        json.dumps(
            {
                "benchmark": "swimmer",
                "step_ms": {name: r["best"] for name, r in results.items()},
                "step_ms_median": {name: r["median"] for name, r in results.items()},
                **behaviour(),
                "machine": platform.processor() or platform.machine(),
            }
        )
    )


if __name__ == "__main__":
    main()
