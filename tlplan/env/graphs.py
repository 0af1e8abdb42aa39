"""Graph helpers shared by the map loaders: strong components and great-circle lengths."""

from __future__ import annotations

import numpy as np

from tlplan.env.ts import TransitionSystem, arc_fields, csr_from_arcs, select_arcs

#: Mean Earth radius in metres, the value osmnx uses.
EARTH_RADIUS_M = 6_371_009.0


def largest_strong_component(n: int, tails: np.ndarray, heads: np.ndarray) -> np.ndarray:
    """Boolean mask of the nodes in the largest strongly connected component.

    The planner keeps only this component: a start in a dead-end part of a
    map would make most tasks infeasible.  Ties go to the component with the
    smallest label, which scipy numbers deterministically.
    """
    from scipy.sparse import coo_matrix  # imported here: scipy costs the start-up of grid problems
    from scipy.sparse.csgraph import connected_components

    if n == 0:
        return np.zeros(0, dtype=bool)
    adjacency = coo_matrix((np.ones(len(tails)), (tails, heads)), shape=(n, n)).tocsr()
    _, component = connected_components(adjacency, directed=True, connection="strong")
    return component == np.argmax(np.bincount(component))


def great_circle(lat1: np.ndarray, lon1: np.ndarray, lat2: np.ndarray, lon2: np.ndarray) -> np.ndarray:
    """Haversine distance in metres between points given in degrees (as osmnx computes it)."""
    phi1, phi2 = np.radians(lat1), np.radians(lat2)
    d_phi = phi2 - phi1
    d_lambda = np.radians(lon2) - np.radians(lon1)
    h = np.sin(d_phi / 2) ** 2 + np.cos(phi1) * np.cos(phi2) * np.sin(d_lambda / 2) ** 2
    return 2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(np.clip(h, 0.0, 1.0)))


def strong_part(ts: TransitionSystem) -> TransitionSystem:
    """``ts`` restricted to its largest strongly connected component (labels are not kept)."""
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    keep = largest_strong_component(ts.n_nodes, tails, ts.indices)
    renumber = np.cumsum(keep) - 1
    arc_in = np.flatnonzero(keep[tails] & keep[ts.indices])
    indptr, indices, weights, arcs = csr_from_arcs(
        int(keep.sum()), renumber[tails[arc_in]], renumber[ts.indices[arc_in]], ts.weights[arc_in], with_arcs=True
    )
    keys = ts.keys[keep] if isinstance(ts.keys, np.ndarray) else [k for k, kept in zip(ts.keys, keep.tolist()) if kept]
    return TransitionSystem(
        indptr,
        indices,
        weights,
        keys=keys,
        pos=ts.pos[keep],
        kind=ts.kind,
        meta={k: v for k, v in ts.meta.items() if not k.startswith("_")},  # memos of the whole graph do not carry
        **select_arcs(arc_fields(ts), arc_in[arcs]),
    )
