"""``h0 = 0``: A* becomes Dijkstra over the product, the optimal baseline."""

from __future__ import annotations

import numpy as np

from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.task import ProductTask


def build(task: ProductTask) -> HeuristicTable:
    """The zero heuristic (admissible and consistent)."""
    return HeuristicTable.constant("zero", np.zeros(task.n_states), task.ts.n_nodes, admissible=True, consistent=True)
