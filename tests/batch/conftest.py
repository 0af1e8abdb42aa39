"""The batch tests' fixtures: a folder of small problems, and one local Dask cluster."""

from __future__ import annotations

import pytest
from batch_support import write_problems


@pytest.fixture
def problems(tmp_path):
    return write_problems(tmp_path)


@pytest.fixture(scope="module")
def client():
    """Two single-threaded worker processes on loopback, shared by a module's tests."""
    from tlplan.batch.runner import dask_client

    with dask_client(workers=2) as client:
        client.wait_for_workers(2, timeout=60)
        yield client
