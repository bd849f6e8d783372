"""The generic NURBS toolkit and the body surface against an independent evaluation:
scipy.interpolate.BSpline on homogeneous coordinates."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import BSpline

from aquarium.body import FishModel, FishShape, nurbs
from aquarium.body.net import DEGREE_U, DEGREE_V, RING, BodyNet


def _scipy_surface(net: BodyNet, points: np.ndarray, u: np.ndarray, v: np.ndarray):
    """S, S_u, S_v (N, 3) from a flattened net (R * 8, 3) by tensor-product BSplines on
    homogeneous coordinates and the quotient rule — shares no code with aquarium.body.nurbs."""
    grid = points.reshape(net.n_rings, RING, 3)
    grid = np.concatenate([grid, grid[:, :1]], axis=1)  # (R, 9, 3): the seam point repeated
    w = net.weights  # (R, 9)
    homogeneous = np.concatenate([grid * w[..., None], w[..., None]], axis=-1)  # (R, 9, 4)
    out = []
    for du, dv in ((0, 0), (1, 0), (0, 1)):
        along_v = BSpline(net.knots_v, np.moveaxis(homogeneous, 1, 0), DEGREE_V)
        values = np.empty((len(u), 4))
        for n in range(len(u)):
            ring = along_v(v[n], nu=dv)  # (R, 4)
            values[n] = BSpline(net.knots_u, ring, DEGREE_U)(u[n], nu=du)
        out.append(values)
    (a, wa), (au, wu), (av, wv) = ((x[:, :3], x[:, 3:]) for x in out)
    s = a / wa
    return s, (au - s * wu) / wa, (av - s * wv) / wa


def test_basis_functions_match_scipy_and_sum_to_one(rng):
    knots = nurbs.clamped_knots(np.sort(rng.uniform(0.05, 0.95, 7)), 3)
    u = rng.uniform(0, 1, 50)
    spans, values, derivs = nurbs.basis_functions(knots, 3, u)
    n = len(knots) - 4
    for i in range(n):
        coefficients = np.zeros(n)
        coefficients[i] = 1
        reference = BSpline(knots, coefficients, 3)
        r = i - (spans - 3)
        inside = (r >= 0) & (r <= 3)
        mine = np.where(inside, values[np.arange(50), np.clip(r, 0, 3)], 0)
        mine_d = np.where(inside, derivs[np.arange(50), np.clip(r, 0, 3)], 0)
        np.testing.assert_allclose(mine, reference(u), atol=1e-12)
        np.testing.assert_allclose(mine_d, reference(u, nu=1), atol=1e-9)
    np.testing.assert_allclose(values.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(derivs.sum(axis=1), 0.0, atol=1e-9)


def test_ellipse_ring_is_an_exact_circle(rng):
    knots, points, weights = nurbs.ellipse_ring()
    v = rng.uniform(0, 1, 200)
    spans, values, _ = nurbs.basis_functions(knots, 2, v)
    cols = (spans - 2)[:, None] + np.arange(3)
    wv = values * weights[cols]
    curve = (wv[..., None] * points[cols]).sum(axis=1) / wv.sum(axis=1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(curve, axis=1), 1.0, atol=1e-12)


def test_body_surface_matches_scipy_for_a_bent_fish(rng):
    model = FishModel(FishShape(length=0.3))
    pose = np.array([0.1, 0.2, -0.05, 0.4, 0.2, 0.3, -0.2, 0.25, 0.35])
    net = model.control_nets(pose[None])[0]
    u, v = rng.uniform(0, 1, 40), rng.uniform(0, 1, 40)
    index, r, r_u, r_v = model.net.surface_basis(u, v)
    mine = [np.einsum("nk,nkd->nd", w, net[index]) for w in (r, r_u, r_v)]
    reference = _scipy_surface(model.net, net, u, v)
    for a, b in zip(mine, reference, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-10)
    np.testing.assert_allclose(r.sum(axis=1), 1.0, atol=1e-12)
