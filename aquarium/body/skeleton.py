"""Skeleton kinematics (paper 3.3.1, DESIGN.md): six joints, five links, four bend angles.

The body length ``L`` is divided into 7 equal parts; the joints sit at 0, 2, 3, 4, 5 and 7
sevenths from the snout. Links: head 0–2 (rigid), 2–3, 3–4, 4–5 and tail 5–7. G is joint 2.

In the fish frame (G at the origin, facing +x, y up, no roll) the snout is at (+2L/7, 0, 0) and
link ``k`` (k = 1..4, leaving joint 2 towards the tail) points along
``R_y(-θ_k) @ (-1, 0, 0)`` with ``θ_k = a0 + … + a_{k-1}``: positive bends move the tail
towards -z, the fish's left. World = G + body_rotation(ry, rz) @ local.
"""

from __future__ import annotations

import numpy as np

from aquarium.pose import BENDS, POSITION, RY, RZ, body_rotation

# Joint stations in fractions of L from the snout: joints 0, 2, 3, 4, 5, 7.
JOINT_STATIONS = np.array([0, 2, 3, 4, 5, 7], dtype=np.float64) / 7.0
G_STATION = 2.0 / 7.0
# Link k runs from JOINT_STATIONS[k] to JOINT_STATIONS[k + 1]; link 0 is the rigid head.
N_LINKS = 5


def link_angles(poses: np.ndarray) -> np.ndarray:
    """Cumulative bend of each link (K, 5), radians: 0 for the head, then a0, a0+a1, …"""
    poses = np.asarray(poses, dtype=np.float64)
    bends = poses[..., BENDS]
    zero = np.zeros(bends.shape[:-1] + (1,))
    return np.concatenate([zero, np.cumsum(bends, axis=-1)], axis=-1)


def link_directions(angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors of each link in the fish frame for link angles (..., 5).

    Returns ``tail`` (..., 5, 3), pointing from the snout end of the link towards the tail, and
    ``left`` (..., 5, 3), the fish's left side across it (``-z`` for a straight fish). With
    ``up = +y`` they form the ring frame: ``cross(tail, up) = left``.
    """
    c, s = np.cos(angles), np.sin(angles)
    zero = np.zeros_like(c)
    tail = np.stack([-c, zero, -s], axis=-1)  # R_y(-θ) @ (-1, 0, 0)
    left = np.stack([s, zero, -c], axis=-1)  # R_y(-θ) @ (0, 0, -1)
    return tail, left


def local_joints(poses: np.ndarray, length: np.ndarray | float) -> np.ndarray:
    """Joint positions (K, 6, 3) in the fish frame (G at the origin), metres.

    ``length`` is a scalar or (K,) body lengths L.
    """
    poses = np.atleast_2d(np.asarray(poses, dtype=np.float64))
    length = np.broadcast_to(np.asarray(length, dtype=np.float64), poses.shape[:1])
    tail, _ = link_directions(link_angles(poses))
    spans = np.diff(JOINT_STATIONS)[1:]  # links 1..4: 1/7, 1/7, 1/7, 2/7
    steps = tail[:, 1:, :] * (spans[None, :, None] * length[:, None, None])
    joints = np.zeros((len(poses), 6, 3))
    joints[:, 0, 0] = G_STATION * length
    joints[:, 2:, :] = np.cumsum(steps, axis=1)
    return joints


def to_world(poses: np.ndarray, local: np.ndarray) -> np.ndarray:
    """Fish-frame points (K, M, 3) -> world points (K, M, 3): G + body_rotation(ry, rz) @ p."""
    poses = np.atleast_2d(np.asarray(poses, dtype=np.float64))
    rotation = body_rotation(poses[:, RY], poses[:, RZ])  # (K, 3, 3)
    return np.matmul(local, np.swapaxes(rotation, 1, 2)) + poses[:, None, POSITION]


def joint_positions(poses: np.ndarray, length: np.ndarray | float) -> np.ndarray:
    """World positions (K, 6, 3), metres, of joints 0, 2, 3, 4, 5, 7 for poses (K, 9).

    ``length`` is the body length L (m), a scalar or (K,).
    """
    return to_world(poses, local_joints(poses, length))
