"""The tank rule's table test, compiled (numba): see :mod:`aquarium.motion.scheduler_tank`.

A candidate move from a start state is allowed when one of the boxes the table holds for its
segment, start heading sector and the recovery paths after it fits the room the fish has:
``scale * QUANTUM_M * box >= room`` in all six rows, tested as ``box >= need`` with the
need ``room / scale`` quantised up. Each lookup reads one (6, P) block of a table of
megabytes at random, so the cost is the reads: the loops stop at the first box that fits,
and :func:`first_allowed` stops at the first allowed candidate in its order, where a numpy
test must read every block of every candidate.

Shapes: ``n`` start states, ``W`` candidates each; ``table`` (C J, 6, P) int16 (row
``c J + j``: segment c in sector j); ``room`` (6, n) m from
:func:`aquarium.motion.scheduler_tank.box_room`; ``scale`` (n,); ``sector`` (n,) int64;
``moves`` (n, W) int64, ``2 * segment + mirrored``.
"""

from __future__ import annotations

import numpy as np
from numba import boolean, float64, int16, int64, njit

from aquarium.motion.capsule_geometry import F1, I1

# The table holds whole multiples of this (library metres) in int16: half the bytes of float32
# for a lookup to read, and +-3.2767 m of range, several times the largest box a library's
# fish need in a tank.
QUANTUM_M = 1e-4
# int16 codes: a path slot the bin does not fill (never fits), and the largest need a box can
# meet (needs are clipped to LARGEST + 1, which none meets).
EMPTY = -(2**15)
LARGEST = 2**15 - 2
# Slack on the quantised values' float rounding (quanta): the table is rounded down and the
# needs up by at least this much more than float64 division can err.
ROUNDING_QUANTA = 1e-6

_TABLE = int16[:, :, ::1]
_ROOM = float64[:, :]  # box_room's transposed concatenation: any layout
_MOVES = int64[:, :]

# The room's row a mirrored candidate's box row meets: y's lower and upper faces swapped.
_MIRRORED_ROW = (0, 4, 2, 3, 1, 5)


@njit(cache=True, inline="always")
def _needs(room, scale, f, need):
    """Fill ``need`` (2, 6) with start state f's quantised needs, as captured (row 0) and as a
    mirrored candidate meets them (row 1): the least code q with q QUANTUM_M >= room / scale,
    clipped into [EMPTY + 1, LARGEST + 1] (the clip only raises a need, or makes it one no
    box meets)."""
    for r in range(6):
        q = np.ceil(room[r, f] / scale[f] * (1 / QUANTUM_M) + ROUNDING_QUANTA)
        need[0, r] = min(max(q, EMPTY + 1), LARGEST + 1)
    for r in range(6):
        need[1, r] = need[0, _MIRRORED_ROW[r]]


@njit(cache=True, inline="always")
def _fits(table, column, need, mirrored):
    """Some path's box in ``table[column]`` (6, P) meets ``need[mirrored]`` in all six rows."""
    for p in range(table.shape[2]):
        r = 0
        while r < 6 and table[column, r, p] >= need[mirrored, r]:
            r += 1
        if r == 6:
            return True
    return False


@njit((_TABLE, int64, _ROOM, F1, I1, _MOVES), cache=True)
def allowed_moves(table, n_sectors, room, scale, sector, moves):
    """(n, W) bool: each candidate (>= 0) passes the table test."""
    n, w = moves.shape
    ok = np.zeros((n, w), dtype=boolean)
    need = np.empty((2, 6))
    for f in range(n):
        _needs(room, scale, f, need)
        for k in range(w):
            move = moves[f, k]
            ok[f, k] = _fits(table, (move >> 1) * n_sectors + sector[f], need, move & 1)
    return ok


@njit((_TABLE, int64, _ROOM, F1, I1, _MOVES, float64[:, :]), cache=True)
def first_allowed(table, n_sectors, room, scale, sector, moves, keys):
    """(n,) int64: for each start state, the allowed candidate of greatest key (the first of
    equal keys, as ``argmax`` over the allowed ones takes it), -1 where none is allowed;
    padding (moves -1) never is. ``keys`` (n, W). Candidates are tested in key order and the
    search stops at the first that passes."""
    n, w = moves.shape
    chosen = np.full(n, -1, dtype=np.int64)
    need = np.empty((2, 6))
    tested = np.empty(w, dtype=boolean)
    for f in range(n):
        _needs(room, scale, f, need)
        tested[:] = False
        for _ in range(w):
            best = -1
            for k in range(w):
                if not tested[k] and (best < 0 or keys[f, k] > keys[f, best]):
                    best = k
            tested[best] = True
            move = moves[f, best]
            if move >= 0 and _fits(table, (move >> 1) * n_sectors + sector[f], need, move & 1):
                chosen[f] = move
                break
    return chosen
