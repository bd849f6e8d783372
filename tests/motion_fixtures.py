"""Motion fixtures of the tests and benchmarks: a hand-constructed segment library and fixed
control-point sets inside the default tank.

:func:`constructed_library` integrates kinematic recipes: each segment integrates a speed profile
and a heading profile into a G trajectory in the local frame of its first pose (paper 4.1.4), with
the body straight at both ends (basic postures) and an undulation in between whose amplitude
follows the thrust or the turn. It is not captured motion; it exists so that the graph, the
scheduler and steering can be exercised on a library with known glides, accelerations, left and
right turns and depth changes, every turn able to follow itself.

Benchmarks import this module from ``tests/`` (see ``benchmarks/scheduler.py``).
"""

from __future__ import annotations

import numpy as np

from aquarium.motion.library import Segment, SegmentLibrary
from aquarium.motion.segmentation import horizontal_speed
from aquarium.pose import A0, GX, GY, GZ, POSITION, RY, RZ

FPS = 30.0
BODY_LENGTH_M = 0.1
# Bin edges in m/s: slow / cruising / fast for a 0.1 m fish (0.5-3 body lengths per second).
SPEED_BINS = np.array([0.0, 0.1, 0.18, 0.3])


def _smoothstep(u: np.ndarray) -> np.ndarray:
    """0 -> 1 with zero slope at both ends (u in [0, 1])."""
    return u * u * (3.0 - 2.0 * u)


def segment_poses(
    n_frames: int,
    v_begin: float,
    v_end: float,
    turn_rad: float = 0.0,
    climb_rad: float = 0.0,
    fps: float = FPS,
    undulation_rad: float = 0.25,
) -> np.ndarray:
    """Poses (n_frames, 9), radians, of one segment in the local frame of its first pose.

    Parameters
    ----------
    n_frames : number of frames (>= 2).
    v_begin, v_end : speed of G along its path at the first and last frame (m/s).
    turn_rad : total change of heading ``ry`` (positive: a left turn).
    climb_rad : peak pitch ``rz`` in the middle of the segment (positive: nose up, G rises);
        the pitch is zero at both ends.
    undulation_rad : peak bend of each joint; zero gives a glide with a straight body.
    """
    u = np.linspace(0.0, 1.0, n_frames)
    speed = v_begin + (v_end - v_begin) * _smoothstep(u)
    heading = turn_rad * _smoothstep(u)
    pitch = climb_rad * np.sin(np.pi * u)
    step = speed / fps
    direction = np.stack(
        [np.cos(heading) * np.cos(pitch), np.sin(pitch), -np.sin(heading) * np.cos(pitch)], -1
    )
    # Trapezoidal integration of velocity: G at frame i is the path travelled up to i.
    velocity = step[:, None] * direction
    travelled = np.cumsum(0.5 * (velocity[1:] + velocity[:-1]), axis=0)
    position = np.concatenate([np.zeros((1, 3)), travelled])
    poses = np.zeros((n_frames, 9))
    poses[:, GX], poses[:, GY], poses[:, GZ] = position.T
    poses[:, RY] = heading
    poses[:, RZ] = pitch
    # A travelling wave (one and a half tail beats), vanishing at both ends so that the first and
    # last frames are basic postures; a turn adds a bend towards the turn side.
    envelope = np.sin(np.pi * u)
    joint = np.arange(4)
    wave = np.sin(2 * np.pi * (1.5 * u[:, None] - 0.2 * joint[None, :]))
    poses[:, A0:] = envelope[:, None] * (
        undulation_rad * wave * (0.4 + 0.2 * joint) + 0.15 * turn_rad * (1.0 - 0.15 * joint)
    )
    return poses


