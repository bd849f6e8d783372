"""The extractor against ground truth: speed and accuracy of both methods; prints one JSON line.

A seeded swum track (one fish, body length 0.2 m in the default tank, as ``aquarium swim``
makes it) is recorded by the ground-truth generator (``aquarium groundtruth``: top and side
views at 640x480, default noise and blur, H.264), then ``aquarium.extract.extract_poses`` runs
on the pair with ``method="fit"`` and ``method="grid"``. ``fps`` is frame pairs per second of
extraction (video decoding included, generation not); the accuracy figures are
:mod:`aquarium.groundtruth.evaluate`'s RMSEs.

Usage: ``python benchmarks/extract.py [--frames N] [--seed S] [--keep DIR]``; ``--keep`` leaves
the recording in DIR, with each method's evaluation (``DIR/evaluation-METHOD.json``) and
pictures of its worst frames (``DIR/worst-METHOD-FRAME.png``, aquarium.groundtruth.inspect).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from aquarium.extract import extract_poses, read_calibration
from aquarium.groundtruth.evaluate import evaluate
from aquarium.groundtruth.fish import TruthFish
from aquarium.groundtruth.inspect import write_frames
from aquarium.groundtruth.recording import Camera, record_poses
from aquarium.pose import read_poses, write_poses
from aquarium.swimmer.swimmer import Swimmer
from aquarium.tank import DEFAULT_TANK

SIZE = (640, 480)
FPS = 30.0
BODY_LENGTH = 0.2
METHODS = ("fit", "grid")
WORST_PICTURES = 4


def run(folder: Path, frames: int, seed: int, pictures: bool = False) -> dict:
    poses = Swimmer(1, tank=DEFAULT_TANK, body_length=BODY_LENGTH, fps=FPS, seed=seed).run(frames)
    write_poses(folder / "swim.csv", poses[:, 0], fps=FPS)
    record_poses(
        folder / "swim.csv",
        folder,
        tank=DEFAULT_TANK,
        fish=TruthFish(length=BODY_LENGTH),
        camera_model=Camera(size=SIZE),
        seed=seed,
    )
    truth = read_poses(folder / "truth.csv")
    calibration = read_calibration(folder / "calib.json")
    result = {"benchmark": "extract", "size": list(SIZE), "frames": frames}
    fps, rmse, lost, flips = {}, {}, {}, {}
    for method in METHODS:
        start = time.perf_counter()
        extraction = extract_poses(
            folder / "top.mp4", folder / "side.mp4", calibration, method=method
        )
        seconds = time.perf_counter() - start
        scores = evaluate(
            truth.frame, truth.poses, extraction.frames, extraction.poses, BODY_LENGTH
        )
        if pictures:
            kept = {**scores, "body_length_found": extraction.shape.length}
            (folder / f"evaluation-{method}.json").write_text(json.dumps(kept, indent=1) + "\n")
            found = dict(zip(extraction.frames.tolist(), extraction.poses, strict=True))
            worst = scores["worst.frame_idxs"][:WORST_PICTURES] + scores["lost.frame_idxs"][:2]
            write_frames(
                folder,
                folder,
                {"top": calibration.top, "side": calibration.side},
                dict(zip(truth.frame.tolist(), truth.poses, strict=True)),
                found,
                worst,
                BODY_LENGTH,
                f"worst-{method}",
            )
        fps[method] = round(frames / seconds, 2)
        rmse[method] = {
            name: round(scores[f"{name}.rmse"], 3)
            for name in ("g_pct_L", "heading_deg", "pitch_deg", "bends_deg")
        }
        lost[method] = scores["lost"]
        flips[method] = scores["flips"]
    result.update(fps=fps, rmse=rmse, lost=lost, flips=flips)
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--keep", type=Path, default=None, help="folder to keep the clip in")
    args = parser.parse_args()
    if args.keep is not None:
        args.keep.mkdir(parents=True, exist_ok=True)
        result = run(args.keep, args.frames, args.seed, pictures=True)
    else:
        with tempfile.TemporaryDirectory() as folder:
            result = run(Path(folder), args.frames, args.seed)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
