"""Suite-wide guard: every test process, and every process it starts (CLI runs, Dask
workers, benchmark children), inherits a cap on its address space, so a runaway
allocation fails that test with MemoryError instead of taking the 24 GiB machine down
(CI runs as root).  The hostile-input suite sets tighter caps of its own."""

from __future__ import annotations

import resource

#: Address space of each test process (virtual: numba, numpy and Dask reserve more than they touch).
ADDRESS_SPACE_CAP = 8 * 2**30


def pytest_configure(config):
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    cap = ADDRESS_SPACE_CAP if hard == resource.RLIM_INFINITY else min(ADDRESS_SPACE_CAP, hard)
    if soft == resource.RLIM_INFINITY or soft > cap:
        resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
