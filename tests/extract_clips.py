"""Test clips made from the extractor's OWN body model (not independent ground truth): the
mesh silhouette of ``FishModel`` (fins included) drawn dark on a lit background with a
gradient and sensor noise, written as H.264 like a camera's file. They check the pipeline's
plumbing and geometry; accuracy against a different fish model is the ground-truth
generator's job (benchmarks/extract.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aquarium.body import FishModel
from aquarium.body.shape import FishShape
from aquarium.extract.calibration import Calibration, write_calibration
from aquarium.media import video_writer
from aquarium.tank import Tank
from aquarium.views import OrthoView

TANK = Tank(0.4, 0.3, 0.3)
SIZE = (400, 300)
PPM = 900.0  # a 0.1 m fish is 90 pixels long


def calibration(side: bool = True) -> Calibration:
    return Calibration(
        TANK,
        OrthoView("top", SIZE, (0.0, 0.0), PPM),
        OrthoView("front", SIZE, (0.0, TANK.height / 2), PPM) if side else None,
    )


def model(length: float = 0.1) -> FishModel:
    return FishModel(FishShape(length=length))


def frame_image(mask: np.ndarray, rng: np.random.Generator, contrast: float = 70.0):
    """A lit background (gradient, two static marks) with the fish darker, plus noise."""
    h, w = mask.shape
    background = 170 + 40 * np.linspace(0, 1, w)[None, :] * np.ones((h, 1))
    background[20:26, 30:60] -= 35  # marks on the glass: static, the background keeps them
    background[h - 40 : h - 30, w - 50 : w - 44] -= 35
    image = background - contrast * (mask > 0) + rng.normal(0, 2.0, (h, w))
    return np.clip(image, 0, 255).astype(np.uint8)


def swim_poses(n: int, length: float = 0.1, glide: int = 0) -> np.ndarray:
    """A fish crossing the tank at 3 body lengths per second (30 fps), beating its tail (a
    travelling wave, 8 frames a period), slowly turning and climbing; straight for the first
    and last ``glide`` frames."""
    t = np.arange(n)
    poses = np.zeros((n, 9))
    speed = 3.0 * length / 30  # fast enough to leave the median background in a second
    heading = 0.25 + 0.004 * t
    poses[:, 3] = heading
    poses[:, 0] = -0.13 + np.cumsum(speed * np.cos(heading))
    poses[:, 2] = 0.03 - np.cumsum(speed * np.sin(heading))
    poses[:, 1] = 0.12 + 0.0004 * t
    poses[:, 4] = np.radians(8.0)
    phase = 2 * np.pi * t / 8.0
    beating = (t >= glide) & (t < n - glide)
    for k in range(4):
        poses[:, 5 + k] = np.radians(6.0 + 3.0 * k) * np.sin(phase - 0.8 * k) * beating
    return poses


def write_video(path: Path, view: OrthoView, poses: np.ndarray, fish: FishModel | None,
                fps: float = 30.0, seed: int = 0) -> None:
    """One view of ``poses`` (N, 9) as an H.264 file (no fish at all for ``fish`` None)."""
    rng = np.random.default_rng(seed)
    with video_writer(path, view.size, fps) as writer:
        for pose in poses:
            mask = fish.silhouette(pose, view) if fish is not None else np.zeros(view.size[::-1])
            writer.write(np.repeat(frame_image(mask, rng)[..., None], 3, axis=2))


def write_clip(folder: Path, poses: np.ndarray, fish: FishModel, seed: int = 0) -> dict:
    """top.mp4, side.mp4 and calib.json of ``poses`` (N, 9) in ``folder``; their paths."""
    calib = calibration()
    paths = {"top": folder / "top.mp4", "side": folder / "side.mp4", "calib": folder / "calib.json"}
    for which, view in (("top", calib.top), ("side", calib.side)):
        write_video(paths[which], view, poses, fish, seed=seed)
    write_calibration(paths["calib"], calib)
    return paths
