"""Segmentation throughput on a long constructed track; prints one JSON line.

The track alternates glides and tail-beat bursts (some of them turns) like a captured fish, so
every rule is exercised. Usage: ``python benchmarks/segmentation_speed.py [--frames N]``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from aquarium.motion.segmentation import segment_track
from aquarium.pose import PoseTrack

FPS = 30.0


def constructed_track(n_frames: int, seed: int = 3) -> PoseTrack:
    """(n_frames, 9) poses: bursts of 6..14 frames between glides of 2..30 frames."""
    rng = np.random.default_rng(seed)
    lengths = rng.integers([6, 2], [15, 31], size=(n_frames // 8, 2)).ravel()
    kinds = np.tile([1, 0], len(lengths) // 2)  # 1: burst, 0: glide
    bursting = np.repeat(kinds, lengths)[:n_frames].astype(bool)
    n = len(bursting)
    poses = np.zeros((n, 9))
    flick = np.where(np.arange(n) % 2, -1.0, 1.0)
    poses[:, 5:9] = np.radians(12.0 * flick * bursting)[:, None] * [0.4, 0.7, 1.0, 1.2]
    turn_rate = np.repeat(rng.normal(0.0, 2.0, len(lengths)) * kinds, lengths)[:n]
    poses[:, 3] = np.radians(np.cumsum(turn_rate))
    speed = np.where(bursting, 0.12, 0.06)
    poses[:, 0] = np.cumsum(speed * np.cos(poses[:, 3])) / FPS
    poses[:, 2] = -np.cumsum(speed * np.sin(poses[:, 3])) / FPS
    frame = np.arange(n)
    return PoseTrack(poses=poses, time_s=frame / FPS, frame=frame)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=1_000_000)
    args = parser.parse_args()
    track = constructed_track(args.frames)
    start = time.perf_counter()
    library = segment_track(track, "constructed.csv")
    seconds = time.perf_counter() - start
    print(
        json.dumps(
            {
                "benchmark": "segmentation_speed",
                "frames": len(track.poses),
                "segments": len(library.segments),
                "seconds": round(seconds, 4),
                "frames_per_second": round(len(track.poses) / seconds),
            }
        )
    )


if __name__ == "__main__":
    main()
