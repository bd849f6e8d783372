"""Rendering swimming fish to a file: what ``aquarium render`` does once its arguments are
checked. The motion comes from any :class:`aquarium.motion.source.MotionSource`."""

from __future__ import annotations

from pathlib import Path
from typing import TextIO

import numpy as np
from tqdm import tqdm

from aquarium.media import video_writer, write_png
from aquarium.motion.source import MotionSource
from aquarium.render.cameras import Camera, OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget, check_gl_error, create_offscreen_context
from aquarium.render.features import SceneFeatures
from aquarium.render.scene import Scene
from aquarium.tank import DEFAULT_TANK, Tank


def camera_for(name: str, size: tuple[int, int], tank: Tank = DEFAULT_TANK) -> Camera:
    """``perspective`` (the whole tank from the front, a little above and to the side),
    ``top`` or ``front`` (orthographic, the tank fitted to the image)."""
    if name == "perspective":
        return OrbitCamera.fit_tank(size, tank)
    return OrthoCamera.fit_tank(name, size, tank)


def render_to_file(
    *,
    out: Path,
    motion: MotionSource | None,
    frames: int,
    size: tuple[int, int],
    camera: str,
    seed: int,
    video: bool,
    tank: Tank = DEFAULT_TANK,
    samples: int = 4,
    progress: TextIO | None = None,
    features: SceneFeatures | None = None,
) -> None:
    """Render ``frames`` frames of ``motion`` (None: an empty tank) into ``out`` (a PNG when
    ``video`` is false, else an MP4 at the motion's frame rate, 30 fps for an empty tank).
    The fish's looks, the gravel and the scenery derive from ``seed``; ``features`` say what
    is drawn (default: the minimal scene)."""
    ctx = create_offscreen_context()
    try:
        scene = Scene(ctx, tank, seed=seed, features=features)
        if motion is not None and motion.n_fish:
            scene.set_fish_looks(motion.n_fish, seed=seed)
        else:
            motion = None
        target = RenderTarget(ctx, size, samples=samples)
        view = camera_for(camera, size, tank)
        fps = motion.fps if motion is not None else 30.0
        drawn = 0

        def frame() -> np.ndarray:
            nonlocal drawn
            poses = motion.step() if motion is not None else None
            # The water moves by the video's clock: frame n is at n / fps.
            scene.render(target, view, poses, motion.lengths if poses is not None else None,
                         time_s=drawn / fps)
            drawn += 1
            image = target.read_rgb()
            check_gl_error(ctx, "render")
            return image

        if not video:
            write_png(out, frame())
            return
        with video_writer(out, size, fps) as writer:
            bar = tqdm(range(frames), desc=f"render {out.name}", unit="frame", file=progress,
                       disable=progress is None, leave=False)
            for _ in bar:
                writer.write(frame())
    finally:
        ctx.release()
