"""The segment graph: which segment may follow which (paper 4.2.1), pruned to a core that cannot
trap a fish.

Nodes are *moves*: a segment placed as captured or mirrored vertically (height change and pitch
rz negated, :mod:`aquarium.motion.scheduler_database`). A move begins and ends in a *joint
state*: the speed bin of its begin (end) speed and the *pitch class* of its first (last) rz,
``rint(rz / PITCH_JUMP_MAX_RAD)``. An edge S -> T exists when S's end state is T's begin state:
the same speed bin (the paper's rule) AND the same pitch class, so the pitch changes by less
than ``PITCH_JUMP_MAX_RAD`` across the joint (position and heading are continuous by placement;
without the pitch rule a fish snapped its nose up or down by up to 37 degrees between two
frames). T is then placed so that its first pose coincides with the last pose of S. Mirroring
negates the pitch class, so whether a segment may follow as captured, mirrored or both is part
of the edge. Why classes rather than ``|rz_end(S) - rz_begin(T)| <= threshold`` pairwise: with
classes the successors of a move depend only on its end state, so the scheduler's successor
lists, tank tables and recovery paths stay per state (a few dozen) instead of per move, which
is what keeps selection one table lookup; the price is that two pitches on either side of a
class edge may not join although they are close.

Pruning keeps ONE strongly connected component of the move graph, the largest (most segments,
then most frames) among those closed under mirroring (holding each of its moves' mirror image:
the scheduler's recovery orbits alternate a chain and its mirror image, so only such a
component can hold one). Why one and not the union of every component a walk may enter: a fish
that leaves a component for another one it cannot come back from has lost the first
component's motions for good (a random walk ends in some sink component with probability 1),
and a planner that needs a left turn may find none there. Inside a single strongly connected
core every kept move can be reached from every other, so a random walk visits all of them and a
planner can always reach any kind of turn at any kept speed. Dead ends are a special case of
"cannot return": a segment whose end state no segment starts at is removed, and so is a segment
from which every walk runs into dead ends. The mirror image of a component is a component, so
a closed core holds both moves of each of its segments.

Successors are stored per joint state: the core moves that begin in state ``s`` are
``state_moves[state_start[s]:state_start[s + 1]]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components

from aquarium.errors import AquariumError
from aquarium.motion.library import SegmentLibrary
from aquarium.pose import RZ

# The largest pitch (rz) change allowed across a joint, and the width of a pitch class. Within
# a segment the swimmer's pitch changes by at most ~1.3 degrees per frame; 6 degrees at a joint
# is a few frames' worth, which reads as a quick nod, while the 20-37 degree jumps that joints
# without the rule produced read as a snap. Wider classes would join more segments (the default
# library's pitches span about +-19 degrees, so 6 degrees leaves 7 classes, most segments in
# the middle one).
PITCH_JUMP_MAX_RAD = np.radians(6.0)

DEAD_END = "dead end: no segment starts in the speed bin and pitch class it ends in"
NO_RETURN = "cannot return to the core: no walk from it leads back"
UNREACHABLE = "unreachable from the core: no walk in the core leads to it"
UNUSABLE = "unusable"


@dataclass(frozen=True)
class Removal:
    """A segment left out of the core: its library id and the reason, in words."""

    id: int
    reason: str


def pitch_class(rz: np.ndarray, width: float = PITCH_JUMP_MAX_RAD) -> np.ndarray:
    """Pitch classes (...,) int64 of pitches ``rz`` (..., rad): ``rint(rz / width)``. Two pitches
    of one class differ by less than ``width``; ``rint`` rounds halves to even, so the class of
    ``-rz`` is minus the class of ``rz`` (mirroring maps classes onto classes)."""
    return np.rint(np.asarray(rz, dtype=np.float64) / width).astype(np.int64)


@dataclass
class SegmentGraph:
    """The pruned segment graph over a library.

    Moves are encoded ``2 * c + mirrored`` over core positions c (see
    :mod:`aquarium.motion.scheduler_database`). A joint state is
    ``speed_bin * n_classes + pitch_class + class_offset``.

    Attributes
    ----------
    library : the library the graph was built from.
    core : (C,) int64, indices into ``library.segments`` of the kept segments, ascending.
    begin_bin, end_bin : (C,) int64, speed bins of the kept segments' begin and end speeds.
    begin_state, end_state : (C,) int64, joint states of the kept segments' first and last
        poses, as captured.
    mirror_state : (S,) int64, the state a state becomes when mirrored (pitch class negated).
    state_start : (S+1,) int64, offsets into ``state_moves`` per joint state.
    state_moves : (M,) int64, the core moves grouped by begin state (M = 2 C).
    n_classes : number of pitch classes (odd, symmetric about 0).
    removed : the segments left out, in library order, with the reason.
    """

    library: SegmentLibrary
    core: np.ndarray
    begin_bin: np.ndarray
    end_bin: np.ndarray
    begin_state: np.ndarray
    end_state: np.ndarray
    mirror_state: np.ndarray
    state_start: np.ndarray
    state_moves: np.ndarray
    n_classes: int
    removed: list[Removal]

    @property
    def ids(self) -> np.ndarray:
        """(C,) int64, library ids of the kept segments."""
        return np.array([self.library.segments[i].id for i in self.core], dtype=np.int64)

    def move_begin_state(self, move: np.ndarray) -> np.ndarray:
        """Joint states (...,) where moves (...,) begin."""
        return move_states(self.begin_state, self.mirror_state, move)

    def move_end_state(self, move: np.ndarray) -> np.ndarray:
        """Joint states (...,) where moves (...,) end."""
        return move_states(self.end_state, self.mirror_state, move)

    def successors(self, move: int) -> np.ndarray:
        """The core moves that may follow core move ``move``."""
        s = int(self.move_end_state(np.asarray(move)))
        return self.state_moves[self.state_start[s] : self.state_start[s + 1]]

    def removal_summary(self) -> str:
        """One line naming what pruning removed, grouped by reason (empty when nothing was)."""
        groups: dict[str, list[int]] = {}
        for item in self.removed:
            groups.setdefault(item.reason, []).append(item.id)
        return "; ".join(
            f"{reason}: {', '.join(str(i) for i in ids)}" for reason, ids in groups.items()
        )


def move_states(captured: np.ndarray, mirror_state: np.ndarray, move: np.ndarray) -> np.ndarray:
    """States (...,) of moves (...,) ``2 c + mirrored`` given the captured states (C,) of the
    segments: the captured state, or its mirror image for a mirrored move."""
    move = np.asarray(move)
    state = captured[move >> 1]
    return np.where(move & 1, mirror_state[state], state)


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


def joint_states(library: SegmentLibrary) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Captured begin and end joint states (n,) of every library segment, the mirror map (S,)
    and the number of pitch classes."""
    n = len(library.segments)
    speed_begin = np.asarray(library.speed_bin(library.v_begin), dtype=np.int64).reshape(n)
    speed_end = np.asarray(library.speed_bin(library.v_end), dtype=np.int64).reshape(n)
    rz_begin = np.array([s.poses[0, RZ] for s in library.segments], dtype=np.float64)
    rz_end = np.array([s.poses[-1, RZ] for s in library.segments], dtype=np.float64)
    class_begin, class_end = pitch_class(rz_begin), pitch_class(rz_end)
    offset = int(max(np.abs(class_begin).max(initial=0), np.abs(class_end).max(initial=0)))
    n_classes = 2 * offset + 1
    n_states = (len(library.speed_bins) - 1) * n_classes
    state = np.arange(n_states)
    mirror = state - state % n_classes + (n_classes - 1 - state % n_classes)
    begin = speed_begin * n_classes + class_begin + offset
    end = speed_end * n_classes + class_end + offset
    return begin, end, mirror.astype(np.int64), n_classes


