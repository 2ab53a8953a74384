"""``--workers`` and ``--scheduler`` (Dask), and the progress bar of long commands."""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any

__all__ = ["add_cluster_arguments", "client_for", "positive_int", "progress_bar", "CLUSTER_HELP"]

CLUSTER_HELP = """\
distributed (pip install 'ridecomfort[distributed]'):
  --workers K          start a local Dask cluster of K worker processes for this command
  --scheduler ADDRESS  use a running Dask cluster, e.g. tcp://10.0.0.5:8786
                       (there: 'dask scheduler' and 'dask worker ADDRESS --nthreads 1'
                       on each machine, with the same ridecomfort version installed)
  The results are the same as without them, for the same seed."""


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def add_cluster_arguments(parser: argparse.ArgumentParser) -> None:
    """``--workers K`` and ``--scheduler ADDRESS``."""
    parser.add_argument("--workers", type=positive_int, metavar="K",
                        help="run on a local Dask cluster of K worker processes "
                        "(needs pip install 'ridecomfort[distributed]')")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="run on the Dask cluster of this scheduler, e.g. tcp://host:8786")


@contextlib.contextmanager
def client_for(args: argparse.Namespace) -> Iterator[Any]:
    """The Dask client of ``--workers``/``--scheduler`` for a ``with`` block, or None."""
    from ..parallel import cluster

    with cluster(workers=getattr(args, "workers", None),
                 scheduler=getattr(args, "scheduler", None)) as client:
        yield client


def progress_bar(unit: str, *, stream: Any = None) -> Callable[[int, int], None] | None:
    """``progress(done, total)`` drawing a bar on stderr, or None when stderr is no terminal."""
    stream = sys.stderr if stream is None else stream
    if not stream.isatty():
        return None
    start = time.perf_counter()

    def progress(done: int, total: int) -> None:
        width = 30
        filled = int(width * done / total) if total else width
        rate = done / max(time.perf_counter() - start, 1e-9)
        end = "\n" if done >= total else ""
        stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} "
                     f"({rate:.1f} {unit}/s){end}")
        stream.flush()

    return progress
