"""A two-view lab recording of known poses: ``top.mp4``, ``side.mp4``, ``calib.json`` and
``truth.csv`` in one folder (issue 8, "Ground truth").

The views are the calib.json views: the tank fitted into each image with a margin, the top
view mapping like :class:`~aquarium.views.OrthoView` "top" and the side view like "front";
the margins differ so the two scales differ, as two real cameras' do. ``truth.csv`` is the
input poses with ``frame`` the video frame index from 0 and ``time_s`` that frame's time.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from aquarium.errors import AquariumError
from aquarium.extract.calibration import Calibration, write_calibration
from aquarium.fileio import atomic_path
from aquarium.groundtruth.fish import Quads, TruthFish, fish_quads
from aquarium.groundtruth.lab import background, camera
from aquarium.groundtruth.raster import draw_quads
from aquarium.groundtruth.skin import quad_colours, random_skin
from aquarium.media import video_writer
from aquarium.pose import POSITION, PoseTrack, read_poses, track_by_fish, write_poses
from aquarium.tank import Tank
from aquarium.views import OrthoView

TOP_MARGIN = 1.05  # the tank fills 1/1.05 of the top image's tighter side
SIDE_MARGIN = 1.12
OUTPUTS = ("top.mp4", "side.mp4", "calib.json", "truth.csv")


@dataclass(frozen=True)
class Camera:
    """The lab's cameras: image ``size`` (width, height) of both views, sensor ``noise``
    (grey levels, sigma) and optical ``blur`` (pixels, sigma)."""

    size: tuple[int, int] = (640, 480)
    noise: float = 2.0
    blur: float = 0.7


@dataclass(frozen=True)
class Recording:
    """What a recording shows: ``poses`` (F, K, 9) radians, frame ``f`` of the video showing
    row ``f``; the tank; the two views; the fish; ``fps``."""

    poses: np.ndarray
    fps: float
    tank: Tank
    top: OrthoView
    side: OrthoView
    fish: TruthFish

    @staticmethod
    def of(poses: np.ndarray, fps: float, tank: Tank, size: tuple[int, int], fish: TruthFish):
        """A recording whose views fit ``tank`` into images of ``size``."""
        return Recording(
            poses=np.asarray(poses, dtype=np.float64),
            fps=float(fps),
            tank=tank,
            top=OrthoView.fit_tank("top", size, tank, margin=TOP_MARGIN),
            side=OrthoView.fit_tank("front", size, tank, margin=SIDE_MARGIN),
            fish=fish,
        )


def truth_poses(track: PoseTrack, tank: Tank, source: os.PathLike | str, frames: int | None):
    """Check ``track`` (read from ``source``) for a recording and return its poses (F, K, 9)
    and the rows of the track that it keeps (indices into the track, in file order).

    The frames must be consecutive (the video has no gaps) and every G inside the tank; the
    first ``frames`` frames are kept if given. Defects raise one-line :class:`AquariumError`.
    """
    poses = track_by_fish(track, source)
    order = np.unique(track.frame)
    gaps = np.flatnonzero(np.diff(order) != 1)
    if gaps.size:
        f = order[gaps[0]]
        raise AquariumError(
            f"{source}: frames must be consecutive; frame {f} is followed by {order[gaps[0] + 1]}"
        )
    count = len(order) if frames is None else min(frames, len(order))
    poses = poses[:count]
    outside = ~tank.contains(poses[..., POSITION])
    if outside.any():
        f, k = np.argwhere(outside)[0]
        g = ", ".join(f"{v:.3f}" for v in poses[f, k, POSITION])
        raise AquariumError(
            f"{source}: frame {order[f]}: G ({g}) m lies outside the tank "
            f"{tank.width:g} x {tank.height:g} x {tank.depth:g} m"
        )
    rows = np.flatnonzero(track.frame < order[0] + count)
    return poses, rows


def calibration(recording: Recording) -> Calibration:
    """The calib.json contents of ``recording``: its tank and its two views."""
    return Calibration(tank=recording.tank, top=recording.top, side=recording.side)


def check_folder(out: os.PathLike | str) -> tuple[Path, bool]:
    """Check that the recording can be written to folder ``out``; returns it and whether it
    has to be created (its parent must exist). One-line :class:`AquariumError` otherwise."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise AquariumError(f"{out}: exists and is not a folder")
    create = not out.exists()
    folder = out.parent if create else out
    if not folder.is_dir():
        raise AquariumError(f"{out}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise AquariumError(f"{out}: folder {folder} is not writable")
    return out, create


def write_recording(
    out: os.PathLike | str,
    recording: Recording,
    truth: Callable[[Path], None],
    *,
    camera_model: Camera,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> None:
    """Render ``recording`` into folder ``out``: top.mp4, side.mp4, calib.json and, through
    ``truth(path)``, truth.csv. All four appear together or none does (a folder created here
    is removed again on failure). ``seed`` fixes the skin, the lab's spots and the noise;
    ``progress(frames_done, frames)`` is called after each frame."""
    out, create = check_folder(out)
    if create:
        out.mkdir()
    try:
        _write(out, recording, truth, camera_model, seed, progress)
    except BaseException:
        if create:
            with contextlib.suppress(OSError):
                out.rmdir()
        raise


def _write(out: Path, recording: Recording, truth, camera_model: Camera, seed, progress) -> None:
    skin_rng, top_rng, side_rng, noise_rng = (
        np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(4)
    )
    frames, fish_count = recording.poses.shape[:2]
    skins = [random_skin(skin_rng) for _ in range(fish_count)]
    views = (recording.top, recording.side)
    empty = (
        background(recording.top, recording.tank, top_rng),
        background(recording.side, recording.tank, side_rng),
    )
    with contextlib.ExitStack() as stack:
        # Entered first, renamed into place last: a video that fails to close takes the text
        # files with it.
        calib_tmp = stack.enter_context(atomic_path(out / "calib.json"))
        truth_tmp = stack.enter_context(atomic_path(out / "truth.csv"))
        writers = [
            stack.enter_context(video_writer(out / name, view.size, recording.fps))
            for name, view in zip(OUTPUTS[:2], views, strict=True)
        ]
        write_calibration(calib_tmp, calibration(recording))
        truth(truth_tmp)
        for f in range(frames):
            for writer, image in zip(
                writers, render_frame(recording, f, skins, empty), strict=True
            ):
                writer.write(camera(image, noise_rng, camera_model.noise, camera_model.blur))
            if progress is not None:
                progress(f + 1, frames)


def render_frame(recording: Recording, frame: int, skins, empty) -> tuple[np.ndarray, ...]:
    """The noiseless top and side images (H, W, 3) float32 of video frame ``frame``."""
    parts, colours = [], []
    for k, (pose, skin) in enumerate(zip(recording.poses[frame], skins, strict=True)):
        quads = fish_quads(pose, recording.fish)
        parts.append(replace(quads, fish=np.full(len(quads.fish), k)))
        colours.append(quad_colours(quads, recording.fish, skin))
    quads, colours = Quads.concatenate(parts), np.concatenate(colours)
    images = []
    for view, base in zip((recording.top, recording.side), empty, strict=True):
        image = base.copy()
        draw_quads(image, view, quads, colours)
        images.append(image)
    return tuple(images)


def write_truth(path: Path, track: PoseTrack, rows: np.ndarray, fps: float) -> None:
    """truth.csv: the kept ``rows`` of ``track``, frames renumbered from 0, times frame/fps."""
    frame = track.frame[rows] - track.frame[rows].min()
    extra = {name: column[rows] for name, column in track.extra.items()}
    write_poses(path, track.poses[rows], fps=fps, frame=frame, extra=extra)


def record_poses(
    poses_path: os.PathLike | str,
    out: os.PathLike | str,
    *,
    tank: Tank,
    fish: TruthFish,
    camera_model: Camera,
    seed: int = 0,
    frames: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Recording:
    """Record the poses.csv at ``poses_path`` into folder ``out`` (see :func:`write_recording`).

    Every check (the poses, the folder) runs before anything is written. Returns what was
    recorded.
    """
    track = read_poses(poses_path)
    poses, rows = truth_poses(track, tank, poses_path, frames)
    try:
        # Times carry 6 decimals, so 1/median step is 30.0003 for 30 fps: round it back.
        fps = round(track.fps, 3)
    except AquariumError as err:
        raise AquariumError(f"{poses_path}: {err}") from None
    check_folder(out)
    recording = Recording.of(poses, fps, tank, camera_model.size, fish)
    write_recording(
        out,
        recording,
        lambda path: write_truth(path, track, rows, fps),
        camera_model=camera_model,
        seed=seed,
        progress=progress,
    )
    return recording
