"""Reading the input videos: one facade over OpenCV's capture that fails with one line.

Frames come out as greyscale uint8 (h, w): the extractor matches shapes, not colours.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np

from aquarium.errors import AquariumError


class VideoReader:
    """A video file opened for reading; a missing or undecodable file raises one-line
    :class:`AquariumError` in the constructor.

    Attributes
    ----------
    path : the file.
    fps : frames per second from the container.
    size : (width, height) pixels.
    n_frames : frame count from the container's header (checked: see :meth:`frames`).
    """

    def __init__(self, path: os.PathLike | str):
        self.path = Path(path)
        if not self.path.exists():
            raise AquariumError(f"{path}: no such file")
        if self.path.is_dir():
            raise AquariumError(f"{path}: is a folder, not a video")
        capture = cv2.VideoCapture(str(self.path))
        ok, first = capture.read() if capture.isOpened() else (False, None)
        if not ok or first is None:
            capture.release()
            raise AquariumError(f"{path}: not a video OpenCV can read")
        self.fps = float(capture.get(cv2.CAP_PROP_FPS))
        if not self.fps > 0:
            capture.release()
            raise AquariumError(f"{path}: the video has no frame rate")
        self.size = (first.shape[1], first.shape[0])
        self.n_frames = int(capture.get(cv2.CAP_PROP_FRAME_COUNT))
        capture.release()

    def frames(self, start: int = 0, count: int | None = None) -> Iterator[np.ndarray]:
        """Greyscale frames (h, w) uint8 from frame ``start`` on, at most ``count``; seeks once,
        then reads in order, and stops at the real end (header counts can be wrong)."""
        capture = cv2.VideoCapture(str(self.path))
        try:
            if start:
                capture.set(cv2.CAP_PROP_POS_FRAMES, start)
            index = 0
            while count is None or index < count:
                ok, frame = capture.read()
                if not ok:
                    return
                yield cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
                index += 1
        finally:
            capture.release()

    def sample(self, start: int, count: int, samples: int) -> np.ndarray:
        """About ``samples`` greyscale frames (n, h, w) uint8 spread evenly over
        ``[start, start + count)``, read in one pass."""
        step = max(1, count // max(samples, 1))
        capture = cv2.VideoCapture(str(self.path))
        chosen = []
        try:
            if start:
                capture.set(cv2.CAP_PROP_POS_FRAMES, start)
            for index in range(count):
                if index % step:
                    if not capture.grab():
                        break
                    continue
                ok, frame = capture.read()
                if not ok:
                    break
                chosen.append(cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY))
        finally:
            capture.release()
        if not chosen:
            raise AquariumError(f"{self.path}: no frames from frame {start} on")
        return np.stack(chosen)
