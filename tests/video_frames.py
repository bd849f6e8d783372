"""Reading a written video back for tests: every frame, decoded by OpenCV."""

from __future__ import annotations

import cv2
import numpy as np


def decode_video(path) -> np.ndarray:
    """Every frame of the video at ``path`` as (F, H, W, 3) uint8 RGB (F may be 0)."""
    capture = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, bgr = capture.read()
        if not ok:
            break
        frames.append(bgr[..., ::-1])
    capture.release()
    return np.array(frames)
