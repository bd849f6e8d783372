"""The 9-parameter fish pose (paper 3.2.2) and the ``poses.csv`` file that carries it.

A pose array has shape ``(N, 9)``, float64, in the order ``gx, gy, gz, ry, rz, a0, a1, a2, a3``:
G, the centre of gravity at the base of the head (m, world frame, y up); ``ry`` the heading about
+y (0 faces +x, positive turns to the fish's left, towards -z); ``rz`` the pitch about the fish's
own z axis (positive nose up); ``a0..a3`` the bend angles at joints 2..5 (positive bends the tail
towards the fish's left). Angles are radians in code and degrees in files.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field

import numpy as np

from aquarium.errors import AquariumError
from aquarium.fileio import atomic_text

PARAMS = ("gx", "gy", "gz", "ry", "rz", "a0", "a1", "a2", "a3")
GX, GY, GZ, RY, RZ, A0, A1, A2, A3 = range(9)
POSITION = slice(GX, GZ + 1)
BENDS = slice(A0, A3 + 1)
ANGLES = slice(RY, A3 + 1)

FILE_COLUMNS = ("gx", "gy", "gz", "ry_deg", "rz_deg", "a0_deg", "a1_deg", "a2_deg", "a3_deg")
HEADER = ("frame", "time_s", *FILE_COLUMNS)


def to_file_units(poses: np.ndarray) -> np.ndarray:
    """Copy of ``poses`` (..., 9) with the angles in degrees, as files carry them."""
    out = np.array(poses, dtype=np.float64, copy=True)
    out[..., ANGLES] = np.degrees(out[..., ANGLES])
    return out


def from_file_units(values: np.ndarray) -> np.ndarray:
    """Copy of file values (..., 9) with the angles converted from degrees to radians."""
    out = np.array(values, dtype=np.float64, copy=True)
    out[..., ANGLES] = np.radians(out[..., ANGLES])
    return out


def rotation_y(angle: np.ndarray | float) -> np.ndarray:
    """Rotation matrices about +y, shape ``(..., 3, 3)``; +angle turns +x towards -z."""
    c, s = np.cos(angle), np.sin(angle)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([c, zero, s], -1), np.stack([zero, one, zero], -1), np.stack([-s, zero, c], -1)],
        -2,
    )


def rotate_y(points: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """``rotation_y(h) @ p`` for points (..., 3) given cos h and sin h broadcastable to (...):
    the same rotation applied without building matrices (what the scheduler places every
    frame's G and capsules with)."""
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    rx, rz = cos * x + sin * z, cos * z - sin * x
    return np.stack([rx, np.broadcast_to(y, rx.shape), rz], axis=-1)


def rotation_z(angle: np.ndarray | float) -> np.ndarray:
    """Rotation matrices about +z, shape ``(..., 3, 3)``; +angle turns +x towards +y."""
    c, s = np.cos(angle), np.sin(angle)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([c, -s, zero], -1), np.stack([s, c, zero], -1), np.stack([zero, zero, one], -1)],
        -2,
    )


def body_rotation(ry: np.ndarray | float, rz: np.ndarray | float) -> np.ndarray:
    """Fish-to-world rotations ``(..., 3, 3)``: pitch about the fish's z, then heading about y."""
    return rotation_y(ry) @ rotation_z(rz)


def wrap_angle(angle: np.ndarray | float) -> np.ndarray:
    """Angles wrapped into [-pi, pi)."""
    return (np.asarray(angle) + math.pi) % (2 * math.pi) - math.pi


@dataclass
class PoseTrack:
    """A pose sequence as read from or written to ``poses.csv``.

    Attributes
    ----------
    poses : (N, 9) float64, radians inside.
    time_s : (N,) float64, seconds.
    frame : (N,) int64, frame numbers.
    extra : columns after the pose columns, name -> (N,) array of str, in file order.
    """

    poses: np.ndarray
    time_s: np.ndarray
    frame: np.ndarray
    extra: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def fps(self) -> float:
        """Frame rate from the median time step (frames per second)."""
        steps = np.diff(self.time_s)
        steps = steps[steps > 0]
        if steps.size == 0:
            raise AquariumError("pose track has fewer than two distinct times: no frame rate")
        return float(1.0 / np.median(steps))


def _fail(path: os.PathLike | str, message: str) -> AquariumError:
    return AquariumError(f"{path}: {message}")


