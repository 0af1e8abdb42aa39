"""Search limits and the watch that engines consult between chunks of work."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from tlplan import guard

#: What one chunk of search reports (the kernel returns the same codes).
BUDGET, FOUND, EXHAUSTED = 0, 1, 2
#: The next state's f exceeds the heuristic's bound (:attr:`HeuristicTable.bound`): widen it, search again.
BOUND = 3
#: The :class:`SearchResult` status of a final code.
STATUS = {FOUND: "found", EXHAUSTED: "infeasible", BUDGET: "limit", BOUND: "limit"}


@dataclass
class Limits:
    """When to give up (``None`` = no limit).

    Attributes
    ----------
    time_s : float, optional
        Wall-clock seconds of search (heuristic precomputation included,
        loading or compiling numba code not).
    max_expanded : int, optional
        Expansions.
    memory_mb : float, optional
        Megabytes of search memory: the larger of the engine's own arrays and
        the growth of the process's resident set since the search began.
    started : float, optional
        ``time.perf_counter()`` when the time counted against ``time_s`` began
        (default: when the search began); a whole run's budget sets it.
    rss0 : int, optional
        The resident set (bytes) the memory growth is counted from (default: at
        the search's start).
    """

    time_s: float | None = None
    max_expanded: int | None = None
    memory_mb: float | None = None
    started: float | None = None
    rss0: int | None = None


class LimitWatch:
    """Tells an engine which limit, if any, it has reached.

    Parameters
    ----------
    limits : Limits
    started : float
        ``time.perf_counter()`` when the work counted against ``time_s`` began.
    """

    def __init__(self, limits: Limits, started: float):
        self.limits = limits
        self.started = started if limits.started is None else limits.started
        if limits.memory_mb is not None:  # psutil only for a memory limit
            import psutil

            self._process = psutil.Process()
            self._rss0 = self._process.memory_info().rss if limits.rss0 is None else limits.rss0

    def exclude(self, seconds: float) -> None:
        """Do not count ``seconds`` just spent (compiling) against the time limit."""
        self.started += seconds

    def budget(self, expanded: int, chunk: int) -> int:
        """How many expansions the next chunk may do (at most ``chunk``)."""
        if self.limits.max_expanded is None:
            return chunk
        return max(0, min(chunk, self.limits.max_expanded - expanded))

    def reached(self, expanded: int, nbytes: int) -> str | None:
        """``"expanded"``, ``"time"`` or ``"memory"`` once that limit is reached, else ``None``."""
        lim = self.limits
        if lim.max_expanded is not None and expanded >= lim.max_expanded:
            return "expanded"
        if lim.time_s is not None and time.perf_counter() - self.started >= lim.time_s:
            return "time"
        if lim.memory_mb is not None:
            used = max(nbytes, self._process.memory_info().rss - self._rss0)
            if used > lim.memory_mb * 1e6:
                return "memory"
        return None


def run_in_chunks(
    step: Callable[[int], int],
    progress: Callable[[], tuple[int, int]],
    watch: LimitWatch,
    chunk: int,
    until: int | None = None,
) -> tuple[int, str | None]:
    """Call ``step(budget)`` until it finds a goal, runs dry, or a limit is reached.

    ``step`` expands at most ``budget`` states and returns :data:`FOUND`,
    :data:`EXHAUSTED` or :data:`BUDGET`; ``progress()`` gives ``(expanded,
    nbytes)`` so far.  Returns the last code and the limit reached (``None``,
    a :class:`LimitWatch` name, or ``"interrupt"`` after SIGINT/SIGTERM: the
    chunk in flight finishes first, so the statistics stay coherent, and no
    exception is raised while compiled code returns, see :mod:`tlplan.guard`).
    With ``until``, it also returns ``(BUDGET, None)`` once that many states are
    expanded (where the ``auto`` engine hands the search over).
    """
    with guard.deferred():
        while True:
            expanded, nbytes = progress()
            limit = guard.pending() or watch.reached(expanded, nbytes)
            if limit is not None:
                return BUDGET, limit
            if until is not None and expanded >= until:
                return BUDGET, None
            try:
                code = step(watch.budget(expanded, chunk if until is None else min(chunk, until - expanded)))
            except KeyboardInterrupt:
                return BUDGET, "interrupt"
            if code != BUDGET:
                return code, None
