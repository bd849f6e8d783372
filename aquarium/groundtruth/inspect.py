"""Pictures of chosen frames of a recording with the true and the extracted skeleton drawn on
both views: how a person sees where and why an extraction fails.

The skeleton is the pose's six joints (aquarium/body/skeleton.py), snout marked by a dot; the
truth in green, the extraction in red.
"""

from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np

from aquarium.body.skeleton import joint_positions
from aquarium.errors import AquariumError
from aquarium.media import write_png
from aquarium.views import OrthoView

TRUTH = (40, 200, 60)
FOUND = (230, 40, 40)
ZOOM = 3  # the pictures are enlarged so a pixel's error shows


def read_frame(path: os.PathLike | str, index: int) -> np.ndarray:
    """Frame ``index`` of the video at ``path`` as (H, W, 3) uint8 RGB."""
    capture = cv2.VideoCapture(str(path))
    try:
        capture.set(cv2.CAP_PROP_POS_FRAMES, index)
        ok, bgr = capture.read()
    finally:
        capture.release()
    if not ok:
        raise AquariumError(f"{path}: cannot read frame {index}")
    return np.ascontiguousarray(bgr[..., ::-1])


def draw_skeleton(
    image: np.ndarray,
    view: OrthoView,
    pose: np.ndarray,
    length: float,
    colour: tuple[int, int, int],
    origin: np.ndarray,
    zoom: int,
) -> None:
    """Draw the joints of ``pose`` (9,) radians into ``image`` (H, W, 3) uint8, in place;
    ``image`` shows ``view`` from pixel ``origin`` (col, row) on, enlarged ``zoom`` times."""
    if not np.all(np.isfinite(pose)):
        return
    # An image point x lands at (x - origin) * zoom; OpenCV centres its pixel i at i.
    points = (view.project(joint_positions(pose[None], length)[0]) - origin) * zoom - 0.5
    fixed = np.round(points * 16).astype(np.int32)
    cv2.polylines(image, [fixed], False, colour, 1, cv2.LINE_AA, shift=4)
    cv2.circle(image, tuple(int(v) for v in fixed[0]), 3 * 16, colour, -1, cv2.LINE_AA, shift=4)


def crop_around(image: np.ndarray, centre: np.ndarray, half: int) -> tuple[np.ndarray, np.ndarray]:
    """The square of ``image`` within ``half`` pixels of ``centre`` (col, row), padded with
    black where it leaves the image, and its top-left corner (col, row) in the image."""
    h, w = image.shape[:2]
    c0, r0 = (np.floor(centre) - half).astype(int)
    padded = np.zeros((2 * half, 2 * half, 3), np.uint8)
    src = image[
        max(r0, 0) : max(min(r0 + 2 * half, h), 0), max(c0, 0) : max(min(c0 + 2 * half, w), 0)
    ]
    padded[max(-r0, 0) : max(-r0, 0) + src.shape[0], max(-c0, 0) : max(-c0, 0) + src.shape[1]] = src
    return padded, np.array([c0, r0], dtype=np.float64)


def write_frames(
    recording: Path,
    out: Path,
    views: dict[str, OrthoView],
    truth: dict[int, np.ndarray],
    found: dict[int, np.ndarray],
    frames: list[int],
    length: float,
    prefix: str,
    found_length: float | None = None,
) -> list[Path]:
    """For each of ``frames`` write ``out/PREFIX-FRAME.png``: the top and the side view of the
    recording in folder ``recording``, cropped around the true fish's middle and enlarged,
    side by side, with the true pose (``truth``: frame -> (9,)) and the extracted one
    (``found``; a frame may be missing) drawn. ``length`` is the true body length,
    ``found_length`` the one the extraction measured (default ``length``). Returns the paths
    written."""
    written = []
    for frame in frames:
        panels = []
        for name in ("top", "side"):
            view = views[name]
            image = read_frame(recording / f"{name}.mp4", frame)
            half = int(np.ceil(0.8 * length * view.pixels_per_metre)) + 8
            middle = joint_positions(truth[frame][None], length)[0].mean(axis=0)
            image, origin = crop_around(image, view.project(middle), half)
            image = cv2.resize(image, None, fx=ZOOM, fy=ZOOM, interpolation=cv2.INTER_NEAREST)
            draw_skeleton(image, view, truth[frame], length, TRUTH, origin, ZOOM)
            if frame in found:
                draw_skeleton(
                    image, view, found[frame], found_length or length, FOUND, origin, ZOOM
                )
            panels.append(image)
        height = max(p.shape[0] for p in panels)
        panels = [np.pad(p, ((0, height - p.shape[0]), (0, 0), (0, 0))) for p in panels]
        path = out / f"{prefix}-{frame:05d}.png"
        write_png(path, np.hstack(panels))
        written.append(path)
    return written
