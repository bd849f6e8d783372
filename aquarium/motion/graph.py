"""The segment graph: which segment may follow which (paper 4.2.1), pruned to a core that cannot
trap a fish.

Nodes are the segments of a library. An edge S -> T exists when the end speed of S and the begin
speed of T fall in the same speed bin; T is then placed so that its first pose coincides with
the last pose of S (see :mod:`aquarium.motion.scheduler_database`).

Pruning keeps ONE strongly connected component, the largest (most segments, then most frames).
Why one and not the union of every component a walk may enter: a fish that leaves a component
for another one it cannot come back from has lost the first component's motions for good (a
random walk ends in some sink component with probability 1), and a planner that needs a left
turn may find none there. Inside a single strongly connected core every kept segment can be
reached from every other, so a random walk visits all of them and a planner can always reach
any kind of turn at any kept speed. Dead ends are a special case of "cannot return": a segment
whose end speed no segment starts at is removed, and so is a segment from which every walk
runs into dead ends.

Because edges depend only on the speed bins, successors are stored per bin: the core segments
that start in bin ``b`` are ``members[bin_start[b]:bin_start[b + 1]]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components

from aquarium.errors import AquariumError
from aquarium.motion.library import SegmentLibrary

DEAD_END = "dead end: no segment starts in the speed bin it ends in"
NO_RETURN = "cannot return to the core: no walk from it leads back"
UNREACHABLE = "unreachable from the core: no walk in the core leads to it"
UNUSABLE = "unusable"


@dataclass(frozen=True)
class Removal:
    """A segment left out of the core: its library id and the reason, in words."""

    id: int
    reason: str


@dataclass
class SegmentGraph:
    """The pruned segment graph over a library.

    Attributes
    ----------
    library : the library the graph was built from.
    core : (C,) int64, indices into ``library.segments`` of the kept segments, ascending.
    begin_bin, end_bin : (C,) int64, speed bins of the kept segments' begin and end speeds.
    bin_start : (B+1,) int64, offsets into ``members`` per speed bin.
    members : (C,) int64, positions in ``core`` (0..C-1) grouped by begin bin.
    removed : the segments left out, in library order, with the reason.
    """

    library: SegmentLibrary
    core: np.ndarray
    begin_bin: np.ndarray
    end_bin: np.ndarray
    bin_start: np.ndarray
    members: np.ndarray
    removed: list[Removal]

    @property
    def ids(self) -> np.ndarray:
        """(C,) int64, library ids of the kept segments."""
        return np.array([self.library.segments[i].id for i in self.core], dtype=np.int64)

    def successors(self, node: int) -> np.ndarray:
        """Positions in ``core`` of the segments that may follow core segment ``node``."""
        b = self.end_bin[node]
        return self.members[self.bin_start[b] : self.bin_start[b + 1]]

    def removal_summary(self) -> str:
        """One line naming what pruning removed, grouped by reason (empty when nothing was)."""
        groups: dict[str, list[int]] = {}
        for item in self.removed:
            groups.setdefault(item.reason, []).append(item.id)
        return "; ".join(
            f"{reason}: {', '.join(str(i) for i in ids)}" for reason, ids in groups.items()
        )


def graph_adjacency(begin_bin: np.ndarray, end_bin: np.ndarray) -> csr_matrix:
    """(n, n) sparse adjacency with an edge i -> j where ``end_bin[i] == begin_bin[j]``."""
    begin_bin, end_bin = np.asarray(begin_bin), np.asarray(end_bin)
    match = end_bin[:, None] == begin_bin[None, :]
    rows, cols = np.nonzero(match)
    n = len(begin_bin)
    return csr_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(n, n))


def _reachable(adjacency: csr_matrix, sources: np.ndarray) -> np.ndarray:
    """(n,) bool: nodes reachable from any of ``sources`` (indices) along the edges."""
    seen = np.zeros(adjacency.shape[0], dtype=bool)
    for source in sources:
        if not seen[source]:
            seen[breadth_first_order(adjacency, source, return_predecessors=False)] = True
    return seen


def build_graph(
    library: SegmentLibrary, usable: np.ndarray | None = None, why_unusable: str = UNUSABLE
) -> SegmentGraph:
    """Build the segment graph of ``library`` and keep its largest strongly connected core.

    Parameters
    ----------
    library : the segment library.
    usable : optional (n,) bool over ``library.segments``; segments marked False are left out
        before pruning (e.g. too large for the tank) and reported with ``why_unusable``.

    Raises
    ------
    AquariumError : when no cycle of usable segments exists (a fish could not swim forever).
    """
    segments = library.segments
    n = len(segments)
    usable = np.ones(n, dtype=bool) if usable is None else np.asarray(usable, dtype=bool)
    begin_all = np.asarray(library.speed_bin(library.v_begin), dtype=np.int64).reshape(n)
    end_all = np.asarray(library.speed_bin(library.v_end), dtype=np.int64).reshape(n)
    nodes = np.flatnonzero(usable)
    adjacency = graph_adjacency(begin_all[nodes], end_all[nodes])

    n_comp, labels = connected_components(adjacency, directed=True, connection="strong")
    sizes = np.bincount(labels, minlength=n_comp)
    frames = np.bincount(
        labels, weights=[len(segments[i].poses) for i in nodes], minlength=n_comp
    )
    # A one-node component is a cycle only when the segment may follow itself.
    self_loop = adjacency.diagonal() > 0
    has_cycle = (sizes > 1) | (np.bincount(labels, weights=self_loop, minlength=n_comp) > 0)
    if not has_cycle.any():
        raise AquariumError(
            "the segment library has no usable cycle: no chain of segments can repeat "
            "(each one's end speed bin must be another's begin speed bin)"
        )
    # Largest by segment count, then by frames, then the lowest component label (deterministic).
    order = np.lexsort((np.arange(n_comp), -frames, -sizes, ~has_cycle))
    core_label = order[0]
    in_core = labels == core_label

    core_local = np.flatnonzero(in_core)
    reaches_core = _reachable(adjacency.T.tocsr(), core_local)
    out_degree = np.diff(adjacency.indptr)

    removed = []
    local_of = {int(g): k for k, g in enumerate(nodes)}
    for i, segment in enumerate(segments):
        if i not in local_of:
            removed.append(Removal(segment.id, why_unusable))
            continue
        k = local_of[i]
        if in_core[k]:
            continue
        # Outside the core a segment cannot both reach it and be reached from it (it would
        # belong to the core's component), so one of these holds.
        if out_degree[k] == 0:
            reason = DEAD_END
        elif not reaches_core[k]:
            reason = NO_RETURN
        else:
            reason = UNREACHABLE
        removed.append(Removal(segment.id, reason))

    core = nodes[in_core]
    begin_bin, end_bin = begin_all[core], end_all[core]
    n_bins = len(library.speed_bins) - 1
    members = np.argsort(begin_bin, kind="stable").astype(np.int64)
    bin_start = np.concatenate([[0], np.cumsum(np.bincount(begin_bin, minlength=n_bins))])
    return SegmentGraph(
        library=library,
        core=core.astype(np.int64),
        begin_bin=begin_bin,
        end_bin=end_bin,
        bin_start=bin_start.astype(np.int64),
        members=members,
        removed=removed,
    )
