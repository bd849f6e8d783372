"""Extracted poses against the truth, frame by frame (issue 8's accuracy figures).

:func:`frame_errors` pairs the two by frame index and gives each matched frame's errors;
:func:`evaluate` sums them up as flat keys, NaN-aware (a NaN pose counts as lost), like
SLEAP's evaluation: RMSE, median, 95th percentile and maximum of each error, the lost frames,
the head/tail flips, and the worst frames' indices to look at.

Errors of a matched frame:

- ``g_pct_L``: the distance between the extracted and the true G, in % of the body length L;
- ``heading_deg``, ``pitch_deg``: |ry| and |rz| differences, wrapped to [0, 180] degrees;
- ``bends_deg``: the root mean square of the four bend differences a0..a3.

A *flip* is a matched frame whose heading is more than :data:`FLIP_DEG` off the truth (the
head and tail swapped); its errors stay in the RMSE, so a flip is never hidden.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.pose import BENDS, POSITION, RY, RZ, wrap_angle

FLIP_DEG = 135.0
"""Heading errors beyond this are head/tail flips rather than poor headings."""

METRICS = ("g_pct_L", "heading_deg", "pitch_deg", "bends_deg")
TARGETS = {"g_pct_L": 1.0, "heading_deg": 2.0, "pitch_deg": 3.0, "bends_deg": 3.0}
"""Issue 8's accuracy targets (RMSE): the unit each frame's errors are weighed in for
ranking the worst frames."""

WORST = 10


@dataclass(frozen=True)
class FrameErrors:
    """Errors of the matched frames: ``frames`` (M,) int truth frame indices and, per frame,
    ``g_pct_L``, ``heading_deg``, ``pitch_deg`` (M,) and ``bends_deg`` (M, 4) (signed bend
    differences a0..a3, degrees); ``lost`` (U,) int, truth frames with no finite extracted
    pose."""

    frames: np.ndarray
    g_pct_L: np.ndarray
    heading_deg: np.ndarray
    pitch_deg: np.ndarray
    bends_deg: np.ndarray
    lost: np.ndarray

    def metric(self, name: str) -> np.ndarray:
        """Per-frame error (M,) of one of :data:`METRICS` (bends: RMS over the four)."""
        if name == "bends_deg":
            return np.sqrt(np.mean(self.bends_deg**2, axis=1))
        return getattr(self, name)


def frame_errors(
    truth_frames: np.ndarray,
    truth_poses: np.ndarray,
    frames: np.ndarray,
    poses: np.ndarray,
    body_length: float,
) -> FrameErrors:
    """Pair extracted ``poses`` (N, 9) radians at ``frames`` (N,) with ``truth_poses`` (T, 9)
    at ``truth_frames`` (T,). Extracted frames the truth lacks are ignored; a frame listed
    twice on either side raises ValueError."""
    truth_frames, frames = np.asarray(truth_frames), np.asarray(frames)
    truth_poses = np.asarray(truth_poses, dtype=np.float64).reshape(-1, 9)
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 9)
    for name, f in (("truth", truth_frames), ("extracted", frames)):
        if len(np.unique(f)) != len(f):
            raise ValueError(f"the {name} poses list a frame twice")
    if not body_length > 0:
        raise ValueError(f"body_length must be positive, got {body_length}")
    finite = np.all(np.isfinite(poses), axis=1)
    common, t_index, e_index = np.intersect1d(
        truth_frames, frames[finite], assume_unique=True, return_indices=True
    )
    truth, found = truth_poses[t_index], poses[finite][e_index]
    lost = np.setdiff1d(truth_frames, common)
    g = np.linalg.norm(found[:, POSITION] - truth[:, POSITION], axis=1) / body_length * 100.0

    def degrees(index) -> np.ndarray:
        return np.degrees(wrap_angle(found[:, index] - truth[:, index]))

    return FrameErrors(
        frames=common,
        g_pct_L=g,
        heading_deg=np.abs(degrees(RY)),
        pitch_deg=np.abs(degrees(RZ)),
        bends_deg=degrees(BENDS),
        lost=lost,
    )


def summarise(errors: FrameErrors, truth_count: int) -> dict:
    """Flat keys (see :func:`evaluate`) from per-frame errors."""
    out: dict = {
        "frames": int(truth_count),
        "matched": int(len(errors.frames)),
        "lost": int(len(errors.lost)),
        "lost.frame_idxs": errors.lost.tolist(),
    }
    flips = errors.heading_deg > FLIP_DEG
    out["flips"] = int(flips.sum())
    out["flips.frame_idxs"] = errors.frames[flips].tolist()
    for name in METRICS:
        values = errors.metric(name)
        squared = errors.bends_deg**2 if name == "bends_deg" else values**2
        if len(values):
            out[f"{name}.rmse"] = float(np.sqrt(np.mean(squared)))
            out[f"{name}.p50"] = float(np.percentile(values, 50))
            out[f"{name}.p95"] = float(np.percentile(values, 95))
            out[f"{name}.max"] = float(values.max())
        else:
            for stat in ("rmse", "p50", "p95", "max"):
                out[f"{name}.{stat}"] = float("nan")
    # Worst frames: the largest error relative to its target, worst first.
    if len(errors.frames):
        ratio = np.max([errors.metric(name) / TARGETS[name] for name in METRICS], axis=0)
        order = np.argsort(-ratio, kind="stable")[:WORST]
        out["worst.frame_idxs"] = errors.frames[order].tolist()
        out["worst.target_ratio"] = ratio[order].tolist()
    else:
        out["worst.frame_idxs"], out["worst.target_ratio"] = [], []
    return out


def evaluate(
    truth_frames: np.ndarray,
    truth_poses: np.ndarray,
    frames: np.ndarray,
    poses: np.ndarray,
    body_length: float,
) -> dict:
    """Compare extracted poses with the truth (arguments as :func:`frame_errors`).

    Returns flat keys: ``frames`` (truth frames), ``matched``, ``lost`` and
    ``lost.frame_idxs``, ``flips`` and ``flips.frame_idxs``; for each of :data:`METRICS`
    ``<metric>.rmse`` (bends: over all four bends of all frames), ``.p50``, ``.p95``, ``.max``
    (NaN with no matched frame); ``worst.frame_idxs`` (up to :data:`WORST` frames, worst
    first, by the largest error relative to :data:`TARGETS`) and ``worst.target_ratio``.
    """
    errors = frame_errors(truth_frames, truth_poses, frames, poses, body_length)
    return summarise(errors, len(np.asarray(truth_frames)))
