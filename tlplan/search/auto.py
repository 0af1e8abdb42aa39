"""The default engine: start in plain Python, hand the search to the compiled kernel once it grows.

Most searches with the admissible heuristic expand a few thousand states, which
:mod:`tlplan.search.python_astar` does in milliseconds -- less than importing
numba and loading the kernel (about 0.45 s), far less than compiling it (10-20
s on a 2-core machine).  A search that keeps going is handed over, from where it
stands, to :mod:`tlplan.search.kernel`:

* after :data:`HANDOFF_CACHED` expansions when numba's cache holds the kernel
  (:func:`tlplan.jitcache.is_cached`);
* after :data:`HANDOFF_COMPILE` expansions when it would have to be compiled:
  about as long in Python (some 100,000 expansions a second) as the compile
  takes (10-15 s), the ski-rental rule -- a search that needs the kernel takes
  at most about twice what it would with the kernel compiled from the start,
  and one that ends before never compiles.

Both engines keep the same store and do the same arithmetic, so the plan, J and
the counts of expanded and pushed states are the kernel's, whichever ran.
``extra["engine"]`` says what did: ``"python"`` or ``"python+kernel"``.
"""

from __future__ import annotations

import time

from tlplan import jitcache
from tlplan.search import python_astar
from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.limits import BUDGET, LimitWatch, run_in_chunks
from tlplan.search.task import ProductTask, SearchResult

#: Expansions in Python before the hand-off when the kernel is cached (Python: some 40 ms).
HANDOFF_CACHED = 4096
#: Expansions in Python before the hand-off when the kernel must first be compiled (~10 s).
HANDOFF_COMPILE = 1_000_000


def handoff_after() -> int:
    """After how many expansions this process would hand a search to the kernel."""
    return HANDOFF_CACHED if jitcache.is_cached("kernel") else HANDOFF_COMPILE


def search(task: ProductTask, h: HeuristicTable, watch: LimitWatch) -> SearchResult:
    """A* with heuristic ``h`` on ``task``: Python first, then the kernel if the search grows."""
    t0 = time.perf_counter()
    run = python_astar.Search(task, h)
    # The cache is asked only once the search outgrows the smaller bound: most never do.
    code, limit = run_in_chunks(run.step, run.progress, watch, python_astar.CHUNK, until=HANDOFF_CACHED)
    if code == BUDGET and limit is None:
        code, limit = run_in_chunks(run.step, run.progress, watch, python_astar.CHUNK, until=handoff_after())
    python_s = time.perf_counter() - t0
    if code != BUDGET or limit is not None:
        result = run.result(code, limit, python_s)
        result.extra["engine"] = "python"
        return result
    from tlplan.search import kernel

    result = kernel.search(task, h, watch, resume=run)
    result.runtime_s += python_s
    result.extra.update(engine="python+kernel", handoff_expanded=run.expanded)
    return result