def constructed_library(
    turns_deg: tuple[float, ...] = (20.0, 40.0, 60.0),
    climbs_deg: tuple[float, ...] = (-25.0, 25.0),
) -> SegmentLibrary:
    """A library with glides, accelerations, left/right turns and depth changes in 3 speed bins.

    Every speed bin has segments that start in it and end in each neighbouring bin, so the graph
    is strongly connected; a turn of each size in ``turns_deg`` (degrees) exists both ways at
    each bin, and every bin has a rising and a sinking glide (``climbs_deg``).
    """
    mid = 0.5 * (SPEED_BINS[:-1] + SPEED_BINS[1:])
    recipes: list[tuple[str, int, float, float, float, float, float]] = []
    # (label, frames, v_begin, v_end, turn_deg, climb_deg, undulation)
    for b, v in enumerate(mid):
        recipes.append(("acceleration", 30, v, v * 1.05, 0.0, 0.0, 0.22))
        if b + 1 < len(mid):
            recipes.append(("acceleration", 36, v, mid[b + 1], 0.0, 0.0, 0.3))
        if b > 0:
            recipes.append(("deceleration", 40, v, mid[b - 1], 0.0, 0.0, 0.0))
        recipes.append(("deceleration", 24, v, v * 0.95, 0.0, 0.0, 0.0))
        for climb in climbs_deg:
            recipes.append(("deceleration", 30, v, v * 0.97, 0.0, climb, 0.0))
        for turn in turns_deg:
            frames = int(round(20 + turn / 2))
            for sign, label in ((1.0, "left_turn"), (-1.0, "right_turn")):
                recipes.append((label, frames, v, v * 0.97, sign * turn, 0.0, 0.2))
    segments = []
    for i, (label, frames, v0, v1, turn, climb, undulation) in enumerate(recipes):
        poses = segment_poses(
            frames, v0, v1, np.radians(turn), np.radians(climb), undulation_rad=undulation
        )
        # The speeds segmentation would measure: one-sided differences at the two ends.
        speed = horizontal_speed(poses[:, POSITION], FPS)
        v_begin, v_end = float(speed[0]), float(speed[-1])
        segments.append(
            Segment(
                id=i,
                label=label,
                source_file="constructed",
                first_frame=1000 * i,
                last_frame=1000 * i + frames - 1,
                v_begin=v_begin,
                v_end=v_end,
                poses=poses,
            )
        )
    return SegmentLibrary(
        fps=FPS, body_length_m=BODY_LENGTH_M, speed_bins=SPEED_BINS.copy(), segments=segments
    )


# Fixed control-point sets inside the default tank, shared by the steering tests and benchmark.
START = np.array([0.0, 0.2, 0.0])
CONTROL_SETS = (
    np.array([[0.3, 0.2, 0.1], [-0.3, 0.15, -0.1], [0.0, 0.25, 0.15], [0.35, 0.2, -0.15]]),
    np.array([[-0.35, 0.25, 0.15], [0.35, 0.25, 0.15], [0.0, 0.15, -0.15]]),
    np.array([[0.1, 0.2, 0.0], [-0.1, 0.2, 0.0], [0.2, 0.22, 0.1], [-0.2, 0.15, -0.1]]),
)


def frames_to_visit(scheduler, points, planner, radius=0.05, limit=20000) -> int:
    """Frames a one-fish scheduler takes to reach every point in order (``limit`` if not)."""
    scheduler.set_control_points(points, radius, planner)
    n = 0
    while scheduler.target[0] >= 0 and n < limit:
        scheduler.advance()
        n += 1
    return n


def queue_random_points(scheduler, seed: int = 12, per_fish: int = 3) -> None:
    """Queue ``per_fish`` seeded random points inside each fish's swimmable box: the same
    points for every scheduler of as many fish (a generator made once would give a second run
    other points)."""
    rng = np.random.default_rng(seed)
    for fish in range(scheduler.n_fish):
        for point in rng.uniform(scheduler.lower[fish], scheduler.upper[fish], (per_fish, 3)):
            scheduler.queue_point(fish, point)
