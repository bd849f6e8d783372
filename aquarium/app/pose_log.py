"""The ``--record-poses`` log: every fish's pose at every simulated frame, written once as a
``poses.csv`` when the app exits (atomically, so an interrupted write leaves no file).

Columns beyond DESIGN.md's: ``fish`` (a fish's id for the whole session: ids are never reused
when fish are removed and added), ``segment_id``, ``label``, and ``target_x``, ``target_y``,
``target_z``, the control point the fish heads for (empty while it swims freely).
"""

from __future__ import annotations

import os

import numpy as np

from aquarium.pose import write_poses


class PoseLog:
    """Frames appended as arrays; :meth:`write` turns them into one poses.csv."""

    def __init__(self, fps: float):
        self.fps = float(fps)
        self._frames: list[int] = []
        self._fish: list[np.ndarray] = []
        self._poses: list[np.ndarray] = []
        self._segments: list[np.ndarray] = []
        self._labels: list[np.ndarray] = []
        self._targets: list[np.ndarray] = []

    def __len__(self) -> int:
        return len(self._frames)

    def append(
        self,
        frame: int,
        fish_ids: np.ndarray,
        poses: np.ndarray,
        segment_ids: np.ndarray,
        labels: np.ndarray,
        targets: np.ndarray,
    ) -> None:
        """One simulated frame: ids (K,), poses (K, 9) radians, segment ids (K,), labels (K,),
        targets (K, 3) metres with NaN rows for free fish. Everything is copied."""
        self._frames.append(int(frame))
        self._fish.append(np.array(fish_ids, dtype=np.int64))
        self._poses.append(np.array(poses, dtype=np.float64))
        self._segments.append(np.array(segment_ids, dtype=np.int64))
        self._labels.append(np.array(labels, dtype=object))
        self._targets.append(np.array(targets, dtype=np.float64))

    def write(self, path: str | os.PathLike) -> int:
        """Write the log to ``path``; returns the number of rows."""
        counts = [len(f) for f in self._fish]
        frame = np.repeat(np.asarray(self._frames, dtype=np.int64), counts)
        poses = np.concatenate(self._poses) if self._poses else np.zeros((0, 9))
        targets = np.concatenate(self._targets) if self._targets else np.zeros((0, 3))

        def cells(values: np.ndarray) -> np.ndarray:
            return np.array(["" if np.isnan(v) else f"{v:.6f}" for v in values], dtype=object)

        def joined(parts: list[np.ndarray], dtype) -> np.ndarray:
            return np.concatenate(parts) if parts else np.zeros(0, dtype=dtype)

        extra = {
            "fish": joined(self._fish, np.int64),
            "segment_id": joined(self._segments, np.int64),
            "label": joined(self._labels, object),
            "target_x": cells(targets[:, 0]),
            "target_y": cells(targets[:, 1]),
            "target_z": cells(targets[:, 2]),
        }
        write_poses(path, poses, fps=self.fps, frame=frame, extra=extra)
        return len(poses)
