"""Tessellations of the fish as constant control-net combinations (the renderer's vertex data).

A :class:`FishMesh` vertex is ``Σ_k weights[k] · P[indices[k]]`` for a flattened control net
``P`` (n_control, 3); its tangents use ``weights_du`` and ``weights_dv`` the same way and its
normal is ``normalize(cross(S_u, S_v))``, pointing out of the body. The GPU does the same sums
with the nets in a texture; :meth:`FishMesh.evaluate` is the CPU reference.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse

from aquarium.body import nurbs
from aquarium.body.fins import FinArrays
from aquarium.body.net import DEGREE_U, DEGREE_V, RING, BodyNet

TERMS = 12  # non-zero weights per vertex: (3 + 1) along u × (2 + 1) around v
ALONG_TERMS = DEGREE_U + 1  # rings a body vertex depends on
AROUND_TERMS = DEGREE_V + 1  # points of each of those rings
PART_BODY = 0
PART_FIN = 1


@dataclass(frozen=True, eq=False)
class SeparableBody:
    """The body vertices of a :class:`FishMesh` in factored form (the mesh's first ``Vb``).

    Every ring of the net carries the same rational weights around (1, √2/2, …) and weight 1
    along u, so the rational basis factors: ``R_ij(u, v) = N_i(u) m_j(v)`` with ``N`` the cubic
    B-spline basis along u and ``m`` the rational quadratic basis around v. A vertex is then

    - ``S   = Σ_i along[i]    Σ_j around[j]    P[ring + i, point + j]``
    - ``S_u = Σ_i along_du[i] Σ_j around[j]    P[ring + i, point + j]``
    - ``S_v = Σ_i along_dv[i] Σ_j around_dv[j] P[ring + i, point + j]``

    (ring points taken modulo 8), i.e. ``along_dv = N`` and ``around_dv = m'`` away from the
    poles. At a pole the tangent plane is spanned by two S_u taken a quarter-turn apart (see
    :func:`body_arrays`); there ``along_dv = ±N'`` and ``around_dv = m(1/4)``. The pair is the
    mesh's ``(S_u, S_v)`` everywhere except at the tail pole, where it is ``(S_v, -S_u)``:
    the same tangent plane and the same outward normal ``cross(S_u, S_v)``.

    Attributes (Vb body vertices)
    ----------
    ring : (Vb,) int32, the first of the 4 rings.
    point : (Vb,) int32, the first of the 3 ring points (0..7; the next ones modulo 8).
    along, along_du, along_dv : (Vb, 4) float64.
    around, around_dv : (Vb, 3) float64.
    """

    ring: np.ndarray
    point: np.ndarray
    along: np.ndarray
    along_du: np.ndarray
    along_dv: np.ndarray
    around: np.ndarray
    around_dv: np.ndarray

    @property
    def n_vertices(self) -> int:
        return len(self.ring)

    def expand(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The 12-term form: ``index`` (Vb, 12) into the flattened net and the weights of
        S, S_u, S_v (Vb, 12) float64, terms ordered ring-major like :class:`FishMesh`'s."""
        rings = self.ring[:, None, None] + np.arange(ALONG_TERMS)[None, :, None]
        points = (self.point[:, None, None] + np.arange(AROUND_TERMS)[None, None, :]) % RING
        index = (rings * RING + points).reshape(-1, TERMS)
        pairs = ((self.along, self.around), (self.along_du, self.around),
                 (self.along_dv, self.around_dv))
        outer = [x[:, :, None] * y[:, None, :] for x, y in pairs]
        return index, *(w.reshape(-1, TERMS) for w in outer)


@dataclass(frozen=True, eq=False)
class FishMesh:
    """One level of detail. V vertices, T triangles.

    Attributes
    ----------
    indices : (V, 12) int32, indices into the flattened control net.
    weights : (V, 12) float32, position weights (sum to 1).
    weights_du, weights_dv : (V, 12) float32, weights of the two tangents.
    uv : (V, 2) float32; body: u along [0, 1], v around [0, 1]; fins: along the fin, base→tip.
    part : (V,) uint8, 0 body, 1 fin.
    triangles : (T, 3) uint32, counter-clockwise seen from outside (from the normal's side).
    n_control : points in the control net the indices refer to.
    along, around : the body tessellation it was built with.
    """

    indices: np.ndarray
    weights: np.ndarray
    weights_du: np.ndarray
    weights_dv: np.ndarray
    uv: np.ndarray
    part: np.ndarray
    triangles: np.ndarray
    n_control: int
    along: int
    around: int
    _exact: tuple[np.ndarray, np.ndarray, np.ndarray] = field(repr=False)
    separable: SeparableBody | None = field(default=None, repr=False)
    """The body vertices (the first ``separable.n_vertices``) in factored form."""

    @property
    def n_vertices(self) -> int:
        return len(self.indices)

    @property
    def n_triangles(self) -> int:
        return len(self.triangles)

    @cached_property
    def _matrices(self) -> tuple[scipy.sparse.csr_matrix, ...]:
        rows = np.repeat(np.arange(self.n_vertices), TERMS)
        cols = self.indices.ravel()
        shape = (self.n_vertices, self.n_control)
        return tuple(
            scipy.sparse.csr_matrix((w.ravel(), (rows, cols)), shape=shape) for w in self._exact
        )

    def _apply(self, matrix: scipy.sparse.csr_matrix, nets: np.ndarray) -> np.ndarray:
        count = len(nets)
        flat = np.transpose(nets, (1, 0, 2)).reshape(self.n_control, count * 3)
        return np.transpose((matrix @ flat).reshape(self.n_vertices, count, 3), (1, 0, 2))

    def evaluate(self, nets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (K, V, 3) and unit outward normals (K, V, 3) for control nets
        (K, n_control, 3) (or one net (n_control, 3), giving (V, 3) each)."""
        nets = np.asarray(nets, dtype=np.float64)
        single = nets.ndim == 2
        nets = np.atleast_3d(nets) if not single else nets[None]
        position, du, dv = (self._apply(m, nets) for m in self._matrices)
        normal = np.cross(du, dv)
        normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
        if single:
            return position[0], normal[0]
        return position, normal

    def positions(self, nets: np.ndarray) -> np.ndarray:
        """Positions only, (K, V, 3) for nets (K, n_control, 3) or (V, 3) for one net."""
        nets = np.asarray(nets, dtype=np.float64)
        if nets.ndim == 2:
            return self._apply(self._matrices[0], nets[None])[0]
        return self._apply(self._matrices[0], nets)


def body_parameters(along: int, around: int) -> tuple[np.ndarray, np.ndarray]:
    """Parameter rows ``u`` (along + 1,) and columns ``v`` (around + 1,) of a body grid.

    Rows are spaced like cos(π t), dense towards both ends, where the round snout and the
    peduncle's end cap curve most: measured with :func:`chord_deviation`, this halves the
    error of the 18 x 16 grid compared with half-uniform spacing and lowers it at every size
    from 8 x 8 up."""
    t = np.linspace(0.0, 1.0, along + 1)
    u = 0.5 - 0.5 * np.cos(np.pi * t)
    v = np.linspace(0.0, 1.0, around + 1)
    return u, v


def chord_deviation(mesh: FishMesh, net: BodyNet, control_net: np.ndarray) -> float:
    """How far the exact body surface strays from the straight body edges of ``mesh``, in
    metres, for the flattened ``control_net`` (n_control, 3): the largest distance from the
    surface point at an edge's parameter midpoint to the edge. The mesh's outline in any view
    lies within about this distance of the exact surface's outline (the level of detail uses
    it). Edges at a pole take the other end's v (a pole has every v)."""
    body = mesh.triangles[np.all(mesh.part[mesh.triangles] == PART_BODY, axis=1)]
    edges = np.sort(np.concatenate([body[:, [0, 1]], body[:, [1, 2]], body[:, [2, 0]]]), axis=1)
    a, b = np.unique(edges, axis=0).T
    uv = mesh.uv.astype(np.float64)
    at_pole = (uv[:, 0] == 0.0) | (uv[:, 0] == 1.0)
    v_a = np.where(at_pole[a], uv[b, 1], uv[a, 1])
    v_b = np.where(at_pole[b], uv[a, 1], uv[b, 1])
    index, r, _, _ = net.surface_basis(0.5 * (uv[a, 0] + uv[b, 0]), 0.5 * (v_a + v_b))
    surface = np.einsum("nk,nkd->nd", r, control_net[index])
    positions = mesh.positions(control_net)
    start, edge = positions[a], positions[b] - positions[a]
    along = np.einsum("nd,nd->n", surface - start, edge) / np.einsum("nd,nd->n", edge, edge)
    nearest = start + np.clip(along, 0.0, 1.0)[:, None] * edge
    return float(np.linalg.norm(surface - nearest, axis=1).max())


def body_arrays(net: BodyNet, along: int, around: int):
    """Body vertices and triangles: returns ``index, weight, weight_du, weight_dv`` (V, 12),
    ``uv`` (V, 2) and ``triangles`` (T, 3).

    Vertex order: the snout pole, rows 1 .. along-1 of ``around + 1`` vertices each (the seam
    column is duplicated, v = 0 and v = 1, so uv is continuous; the two share position and
    normal), then the tail pole.
    """
    if along < 2 or around < 3:
        raise ValueError("a body mesh needs along >= 2 and around >= 3")
    u, v = body_parameters(along, around)
    uu, vv = np.meshgrid(u[1:-1], v, indexing="ij")
    index, r, r_u, r_v = net.surface_basis(uu.ravel(), vv.ravel())
    # At a pole the ring has shrunk to a point and S_v = 0. The tangent plane there is spanned
    # by S_u taken at two quarter-turns apart (S_u is radial at the round ends); the order is
    # chosen so that the cross product points forward at the snout and backward at the tail.
    pole_u = np.array([0.0, 0.0, 1.0, 1.0])
    pole_v = np.array([0.0, 0.25, 0.0, 0.25])
    p_index, p_r, p_ru, _ = net.surface_basis(pole_u, pole_v)
    # Pole positions: the basis at u = 0 (or 1) uses only the end ring, whatever v is.
    snout = (p_index[0], p_r[0], p_ru[0], _aligned(p_index[1], p_ru[1], p_index[0]))
    tail = (p_index[2], p_r[2], _aligned(p_index[3], p_ru[3], p_index[2]), p_ru[2])
    index = np.concatenate([snout[0][None], index, tail[0][None]])
    weight = np.concatenate([snout[1][None], r, tail[1][None]])
    weight_du = np.concatenate([snout[2][None], r_u, tail[2][None]])
    weight_dv = np.concatenate([snout[3][None], r_v, tail[3][None]])
    uv = np.concatenate([[[0.0, 0.5]], np.stack([uu.ravel(), vv.ravel()], -1), [[1.0, 0.5]]])
    triangles = _grid_triangles(along, around)
    return index, weight, weight_du, weight_dv, uv, triangles


def _rational_around(net: BodyNet, v: np.ndarray) -> tuple[np.ndarray, ...]:
    """Around-the-ring factors at ``v`` (N,): first ring point ``point`` (N,) (index into the
    9-point ring, the last one repeating the first) and ``m``, ``m'`` (N, 3), the rational
    quadratic basis ``n_j w_j / Σ n_k w_k`` and its derivative (quotient rule)."""
    weights = net.weights
    if not np.all(weights == weights[:1]):
        raise ValueError("the ring weights differ between rings: the surface is not separable")
    spans, n, dn = nurbs.basis_functions(net.knots_v, DEGREE_V, v)
    cols = (spans - DEGREE_V)[:, None] + np.arange(AROUND_TERMS)
    w = weights[0][cols]
    total = (n * w).sum(axis=1, keepdims=True)
    total_v = (dn * w).sum(axis=1, keepdims=True)
    m = n * w / total
    return cols[:, 0], m, (dn * w - m * total_v) / total


def _around_over(net: BodyNet, v: float, point: int) -> np.ndarray:
    """``m(v)`` (3,) re-expressed over ring points ``point .. point + 2``; the pole tangents
    need a basis taken a quarter-turn away over the pole vertex's own points."""
    first, m, _ = _rational_around(net, np.array([v]))
    full = np.zeros(2 * RING + 1)
    full[first[0] : first[0] + AROUND_TERMS] = m[0]
    full[: RING + 1] += full[RING:]  # ring point 8 + j is point j
    out = full[point : point + AROUND_TERMS].copy()
    if not np.isclose(out.sum(), 1.0, rtol=0.0, atol=1e-12):
        raise ValueError("pole tangent needs a ring point outside the vertex's three")
    return out


def separable_body(net: BodyNet, along: int, around: int) -> SeparableBody:
    """The body grid of :func:`body_arrays` (same vertex order) in factored form."""
    u, v = body_parameters(along, around)
    uu, vv = np.meshgrid(u[1:-1], v, indexing="ij")
    uu, vv = uu.ravel(), vv.ravel()
    spans, n_u, dn_u = nurbs.basis_functions(net.knots_u, DEGREE_U, uu)
    point, m, dm = _rational_around(net, vv)
    # Poles: S = N(u0) m(0), S_u = N'(u0) m(0), S_v = ±N'(u0) m(1/4) (see body_arrays).
    p_spans, p_n, p_dn = nurbs.basis_functions(net.knots_u, DEGREE_U, np.array([0.0, 1.0]))
    p_point, p_m, _ = _rational_around(net, np.array([0.0, 0.0]))
    quarter = np.stack([_around_over(net, 0.25, int(j)) for j in p_point])
    # At the tail the mesh's pair is (N' m(1/4), N' m(0)); ours is (N' m(0), -N' m(1/4)).
    p_dv = p_dn * np.array([1.0, -1.0])[:, None]

    def poles(rows: np.ndarray, body_rows: np.ndarray) -> np.ndarray:
        return np.concatenate([rows[:1], body_rows, rows[1:]])

    return SeparableBody(
        ring=poles(p_spans - DEGREE_U, spans - DEGREE_U).astype(np.int32),
        point=poles(p_point, point).astype(np.int32),
        along=poles(p_n, n_u),
        along_du=poles(p_dn, dn_u),
        along_dv=poles(p_dv, n_u),
        around=poles(p_m, m),
        around_dv=poles(quarter, dm),
    )


def _aligned(index: np.ndarray, weight: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Weights (12,) over ``index`` re-expressed over the index list ``target`` (12,).

    Two basis rows at the same u but different v touch different ring points; a pole vertex
    has one index list, so the second tangent's points are merged into the first's slots where
    they coincide. Points absent from ``target`` must carry zero weight."""
    out = np.zeros(len(target))
    for i, w in zip(index, weight, strict=True):
        if w == 0.0:
            continue
        slots = np.flatnonzero(target == i)
        if slots.size == 0:
            raise ValueError("pole tangent needs a control point outside the vertex's list")
        out[slots[0]] += w
    return out


def _grid_triangles(along: int, around: int) -> np.ndarray:
    """Triangles (T, 3) of the body grid with poles, counter-clockwise seen from outside."""
    cols = around + 1
    rows = along - 1  # rows of ring vertices between the poles
    first = 1
    tail = 1 + rows * cols
    j = np.arange(around)
    parts = [np.stack([np.zeros(around, dtype=np.int64), first + j, first + j + 1], -1)]
    for row in range(rows - 1):
        a = first + row * cols + j
        b = a + cols
        parts.append(np.stack([a, b, a + 1], -1))
        parts.append(np.stack([b, b + 1, a + 1], -1))
    last = first + (rows - 1) * cols + j
    parts.append(np.stack([last, np.full(around, tail), last + 1], -1))
    return np.concatenate(parts)


def build_mesh(net: BodyNet, fins: FinArrays, along: int, around: int) -> FishMesh:
    """Combine the body grid and the fin plates into one :class:`FishMesh`."""
    b_index, b_w, b_du, b_dv, b_uv, b_tri = body_arrays(net, along, around)
    pad = TERMS - fins.index.shape[1]
    f_index = np.pad(fins.index, ((0, 0), (0, pad)))
    f_w, f_du, f_dv = (
        np.pad(w, ((0, 0), (0, pad))) for w in (fins.weight, fins.weight_d1, fins.weight_d2)
    )
    index = np.concatenate([b_index, f_index])
    exact = tuple(np.concatenate(pair) for pair in ((b_w, f_w), (b_du, f_du), (b_dv, f_dv)))
    part = np.concatenate(
        [np.full(len(b_index), PART_BODY, np.uint8), np.full(len(f_index), PART_FIN, np.uint8)]
    )
    triangles = np.concatenate([b_tri, fins.triangles + len(b_index)])
    return FishMesh(
        indices=index.astype(np.int32),
        weights=exact[0].astype(np.float32),
        weights_du=exact[1].astype(np.float32),
        weights_dv=exact[2].astype(np.float32),
        uv=np.concatenate([b_uv, fins.uv]).astype(np.float32),
        part=part,
        triangles=triangles.astype(np.uint32),
        n_control=net.n_control,
        along=along,
        around=around,
        _exact=exact,
        separable=separable_body(net, along, around),
    )
