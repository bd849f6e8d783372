"""What recording costs the frame, and how fast the encoder goes, at 1280x720.

Each frame the scene (tank and 20 swimming fish, perspective camera) is drawn into a render
target and captured by :class:`aquarium.app.recorder.VideoRecorder` (libx264 ``veryfast``).

- ``capture_ms``: the frame's own cost of a capture (the GL copy into the pixel-buffer ring
  plus reading out the previous frame's buffer) when frames come at the video's 30 fps, as
  the app's ``frame_due`` paces them; ``paced_stalls`` counts captures that still waited.
- ``encode_fps``: frames completed per second when captures come as fast as the scene draws
  (the encoder's throughput beside a busy render thread; below 30 the app would stall).
- ``read_rgba_ms``: a plain blocking ``read_rgba`` of the same target, for comparison.

Prints ONE JSON line with the best and median over ``--repeats`` runs.

    python benchmarks/recorder.py [--frames 90] [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

from aquarium.app.recorder import VideoRecorder
from aquarium.render.cameras import OrbitCamera
from aquarium.render.context import RenderTarget, create_offscreen_context
from aquarium.render.scene import Scene
from aquarium.swimmer.swimmer import Swimmer

SIZE = (1280, 720)
FPS = 30.0
FISH = 20


class SceneFrames:
    """Draws successive frames of a swimming scene into ``target``."""

    def __init__(self, ctx, target):
        self.ctx, self.target = ctx, target
        self.scene = Scene(ctx)
        self.scene.set_fish_looks(FISH, seed=0)
        self.swimmer = Swimmer(FISH, body_length=0.08, seed=0)
        self.camera = OrbitCamera(size=SIZE, pitch=0.3)

    def draw(self) -> None:
        self.scene.render(self.target, self.camera, self.swimmer.step(), self.swimmer.lengths)
        self.ctx.finish()  # the frame is done before the capture starts


def record(frames: SceneFrames, count: int, path: Path, paced: bool) -> dict:
    recorder = VideoRecorder(frames.ctx, SIZE, path, FPS)
    capture_s = 0.0
    start = time.perf_counter()
    for k in range(count):
        frames.draw()
        if paced:
            time.sleep(max(0.0, start + k / FPS - time.perf_counter()))
        before = time.perf_counter()
        recorder.capture(frames.target.framebuffer)
        capture_s += time.perf_counter() - before
    recorder.stop()
    total = time.perf_counter() - start
    return {"capture_ms": 1e3 * capture_s / count, "fps": count / total,
            "stalls": recorder.stalls, "codec": recorder.codec}


def read_rgba_ms(frames: SceneFrames, count: int) -> float:
    spent = 0.0
    for _ in range(count):
        frames.draw()
        start = time.perf_counter()
        frames.target.read_rgba()
        spent += time.perf_counter() - start
    return 1e3 * spent / count


def summary(values, digits=3) -> dict:
    values = list(values)
    return {"best": round(min(values), digits), "median": round(statistics.median(values), digits)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=90)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    ctx = create_offscreen_context()
    target = RenderTarget(ctx, SIZE)
    frames = SceneFrames(ctx, target)
    with tempfile.TemporaryDirectory() as folder:
        paced = [record(frames, args.frames, Path(folder) / f"p{i}.mp4", paced=True)
                 for i in range(args.repeats)]
        flat_out = [record(frames, args.frames, Path(folder) / f"f{i}.mp4", paced=False)
                    for i in range(args.repeats)]
    reads = [read_rgba_ms(frames, args.frames) for _ in range(args.repeats)]
    print(json.dumps({
        "benchmark": "recorder",
        "size": list(SIZE),
        "video_fps": FPS,
        "frames": args.frames,
        "codec": paced[0]["codec"],
        "capture_ms": summary(r["capture_ms"] for r in paced),
        "paced_stalls": [r["stalls"] for r in paced],
        "encode_fps": {"best": round(max(r["fps"] for r in flat_out), 1),
                       "median": round(statistics.median(r["fps"] for r in flat_out), 1)},
        "read_rgba_ms": summary(reads),
    }))
    frames.scene.release()
    target.release()


if __name__ == "__main__":
    main()
