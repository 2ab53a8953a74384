"""Work in chunks, in this process or on a Dask cluster (``dask.distributed``).

A campaign (``check --family``) or a sweep is a list of independent chunks of
work.  :func:`run_chunks` runs them one after the other here, or on the
workers of a :class:`dask.distributed.Client`, and returns their results in
chunk order, so what follows (merging, reporting) does not depend on where or
in which order the chunks ran.  :func:`cluster` gives the client of the
command line's ``--workers K`` (a local cluster of K processes, started and
closed with the command) or ``--scheduler ADDRESS`` (a running cluster).

Dask is optional: ``pip install 'ridecomfort[distributed]'``.  Without it,
asking for a cluster is an :class:`~ridecomfort.exceptions.InputError` that
says so; the serial path needs nothing.

On a real cluster: start a scheduler (``dask scheduler``, port 8786) and
workers on the machines (``dask worker tcp://HOST:8786 --nthreads 1``, one
per core: the work holds the GIL), each with this package installed at the
same version, then ``ridecomfort check --family 1000000 --scheduler
tcp://HOST:8786``.  Chunks carry only their arguments (a seed and a range of
indices, or a chunk of design points), never the results of other chunks.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from .exceptions import InputError

__all__ = ["INSTALL_HINT", "cluster", "require_dask", "run_chunks", "usable_cpus"]

#: What to install for ``--workers`` and ``--scheduler``.
INSTALL_HINT = "pip install 'ridecomfort[distributed]'"

#: Seconds to wait for a scheduler given by address.
CONNECT_TIMEOUT = 20.0


def usable_cpus() -> int:
    """CPUs this process may run on (``os.sched_getaffinity`` where there is one)."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def require_dask(where: str = "--workers") -> Any:
    """The ``distributed`` module, or an InputError with the install hint."""
    try:
        import distributed
    except ImportError:
        raise InputError(f"{where}: needs Dask (dask.distributed), which is not installed "
                         f"({INSTALL_HINT})") from None
    return distributed


@contextlib.contextmanager
def cluster(*, workers: int | None = None, scheduler: str | None = None,
            processes: bool = True) -> Iterator[Any]:
    """A Dask client for the duration of a ``with`` block, or None.

    Parameters
    ----------
    workers : int, optional
        Start a :class:`distributed.LocalCluster` of this many workers, one
        thread each (processes by default: the work holds the GIL), closed
        when the block ends.
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``) to connect to.
    processes : bool, optional
        Workers as processes (default) or threads of this process.

    Yields
    ------
    distributed.Client or None
        None when neither is given: run in this process.

    Raises
    ------
    InputError
        Both given, a worker count below 1, Dask not installed, no scheduler
        at the address.
    """
    if workers is not None and scheduler is not None:
        raise InputError("--workers and --scheduler: give one, not both (--workers starts a "
                         "local cluster, --scheduler uses a running one)")
    if workers is None and scheduler is None:
        yield None
        return
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise InputError(f"--workers: must be a whole number >= 1, got {workers!r}")
        distributed = require_dask("--workers")
        with distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                      processes=processes, dashboard_address=None) as lc, \
                distributed.Client(lc) as client:
            yield client
        return
    distributed = require_dask("--scheduler")
    if not str(scheduler).strip():
        raise InputError("--scheduler: the address is empty (e.g. tcp://127.0.0.1:8786)")
    try:
        client = distributed.Client(str(scheduler).strip(), timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"--scheduler: cannot connect to {scheduler!r} "
                         f"({exc.__class__.__name__}: {exc})") from None
    with client:
        yield client


def run_chunks(fn: Callable[..., Any], chunks: Sequence[tuple], *, client: Any = None,
               sizes: Sequence[int] | None = None,
               progress: Callable[[int, int], None] | None = None) -> list:
    """``[fn(*chunk) for chunk in chunks]``, here or on `client`'s workers, in chunk order.

    Parameters
    ----------
    fn : callable
        A module-level function (workers import it by name).
    chunks : sequence of tuple
        The arguments of each call.
    client : distributed.Client, optional
        Run the calls as Dask tasks (``client.submit``, ``pure=False``) and
        gather them; None runs them here, one after the other.
    sizes : sequence of int, optional
        Units of work per chunk (vehicles, points) for `progress`; default 1.
    progress : callable, optional
        ``progress(done, total)`` after each chunk completes, in units.

    Returns
    -------
    list
        The results in the order of `chunks`, wherever they ran.

    Raises
    ------
    Exception
        The first exception a chunk raised (the other tasks are cancelled).
    """
    sizes = [1] * len(chunks) if sizes is None else list(sizes)
    total = sum(sizes)
    done = 0
    if client is None:
        out = []
        for args, size in zip(chunks, sizes, strict=True):
            out.append(fn(*args))
            done += size
            if progress:
                progress(done, total)
        return out
    distributed = require_dask("client")
    futures = [client.submit(fn, *args, pure=False) for args in chunks]
    index = {f.key: k for k, f in enumerate(futures)}
    results: list = [None] * len(futures)
    try:
        for fut in distributed.as_completed(futures):
            results[index[fut.key]] = fut.result()     # re-raises a chunk's exception
            done += sizes[index[fut.key]]
            if progress:
                progress(done, total)
    except BaseException:
        client.cancel(futures)
        raise
    return results