def read_poses(path: os.PathLike | str) -> PoseTrack:
    """Read ``poses.csv``; any defect raises :class:`AquariumError` naming the file and line."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except FileNotFoundError:
        raise _fail(path, "no such file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise _fail(path, f"cannot read ({err.__class__.__name__}: {err})") from None
    if not rows:
        raise _fail(path, "empty file (no header)")
    header = [name.strip() for name in rows[0]]
    missing = [name for name in HEADER if name not in header]
    if missing:
        raise _fail(path, f"missing column(s) {', '.join(missing)}")
    body = [row for row in rows[1:] if any(cell.strip() for cell in row)]
    if not body:
        raise _fail(path, "no rows after the header")
    index = {name: header.index(name) for name in header}
    numeric = [index[name] for name in HEADER]
    values = np.empty((len(body), len(HEADER)), dtype=np.float64)
    for r, row in enumerate(body):
        if len(row) != len(header):
            raise _fail(path, f"line {r + 2}: {len(row)} fields, the header has {len(header)}")
        for c, col in enumerate(numeric):
            try:
                values[r, c] = float(row[col])
            except ValueError:
                raise _fail(
                    path, f"line {r + 2}: column {HEADER[c]} is not a number: {row[col]!r}"
                ) from None
    bad = ~np.isfinite(values)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise _fail(path, f"line {r + 2}: column {HEADER[c]} is {body[r][numeric[c]].strip()}")
    if not np.all(values[:, 0] == np.round(values[:, 0])):
        raise _fail(path, "column frame must hold whole numbers")
    extra_names = [name for name in header if name not in HEADER]
    extra = {name: np.array([row[index[name]] for row in body]) for name in extra_names}
    return PoseTrack(
        poses=from_file_units(values[:, 2:]),
        time_s=values[:, 1].copy(),
        frame=values[:, 0].astype(np.int64),
        extra=extra,
    )


def write_poses(
    path: os.PathLike | str,
    poses: np.ndarray,
    *,
    fps: float | None = None,
    time_s: np.ndarray | None = None,
    frame: np.ndarray | None = None,
    extra: dict[str, np.ndarray] | None = None,
) -> None:
    """Write ``poses`` (N, 9), radians, to ``path`` as ``poses.csv`` (atomically).

    Give either ``fps`` (times are ``frame / fps``) or ``time_s`` (N,). ``frame`` defaults to
    ``0..N-1``. ``extra`` columns (name -> (N,) values) are appended in the given order.
    """
    poses = np.asarray(poses, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] != 9:
        raise ValueError(f"poses must have shape (N, 9), got {poses.shape}")
    n = len(poses)
    frame = np.arange(n) if frame is None else np.asarray(frame)
    if time_s is None:
        if fps is None:
            raise ValueError("write_poses needs fps or time_s")
        time_s = frame / float(fps)
    extra = extra or {}
    for name, column in extra.items():
        if len(column) != n:
            raise ValueError(f"extra column {name} has {len(column)} values, poses have {n}")
    values = to_file_units(poses)
    with atomic_text(path) as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow([*HEADER, *extra])
        for i in range(n):
            writer.writerow(
                [
                    int(frame[i]),
                    f"{time_s[i]:.6f}",
                    *(f"{v:.6f}" for v in values[i, :3]),
                    *(f"{v:.4f}" for v in values[i, 3:]),
                    *(column[i] for column in extra.values()),
                ]
            )


def track_by_fish(track: PoseTrack, source: os.PathLike | str = "poses") -> np.ndarray:
    """The poses of a track as ``(F, K, 9)`` radians: F frames in frame order, K fish.

    A track without a ``fish`` column holds one fish. With one (as ``aquarium swim``,
    ``aquarium synth`` and the window's pose log write), a frame holds each fish at most once;
    a fish absent from a frame (it joined later or left earlier, as fish added and removed in
    the window do) has NaN rows there. ``source`` names the file in the one-line error.
    """
    if "fish" not in track.extra:
        order = np.argsort(track.frame, kind="stable")
        if np.any(np.diff(track.frame[order]) == 0):
            raise _fail(source, "a frame appears twice and there is no fish column")
        return track.poses[order][:, None, :]
    try:
        fish = track.extra["fish"].astype(np.int64)
    except ValueError:
        raise _fail(source, "column fish must hold whole numbers") from None
    frames, frame_index = np.unique(track.frame, return_inverse=True)
    ids, fish_index = np.unique(fish, return_inverse=True)
    out = np.full((len(frames), len(ids), 9), np.nan)
    seen = np.zeros((len(frames), len(ids)), dtype=np.int64)
    np.add.at(seen, (frame_index, fish_index), 1)
    if np.any(seen > 1):
        f, k = np.argwhere(seen > 1)[0]
        raise _fail(
            source, f"frame {frames[f]} holds fish {ids[k]} {seen[f, k]} times (expected once)"
        )
    out[frame_index, fish_index] = track.poses
    return out
