"""Running cells on Dask -- a local cluster of worker processes or a running scheduler --
or one after another in this process, and yielding their rows as they finish."""

from __future__ import annotations

import contextlib
import logging
import signal
from collections.abc import Iterable, Iterator

from tlplan.batch.campaign import Cell
from tlplan.batch.cell import run_cell
from tlplan.errors import MissingDependencyError, TlplanError
from tlplan.report.rows import COLUMNS

#: How long to wait for a scheduler given by ``--scheduler``, seconds.
CONNECT_TIMEOUT_S = 10


class SchedulerError(TlplanError):
    """A Dask scheduler that cannot be reached."""


def require_distributed():
    """The ``distributed`` module, or a message saying how to install it."""
    try:
        import distributed
    except ImportError:
        raise MissingDependencyError(
            "this needs Dask's distributed scheduler: pip install 'tlplan[batch]' (or pip install distributed)"
        ) from None
    return distributed


@contextlib.contextmanager
def dask_client(workers: int | None = None, scheduler: str | None = None):
    """A Dask client: on ``scheduler`` (``tcp://HOST:PORT``) if given, else on a new
    local cluster of ``workers`` single-threaded processes on the loopback interface.

    The local workers ignore Ctrl-C (they inherit an ignored SIGINT): the campaign's
    process alone decides what an interrupt does, and closes them.
    """
    distributed = require_distributed()
    with contextlib.ExitStack() as stack:
        if scheduler is not None:
            try:
                client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S)
            except (OSError, TimeoutError) as err:
                raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: {err}") from None
        else:
            previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
            try:
                cluster = distributed.LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    # the scheduler serves health checks over HTTP even without a dashboard: on a free
                    # loopback port, not on 8787, which another cluster on the machine may hold
                    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                    silence_logs=logging.CRITICAL,  # a cell's failure is its row; shutdown chatter is noise
                )
            finally:
                signal.signal(signal.SIGINT, previous)
            stack.callback(cluster.close)
            client = distributed.Client(cluster)
        stack.callback(client.close)
        yield client


def inline_rows(cells: Iterable[Cell], cache_dir: str | None = None) -> Iterator[tuple[Cell, dict]]:
    """``(cell, row)`` for each of ``cells``, run one after another in this process."""
    for cell in cells:
        yield cell, run_cell(cell, cache_dir)


def dask_rows(client, cells: Iterable[Cell], cache_dir: str | None = None) -> Iterator[tuple[Cell, dict]]:
    """``(cell, row)`` for each of ``cells``, run on ``client``'s workers, in the order they finish.

    A cell whose worker died (Dask retries it on another first) is a row with
    status ``error``.  Closing the iterator early -- Ctrl-C -- cancels the cells
    not yet done.
    """
    from distributed import as_completed

    futures = {}
    for cell in cells:
        if cell.error is not None:  # nothing to send: its problem did not load
            yield cell, run_cell(cell, cache_dir)
            continue
        futures[client.submit(run_cell, cell, cache_dir, pure=False)] = cell
    try:
        for future in as_completed(futures):
            cell = futures[future]
            try:
                row = future.result()
            except Exception as err:  # KilledWorker, a lost connection: the cell, not the campaign, fails
                row = lost_row(cell, err)
            yield cell, row
    finally:
        client.cancel(list(futures))


def cluster_rows(
    cells: list[Cell], workers: int | None = None, scheduler: str | None = None, cache_dir: str | None = None
) -> Iterator[tuple[Cell, dict]]:
    """:func:`dask_rows` on a client of :func:`dask_client`, started only when there are cells to run."""
    if not cells:
        return
    with dask_client(workers, scheduler) as client:
        yield from dask_rows(client, cells, cache_dir)


def lost_row(cell: Cell, err: Exception) -> dict:
    """The row of a cell whose worker was lost."""
    message = f"{type(err).__name__}: {err}" if str(err) else type(err).__name__
    return dict.fromkeys(COLUMNS) | cell.params() | {"status": "error", "error": f"worker lost ({message})"}
