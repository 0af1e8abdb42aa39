"""Heuristics, each its own module, all compiled to one :class:`HeuristicTable` form.

* ``zero``: h = 0 (Dijkstra; optimal).
* ``paper``: gamma * d_min(q) (the paper's eq. 3; fast, not optimal).
* ``admissible``: distances to the nodes that move the PA (optimal; the default).
"""

from tlplan.search.heuristics.table import HeuristicTable

__all__ = ["HeuristicTable"]
