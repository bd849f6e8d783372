"""A small generic NURBS toolkit: knot vectors, Cox–de Boor basis functions and their first
derivatives, and the rational basis of a tensor-product surface — all vectorised over the
parameter values.

The surface helpers return, for every parameter pair, the indices of the control points that
influence it and the constant weights that combine them: ``S(u, v) = Σ_k R_k P[idx_k]``. With
fixed control-point weights these are all a tessellation needs (DESIGN.md, "Ideas worth their
weight"); the control points themselves can move freely afterwards.
"""

from __future__ import annotations

import numpy as np


def clamped_knots(interior: np.ndarray, degree: int) -> np.ndarray:
    """Clamped knot vector on [0, 1]: ``degree + 1`` zeros, ``interior`` (sorted, in (0, 1)),
    ``degree + 1`` ones. Shape ``(len(interior) + 2 * degree + 2,)``; the curve it defines has
    ``len(interior) + degree + 1`` control points and interpolates the first and last."""
    interior = np.asarray(interior, dtype=np.float64)
    if interior.size and (np.any(np.diff(interior) < 0) or interior[0] <= 0 or interior[-1] >= 1):
        raise ValueError("interior knots must be sorted and inside (0, 1)")
    return np.concatenate([np.zeros(degree + 1), interior, np.ones(degree + 1)])


def greville_abscissae(knots: np.ndarray, degree: int) -> np.ndarray:
    """Greville abscissae ``(n,)``: the mean of the ``degree`` knots after each control point.

    Placing control points of a curve at these parameters reproduces the identity map exactly
    (linear precision of B-splines)."""
    knots = np.asarray(knots, dtype=np.float64)
    n = len(knots) - degree - 1
    windows = np.stack([knots[1 + i : 1 + i + n] for i in range(degree)], axis=0)
    return windows.mean(axis=0)


def find_spans(knots: np.ndarray, degree: int, u: np.ndarray) -> np.ndarray:
    """Knot span index ``i`` with ``knots[i] <= u < knots[i + 1]`` for each ``u`` (N,), int64.

    ``u`` at the end of the domain falls into the last non-empty span, so the basis is
    right-continuous everywhere and still defined at ``u = knots[-1]``."""
    knots = np.asarray(knots, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    n = len(knots) - degree - 1
    spans = np.searchsorted(knots, u, side="right") - 1
    return np.clip(spans, degree, n - 1)


def basis_functions(
    knots: np.ndarray, degree: int, u: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The non-zero B-spline basis functions and their first derivatives at ``u`` (N,).

    Returns ``spans`` (N,) int64, ``values`` (N, degree + 1) and ``derivatives``
    (N, degree + 1): entry ``r`` belongs to the basis function of control point
    ``spans - degree + r``. Cox–de Boor recursion (Piegl & Tiller, A2.2/A2.3), vectorised.
    """
    knots = np.asarray(knots, dtype=np.float64)
    u = np.atleast_1d(np.asarray(u, dtype=np.float64))
    p = degree
    spans = find_spans(knots, p, u)
    count = len(u)
    left = np.zeros((count, p + 1))
    right = np.zeros((count, p + 1))
    # ndu[:, j, r]: upper triangle holds basis values of degree j, lower the knot differences.
    ndu = np.zeros((count, p + 1, p + 1))
    ndu[:, 0, 0] = 1.0
    for j in range(1, p + 1):
        left[:, j] = u - knots[spans + 1 - j]
        right[:, j] = knots[spans + j] - u
        saved = np.zeros(count)
        for r in range(j):
            ndu[:, j, r] = right[:, r + 1] + left[:, j - r]
            temp = _safe_divide(ndu[:, r, j - 1], ndu[:, j, r])
            ndu[:, r, j] = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
        ndu[:, j, j] = saved
    values = ndu[:, :, p].copy()
    derivatives = np.zeros((count, p + 1))
    if p > 0:
        # Derivative of a degree-p basis from the degree-(p-1) ones: N' = p (N_a/Δa - N_b/Δb).
        lower = ndu[:, :p, p - 1]  # degree p-1 values, entries r = 0..p-1
        for r in range(p + 1):
            term = np.zeros(count)
            if r >= 1:
                term += _safe_divide(lower[:, r - 1], ndu[:, p, r - 1])
            if r <= p - 1:
                term -= _safe_divide(lower[:, r], ndu[:, p, r])
            derivatives[:, r] = p * term
    return spans, values, derivatives


def _safe_divide(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a / b`` where ``b != 0``, else 0 (the 0/0 = 0 convention of repeated knots)."""
    out = np.zeros_like(a)
    np.divide(a, b, out=out, where=b != 0)
    return out


def surface_basis(
    knots_u: np.ndarray,
    degree_u: int,
    knots_v: np.ndarray,
    degree_v: int,
    weights: np.ndarray,
    u: np.ndarray,
    v: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Rational basis of a tensor-product NURBS surface at parameter pairs ``(u, v)`` (N,).

    ``weights`` (n_u, n_v) are the control-point weights. Returns ``index`` (N, K) int64 into
    the row-major flattened control grid (``i * n_v + j``), and ``R``, ``R_u``, ``R_v``
    (N, K) float64 with ``K = (degree_u + 1) * (degree_v + 1)``, such that
    ``S = Σ R P[index]``, ``∂S/∂u = Σ R_u P[index]`` and ``∂S/∂v = Σ R_v P[index]``.
    """
    weights = np.asarray(weights, dtype=np.float64)
    n_v = weights.shape[1]
    su, nu, dnu = basis_functions(knots_u, degree_u, u)
    sv, nv, dnv = basis_functions(knots_v, degree_v, v)
    rows = (su - degree_u)[:, None] + np.arange(degree_u + 1)  # (N, p+1)
    cols = (sv - degree_v)[:, None] + np.arange(degree_v + 1)  # (N, q+1)
    w = weights[rows[:, :, None], cols[:, None, :]]  # (N, p+1, q+1)
    a = nu[:, :, None] * nv[:, None, :] * w
    a_u = dnu[:, :, None] * nv[:, None, :] * w
    a_v = nu[:, :, None] * dnv[:, None, :] * w
    total = a.sum(axis=(1, 2))[:, None, None]
    total_u = a_u.sum(axis=(1, 2))[:, None, None]
    total_v = a_v.sum(axis=(1, 2))[:, None, None]
    r = a / total
    # Quotient rule: R = A / W, R' = (A' - R W') / W.
    r_u = (a_u - r * total_u) / total
    r_v = (a_v - r * total_v) / total
    index = rows[:, :, None] * n_v + cols[:, None, :]
    count = len(su)
    return (
        index.reshape(count, -1),
        r.reshape(count, -1),
        r_u.reshape(count, -1),
        r_v.reshape(count, -1),
    )


def ellipse_ring() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The exact rational quadratic unit circle as four quarter arcs.

    Returns ``knots`` (12,) ``[0,0,0,¼,¼,½,½,¾,¾,1,1,1]``, ``points`` (9, 2) on the unit
    square (cos, sin) starting at (1, 0) and running counter-clockwise, and ``weights`` (9,)
    ``1, √2/2, 1, …``. Point 8 repeats point 0: a closed ring stores 8 distinct points and
    indexes modulo 8. Scaling the two coordinates by the half-axes gives an exact ellipse.
    """
    knots = np.array([0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1], dtype=np.float64)
    points = np.array(
        [[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]],
        dtype=np.float64,
    )
    weights = np.ones(9)
    weights[1::2] = np.sqrt(0.5)
    return knots, points, weights