def build_graph(
    library: SegmentLibrary, usable: np.ndarray | None = None, why_unusable: str = UNUSABLE
) -> SegmentGraph:
    """Build the segment graph of ``library`` and keep its largest mirror-closed strongly
    connected core of moves.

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
    begin_all, end_all, mirror, n_classes = joint_states(library)
    nodes = np.flatnonzero(usable)
    # Move k of the usable segments: 2 * (its position in nodes) + mirrored.
    move_begin = np.stack([begin_all[nodes], mirror[begin_all[nodes]]], axis=1).reshape(-1)
    move_end = np.stack([end_all[nodes], mirror[end_all[nodes]]], axis=1).reshape(-1)
    adjacency = graph_adjacency(move_begin, move_end)

    n_comp, labels = connected_components(adjacency, directed=True, connection="strong")
    sizes = np.bincount(labels, minlength=n_comp) // 2  # segments: moves come in pairs
    frames = np.bincount(
        labels, weights=np.repeat([len(segments[i].poses) for i in nodes], 2), minlength=n_comp
    )
    # A one-node component is a cycle only when the move may follow itself.
    self_loop = adjacency.diagonal() > 0
    has_cycle = (np.bincount(labels, minlength=n_comp) > 1) | (
        np.bincount(labels, weights=self_loop, minlength=n_comp) > 0
    )
    # Closed under mirroring: the component holds a move and its mirror image.
    closed = np.zeros(n_comp, dtype=bool)
    closed[labels[0::2][labels[0::2] == labels[1::2]]] = True
    eligible = has_cycle & closed
    if not eligible.any():
        raise AquariumError(
            "the segment library has no usable cycle: no chain of segments can repeat "
            "(each one's end speed bin and pitch must be another's begin speed bin and pitch, "
            "as captured or mirrored)"
        )
    # Largest by segment count, then by frames, then the lowest component label (deterministic).
    order = np.lexsort((np.arange(n_comp), -frames, -sizes, ~eligible))
    in_core = labels == order[0]

    reaches_core = _reachable(adjacency.T.tocsr(), np.flatnonzero(in_core))
    out_degree = np.diff(adjacency.indptr)

    removed = []
    local_of = {int(g): k for k, g in enumerate(nodes)}
    for i, segment in enumerate(segments):
        if i not in local_of:
            removed.append(Removal(segment.id, why_unusable))
            continue
        k = 2 * local_of[i]  # its captured move (the mirrored one is its mirror image)
        if in_core[k]:
            continue
        # Outside the core a move cannot both reach it and be reached from it (it would
        # belong to the core's component), so one of these holds.
        if out_degree[k] == 0:
            reason = DEAD_END
        elif not reaches_core[k]:
            reason = NO_RETURN
        else:
            reason = UNREACHABLE
        removed.append(Removal(segment.id, reason))

    core = nodes[in_core[0::2]]
    begin_state, end_state = begin_all[core], end_all[core]
    n_states = len(mirror)
    moves = np.arange(2 * len(core), dtype=np.int64)
    begin_of_move = move_states(begin_state, mirror, moves)
    state_moves = moves[np.argsort(begin_of_move, kind="stable")]
    state_start = np.concatenate([[0], np.cumsum(np.bincount(begin_of_move, minlength=n_states))])
    return SegmentGraph(
        library=library,
        core=core.astype(np.int64),
        begin_bin=begin_state // n_classes,
        end_bin=end_state // n_classes,
        begin_state=begin_state,
        end_state=end_state,
        mirror_state=mirror,
        state_start=state_start.astype(np.int64),
        state_moves=state_moves,
        n_classes=n_classes,
        removed=removed,
    )
