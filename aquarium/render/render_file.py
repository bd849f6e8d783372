"""Rendering swimming fish to a file: what ``aquarium render`` does once its arguments are
checked."""

from __future__ import annotations

from pathlib import Path
from typing import TextIO

import numpy as np
from tqdm import tqdm

from aquarium.media import video_writer, write_png
from aquarium.motion.swimmer import Swimmer
from aquarium.render.cameras import Camera, OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget, check_gl_error, create_offscreen_context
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
    fish: int,
    frames: int,
    size: tuple[int, int],
    camera: str,
    seed: int,
    fish_length: float,
    fps: float,
    video: bool,
    tank: Tank = DEFAULT_TANK,
    samples: int = 4,
    progress: TextIO | None = None,
    pose_frames: np.ndarray | None = None,
) -> None:
    """Render ``frames`` frames of ``fish`` swimming fish into ``out`` (a PNG when ``video``
    is false, else an MP4). Everything random derives from ``seed``.

    ``pose_frames`` (F, K, 9) radians, when given, is the motion instead of the procedural
    swimmer (a captured or synthesised poses.csv): ``fish`` becomes K and the first ``frames``
    of it are drawn."""
    ctx = create_offscreen_context()
    try:
        scene = Scene(ctx, tank, seed=seed)
        swimmer = None
        recorded = iter(pose_frames) if pose_frames is not None else None
        if pose_frames is not None:
            fish = pose_frames.shape[1]
            frames = min(frames, len(pose_frames))
            scene.set_fish_looks(fish, seed=seed)
        elif fish:
            swimmer = Swimmer(fish, tank=tank, body_length=fish_length, fps=fps, seed=seed)
            scene.set_fish_looks(fish, seed=seed)
        lengths = swimmer.lengths if swimmer is not None else np.full(fish, fish_length)
        target = RenderTarget(ctx, size, samples=samples)
        view = camera_for(camera, size, tank)

        def frame() -> np.ndarray:
            if recorded is not None:
                poses = next(recorded)
            else:
                poses = swimmer.step() if swimmer is not None else None
            scene.render(target, view, poses, lengths if poses is not None else None)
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
