"""Process-wide guards of one command-line run: signals that end it cleanly, and
``--time-limit`` / ``--memory-limit`` over all of it.

SIGINT and SIGTERM raise :class:`Interrupted` (a ``KeyboardInterrupt``) in the
main thread, so ``finally`` blocks remove temporary files and the CLI exits
130 or 143.  While a search runs its chunks (:func:`deferred`) a signal is only
recorded, and the engine asks :func:`pending` between chunks: an exception
raised while numba's dispatcher returns from compiled code would surface as a
``SystemError``.  A second signal during a deferred section raises at once.

A :class:`RunBudget` raises :class:`~tlplan.errors.LimitError` when the whole run
(loading, translation, product, precomputation) outlasts its time or grows its
resident memory past its limit; the search checks the same budget itself between
chunks (:meth:`RunBudget.search_limits`), so a limit reached there ends with
the search's statistics.
"""

from __future__ import annotations

import contextlib
import signal
import threading
import time

from tlplan.errors import LimitError

#: Seconds between two looks at the resident memory.
MEMORY_POLL_S = 0.02
#: States an automaton (the DFA, the relaxed product) may have unless ``--max-states`` says otherwise.
DEFAULT_MAX_STATES = 50_000


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM; ``exit_code`` is 128 + the signal number (130, 143)."""

    def __init__(self, signum: int = signal.SIGINT):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.exit_code = 128 + signum


class _State:
    deferring = 0
    signal: int | None = None  # a signal that arrived while deferred
    limit: str | None = None  # a limit reached while deferred (or the memory watcher's finding)
    budget: RunBudget | None = None


_state = _State()


def install_signal_handlers() -> None:
    """SIGINT and SIGTERM raise :class:`Interrupted` (or are recorded while deferred)."""
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, _on_signal)


def _on_signal(signum, frame) -> None:
    if _state.deferring and _state.signal is None:
        _state.signal = signum
        return
    raise Interrupted(signum)


@contextlib.contextmanager
def deferred():
    """Inside, signals and limits are recorded for :func:`pending` instead of raising."""
    _state.deferring += 1
    try:
        yield
    finally:
        _state.deferring -= 1


@contextlib.contextmanager
def clock_paused():
    """Inside (compiling numba code), the run's time limit does not run: as the
    search's own clock, it counts loading, building and searching, not compiling."""
    remaining = signal.setitimer(signal.ITIMER_REAL, 0)[0] if _state.budget is not None else 0.0
    try:
        yield
    finally:
        if remaining > 0:
            signal.setitimer(signal.ITIMER_REAL, remaining)


def pending() -> str | None:
    """``"interrupt"`` after a signal, ``"time"`` / ``"memory"`` after a run limit, else None."""
    if _state.signal is not None:
        return "interrupt"
    return _state.limit


def raise_interrupt() -> None:
    """Raise the :class:`Interrupted` of the signal :func:`pending` reported."""
    raise Interrupted(_state.signal or signal.SIGINT)


class RunBudget:
    """Time and memory limits over a whole run, from the moment it is started.

    Parameters
    ----------
    time_s : float, optional
        Wall-clock seconds.
    memory_mb : float, optional
        Megabytes of growth of the process's resident set since :meth:`start`.
    """

    def __init__(self, time_s: float | None = None, memory_mb: float | None = None):
        self.time_s, self.memory_mb = time_s, memory_mb
        self.started = time.perf_counter()
        self.rss0: int | None = None
        self._stop = threading.Event()
        self._watcher: threading.Thread | None = None

    def __enter__(self) -> RunBudget:
        self.started = time.perf_counter()
        if self.memory_mb is not None:  # psutil only for a memory limit
            import psutil

            self._process = psutil.Process()
            self.rss0 = self._process.memory_info().rss
        _state.budget, _state.limit = self, None
        if self.time_s is not None or self.memory_mb is not None:  # the memory watcher signals SIGALRM too
            signal.signal(signal.SIGALRM, self._on_alarm)
        if self.time_s is not None:
            signal.setitimer(signal.ITIMER_REAL, max(self.time_s, 1e-6))
        if self.memory_mb is not None:
            self._watcher = threading.Thread(target=self._watch_memory, name="tlplan-memory", daemon=True)
            self._watcher.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        if self._watcher is not None:
            self._watcher.join()
        if self.time_s is not None or self.memory_mb is not None:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, signal.SIG_IGN)
        _state.budget = None

    def search_limits(self, max_expanded: int | None = None):
        """The search's :class:`~tlplan.search.limits.Limits`: what is left of this budget."""
        from tlplan.search import Limits

        return Limits(
            time_s=self.time_s,
            max_expanded=max_expanded,
            memory_mb=self.memory_mb,
            started=self.started,
            rss0=self.rss0,
        )

    def used_mb(self) -> float:
        return (self._process.memory_info().rss - self.rss0) / 1e6

    def _watch_memory(self) -> None:
        limit, main = self.memory_mb or 0.0, threading.main_thread().ident or 0
        while not self._stop.wait(MEMORY_POLL_S):
            if self.used_mb() > limit:
                _state.limit = "memory"
                signal.pthread_kill(main, signal.SIGALRM)
                return

    def _on_alarm(self, signum, frame) -> None:
        limit = _state.limit or "time"
        if _state.deferring:
            _state.limit = limit
            return
        raise limit_error(limit, self)


def limit_error(limit: str, budget: RunBudget | None = None) -> LimitError:
    """The :class:`LimitError` of ``limit`` (``"time"``, ``"memory"``, ``"states"``)."""
    if limit == "time" and budget is not None:
        return LimitError(f"limit: --time-limit {budget.time_s:g} s reached", "time")
    if limit == "memory" and budget is not None:
        return LimitError(f"limit: --memory-limit {budget.memory_mb:g} MB reached", "memory")
    return LimitError(f"limit: {limit} limit reached", limit)


def states_limit(what: str, max_states: int) -> LimitError:
    """The :class:`LimitError` of an automaton that outgrows ``max_states``."""
    return LimitError(
        f"limit: the {what} would have more than {max_states:,} states (raise --max-states to allow more)", "states"
    )
