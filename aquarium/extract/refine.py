"""``--method fit``: all free pose parameters refined together by least squares on the
distance-image residuals of :mod:`aquarium.extract.evaluation` (scipy ``least_squares``,
trust region, a soft-L1 loss so that fins and mask defects do not dominate).

The Jacobian is a forward difference whose perturbed poses are evaluated as one batch, so an
iteration costs one vectorised outline evaluation, not one per parameter.
"""

from __future__ import annotations

import numpy as np
import scipy.optimize

from aquarium.body.silhouette import BodyOutline
from aquarium.extract.evaluation import ViewData, residuals
from aquarium.pose import A0, GX, GZ, RZ

ROBUST_SCALE_PX = 1.0  # residuals beyond about a pixel count linearly (fins, mask defects)
STEP = 0.05  # forward-difference step in scaled units (about a twentieth of a pixel)
MAX_EVALUATIONS = 25
FTOL = 1e-4  # relative cost change that ends the fit
# Residual pixels per radian of bend (see refine_pose): a 10° bend costs 5 px, against some
# 100 outline residuals of about a pixel each, so a seen bend is kept. On ground truth bends
# RMSE 1.4° at 5 px/rad, 0.9° at 15, 1.2° at 30; on the real larva (a head-heavy body the
# model's profile fits poorly, a faint tail) the share of frames with a bend at the limit
# 24 % at 5, 11 % at 30, and the median largest bend 43° and 16°.
BEND_PRIOR_PX_PER_RAD = 30.0
PITCH_LIMIT = 1.3  # radians: pitch within ±75°
BEND_LIMIT = 1.05  # radians: each bend within ±60° (a C-start folds ~150° over four joints)


def robust_cost(values: np.ndarray) -> np.ndarray:
    """The soft-L1 cost (K,) that :func:`refine_pose` minimises, for residuals (K, R)."""
    z = (values / ROBUST_SCALE_PX) ** 2
    return 2 * ROBUST_SCALE_PX**2 * (np.sqrt(1 + z) - 1).sum(axis=-1)


def parameter_scale(ppm: float, length: float) -> np.ndarray:
    """(9,) size of one scaled unit per parameter: one pixel of G, or the turn that moves a
    point a quarter body length away by one pixel."""
    angle = 1.0 / (0.25 * length * ppm)
    return np.array([1.0 / ppm] * 3 + [angle] * 6)


def refine_pose(
    outline: BodyOutline,
    start: np.ndarray,
    views: list[ViewData],
    length: float,
    free: np.ndarray,
    ppm: float,
) -> np.ndarray:
    """The pose (9,) radians that minimises the residuals from ``start`` (9,), changing only
    the parameters where ``free`` (9,) bool is True."""
    free = np.asarray(free, dtype=bool)
    scale = parameter_scale(ppm, length)[free]
    base = np.asarray(start, dtype=np.float64)

    def poses_of(x: np.ndarray) -> np.ndarray:
        poses = np.tile(base, (len(x), 1))
        poses[:, free] = x * scale
        return poses

    def all_residuals(poses: np.ndarray) -> np.ndarray:
        # A weak pull of each bend towards straight: where the outline cannot tell (a faint
        # tail, a blob thinner than the body), the fish is not folded at random.
        prior = BEND_PRIOR_PX_PER_RAD * poses[:, A0:]
        return np.concatenate([residuals(outline, poses, views, length), prior], axis=1)

    def fun(x: np.ndarray) -> np.ndarray:
        return all_residuals(poses_of(x[None]))[0]

    def jac(x: np.ndarray) -> np.ndarray:
        batch = np.concatenate([x[None], x[None] + STEP * np.eye(len(x))])
        values = all_residuals(poses_of(batch))
        return ((values[1:] - values[0]) / STEP).T

    low = np.full(9, -np.inf)
    high = np.full(9, np.inf)
    low[RZ], high[RZ] = -PITCH_LIMIT, PITCH_LIMIT
    low[A0:], high[A0:] = -BEND_LIMIT, BEND_LIMIT
    x0 = base[free] / scale
    lower, upper = low[free] / scale, high[free] / scale
    x0 = np.clip(x0, lower + 1e-9, upper - 1e-9)
    fit = scipy.optimize.least_squares(
        fun, x0, jac=jac, bounds=(lower, upper), loss="soft_l1", f_scale=ROBUST_SCALE_PX,
        max_nfev=MAX_EVALUATIONS, x_scale=1.0, xtol=1e-3, ftol=FTOL,
    )
    return poses_of(fit.x[None])[0]


# Parameters a top view alone determines (DESIGN.md: gy at mid-height and rz = 0 otherwise).
HORIZONTAL = np.zeros(9, dtype=bool)
HORIZONTAL[[GX, GZ, 3]] = True
HORIZONTAL[A0:] = True
ALL = np.ones(9, dtype=bool)
# Everything but the bends: where the top view has fixed the body's shape.
RIGID = np.ones(9, dtype=bool)
RIGID[A0:] = False
