"""The check video: both views side by side, the fitted model's outline and skeleton drawn on
the footage, with the frame number and the score, so a user can judge a fit by eye."""

from __future__ import annotations

from collections.abc import Iterator

import cv2
import numpy as np

from aquarium.body.net import BodyNet
from aquarium.body.shape import FishShape
from aquarium.body.silhouette import BodyOutline
from aquarium.body.skeleton import joint_positions
from aquarium.views import OrthoView

OUTLINE_BGR = (40, 220, 40)
SKELETON_BGR = (30, 30, 230)
LOST_BGR = (0, 160, 255)
SHIFT = 4  # cv2 fixed-point bits for sub-pixel drawing


def _fixed(points: np.ndarray) -> np.ndarray:
    # OrthoView puts pixel centres at +0.5, cv2 at integers.
    return np.round((points - 0.5) * (1 << SHIFT)).astype(np.int32)


def draw_fit(
    image: np.ndarray,
    view: OrthoView,
    outline: BodyOutline,
    shape: FishShape,
    pose: np.ndarray | None,
) -> np.ndarray:
    """A BGR copy (h, w, 3) uint8 of greyscale ``image`` (h, w) with the body outline and the
    skeleton (joints and links) of ``pose`` (9,) drawn on it (nothing for None)."""
    out = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    if pose is None:
        return out
    polygon = outline.polygons(pose[None], view, np.array([shape.length]))[0]
    cv2.polylines(out, [_fixed(polygon)], True, OUTLINE_BGR, 1, cv2.LINE_AA, SHIFT)
    joints = view.project(joint_positions(pose[None], shape.length)[0])
    cv2.polylines(out, [_fixed(joints)], False, SKELETON_BGR, 1, cv2.LINE_AA, SHIFT)
    for joint in _fixed(joints):
        cv2.circle(out, tuple(int(v) for v in joint), 2 << SHIFT, SKELETON_BGR, -1, cv2.LINE_AA,
                   SHIFT)
    return out


def overlay_frames(
    frames: Iterator[tuple[int, list[np.ndarray]]],
    views: list[OrthoView],
    shape: FishShape,
    fitted: dict[int, tuple[np.ndarray, float]],
) -> Iterator[np.ndarray]:
    """RGB frames (H, W1 + W2, 3) uint8 of the views side by side (a shorter view padded
    below), for ``frames`` yielding (frame index, [greyscale image per view]); ``fitted``
    maps a frame index to its (pose (9,), score)."""
    outline = BodyOutline(BodyNet(shape))
    height = max(v.size[1] for v in views)
    for index, images in frames:
        pose, quality = fitted.get(index, (None, None))
        panels = []
        for view, image in zip(views, images, strict=True):
            panel = draw_fit(image, view, outline, shape, pose)
            pad = height - panel.shape[0]
            panels.append(np.pad(panel, ((0, pad), (0, 0), (0, 0))))
        canvas = np.concatenate(panels, axis=1)
        label = f"frame {index}  " + ("lost" if pose is None else f"score {quality:.3f}")
        colour = LOST_BGR if pose is None else (255, 255, 255)
        cv2.putText(canvas, label, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 3,
                    cv2.LINE_AA)
        cv2.putText(canvas, label, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                    cv2.LINE_AA)
        yield np.ascontiguousarray(canvas[..., ::-1])
