"""Memory budget, up-front size estimates and progress of long computations.

Every size a user controls (samples of a time response, frequency points,
channels, the DOF count) is turned into an estimate of the bytes the
computation will hold at its peak *before* anything is allocated, and
compared with a budget: :func:`require` refuses it with the estimate, the
budget and the option that lowers it (``--duration: 20000001 samples need
about 31 GB, more than the memory budget of 1.2 GB (--max-memory); use a
shorter --duration or a larger --dt``).  The estimates are upper bounds of
the arrays the code keeps, with their temporaries; Python's own objects
(a JSON text of the result) are counted where a command makes them.

The budget is :data:`BUDGET_FRACTION` of the smaller of the memory the
system has available (``MemAvailable`` of ``/proc/meminfo``, else the
physical memory) and the address space the process may still map
(``RLIMIT_AS`` minus what it maps already, when a limit is set).  The
command line's ``--max-memory`` sets it for one run (:func:`memory_budget`).

Progress: a computation calls :func:`progress` with its fraction done; a
reporter installed by :func:`reporting` (the command line installs one
writing to a terminal's stderr) shows it.  Without one the call costs a
context-variable lookup.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import os
import re
import time
from collections.abc import Callable, Iterator
from typing import Any

from ..exceptions import InputError

__all__ = ["BUDGET_FRACTION", "budget", "default_budget", "format_bytes", "memory_budget",
           "parse_size", "progress", "reporting", "require", "simulate_bytes",
           "frequency_bytes", "road_bytes"]

#: Share of the available memory (and of the address space left) one run may plan to use.
BUDGET_FRACTION = 0.5
#: Smallest budget ``--max-memory`` accepts, bytes.
MIN_BUDGET = 1 << 20

_BUDGET: contextvars.ContextVar[int | None] = contextvars.ContextVar("ridecomfort_budget",
                                                                     default=None)
_REPORTER: contextvars.ContextVar[Callable[[str, float], None] | None] = \
    contextvars.ContextVar("ridecomfort_progress", default=None)


def _meminfo(key: str) -> int | None:
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def _mapped() -> int:
    """Bytes of address space the process maps now (``VmSize``), 0 if unknown."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("VmSize:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return 0


def default_budget() -> int:
    """:data:`BUDGET_FRACTION` of the memory available to this process, bytes (module docstring)."""
    limits = []
    avail = _meminfo("MemAvailable")
    if avail is None:
        with contextlib.suppress(ValueError, OSError, AttributeError):
            avail = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    if avail:
        limits.append(avail)
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
        if soft != resource.RLIM_INFINITY and soft > 0:
            limits.append(max(soft - _mapped(), 0))
    except (ImportError, ValueError, OSError):
        pass
    if not limits:
        return 1 << 30
    return max(int(BUDGET_FRACTION * min(limits)), MIN_BUDGET)


def budget() -> int:
    """The memory budget of this run, bytes: ``--max-memory``, else :func:`default_budget`."""
    value = _BUDGET.get()
    return default_budget() if value is None else value


@contextlib.contextmanager
def memory_budget(nbytes: int | None) -> Iterator[None]:
    """Use `nbytes` as the budget inside the block (None: the default)."""
    token = _BUDGET.set(nbytes)
    try:
        yield
    finally:
        _BUDGET.reset(token)


_UNITS = {"": 1, "B": 1, "K": 10**3, "KB": 10**3, "KIB": 1 << 10, "M": 10**6, "MB": 10**6,
          "MIB": 1 << 20, "G": 10**9, "GB": 10**9, "GIB": 1 << 30, "T": 10**12, "TB": 10**12,
          "TIB": 1 << 40}


def parse_size(text: str, *, where: str = "--max-memory") -> int:
    """A size in bytes from ``800M``, ``2G``, ``1.5GiB``, ``4000000000`` (SI: M = 10^6).

    Raises
    ------
    InputError
        Not of that form, or below 1 MiB or above 1 PB.
    """
    m = re.fullmatch(r"\s*(\d+(?:\.\d*)?|\.\d+)\s*([A-Za-z]*)\s*", str(text))
    unit = m.group(2).upper() if m else None
    if m is None or unit not in _UNITS:
        raise InputError(f"{where}: expected a size such as 800M, 2G or 1.5GiB, got {text!r}")
    value = float(m.group(1)) * _UNITS[unit]
    if not MIN_BUDGET <= value <= 1e15:
        raise InputError(f"{where}: must be from 1 MiB to 1 PB, got {text!r}")
    return int(value)


def format_bytes(n: float) -> str:
    """``1.2 GB``, ``350 MB``, ``12 kB`` (SI units)."""
    for unit, size in (("PB", 1e15), ("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= size:
            return f"{n / size:.2g} {unit}" if n < 10 * size else f"{n / size:.0f} {unit}"
    return f"{n:.0f} B"


def require(nbytes: float, *, what: str, option: str, remedy: str) -> None:
    """Refuse a computation whose estimate `nbytes` exceeds the budget, before it starts.

    Parameters
    ----------
    nbytes : float
        The estimate (may be astronomically large, or inf).
    what : str
        What needs it: ``"20000001 samples"``.
    option : str
        The option (or argument) the message starts with: ``"--duration"``.
    remedy : str
        What lowers it: ``"a shorter --duration or a larger --dt"``.

    Raises
    ------
    InputError
        ``"--duration: 20000001 samples need about 31 GB, more than the memory budget of
        1.2 GB (--max-memory); use a shorter --duration or a larger --dt"``.
    """
    limit = budget()
    if not nbytes <= limit:
        size = format_bytes(nbytes) if math.isfinite(nbytes) else "more than any machine has"
        raise InputError(f"{option}: {what} need about {size}, more than the memory budget of "
                         f"{format_bytes(limit)} (--max-memory); use {remedy}")


def simulate_bytes(samples: float, *, n_dof: int, n_inputs: int, n_channels: int,
                   method: str = "exact") -> float:
    """Peak bytes of a time response of `samples` samples (an upper bound).

    Per sample: the state (2 n_dof), q, q', q'' and their temporaries (6 n_dof),
    the road h, h' and the hold's four coefficients (6 n_inputs), the forcing
    (4 n_dof), the channels, and a copy of everything for a CSV (1 + 3 n_dof
    + channels); a Runge-Kutta solver keeps its own copy of the states (2
    n_dof more).  Plus the hold matrices: powers of Phi up to the record
    length and the exponential of the augmented matrix.
    """
    ns = 2 * n_dof
    per = 1 + 2 * ns + 6 * n_dof + 6 * n_inputs + n_channels + 1 + 3 * n_dof + n_channels
    if method != "exact":
        per += 2 * ns
    big = ns + 4 * n_inputs
    fixed = (max(math.log2(max(samples, 2.0)), 1.0) + 2) * ns * ns + 12 * big * big
    return 8.0 * (samples * per + fixed)


#: Largest block of frequencies solved at once, and the most bytes one block's work may take.
MAX_BLOCK, BLOCK_BYTES = 256, 64 << 20


def _block_work(n_dof: int, n_inputs: int, n_outputs: int) -> int:
    """Bytes of work per frequency of a block: a few (n_dof, n_dof) complex arrays."""
    return 16 * (4 * n_dof * n_dof + 4 * n_dof * n_inputs + 2 * n_outputs * n_dof)


def frequency_block(n_dof: int, n_inputs: int, n_outputs: int) -> int:
    """How many frequencies a frequency response solves at once: at most :data:`MAX_BLOCK`,
    and no more than :data:`BLOCK_BYTES` of work (a large vehicle solves fewer at a time)."""
    return max(1, min(MAX_BLOCK, BLOCK_BYTES // _block_work(n_dof, n_inputs, n_outputs)))


def frequency_bytes(points: float, *, n_dof: int, n_inputs: int, n_outputs: int,
                    n_tracks: int = 2) -> float:
    """Peak bytes of a frequency response at `points` frequencies (an upper bound).

    The responses kept (complex, per output and input, and per track after
    the wheelbase filter), their magnitude and phase, and the lists of a
    JSON text (about 100 B per number); the solves run in blocks of
    :func:`frequency_block` frequencies (fewer when there are fewer points).
    """
    per = 16 * (n_outputs * n_inputs + n_inputs * n_tracks + 2 * n_outputs * n_tracks) \
        + 16 * n_outputs + 200 * n_outputs + 8
    block = min(max(int(points), 1), frequency_block(n_dof, n_inputs, n_outputs))
    return float(points) * per + block * _block_work(n_dof, n_inputs, n_outputs)


def road_bytes(lines: float) -> float:
    """Peak bytes of an ISO 8608 road of `lines` harmonic lines per track (an upper bound).

    Building it holds about a dozen arrays of the lines (frequencies,
    amplitudes, phases of both tracks, the isotropic coherence), and
    evaluating it on a grid a chirp z-transform of the lines (complex, an FFT
    of at least ``lines + 4096`` points and its work arrays): 256 B per line
    bounds both.
    """
    return 256.0 * float(lines) + 16.0 * 4096 * 8


# -- progress ------------------------------------------------------------------------------

def progress(label: str, fraction: float) -> None:
    """Tell the reporter (if any) that `label` is `fraction` (0 ... 1) done."""
    report = _REPORTER.get()
    if report is not None:
        report(label, fraction)


@contextlib.contextmanager
def reporting(report: Callable[[str, float], None] | None) -> Iterator[None]:
    """Send :func:`progress` calls inside the block to `report(label, fraction)`."""
    token = _REPORTER.set(report)
    try:
        yield
    finally:
        _REPORTER.reset(token)


class TerminalProgress:
    """A one-line progress display on a terminal, redrawn by a background thread.

    Shown once a run has lasted `delay` seconds, redrawn every `interval`
    seconds with the last :func:`progress` label and fraction (and an
    estimate of the time left) or, before the first call, the time spent:
    a long computation shows it is alive even where it reports nothing.
    :meth:`close` stops the thread and clears the line.
    """

    def __init__(self, stream: Any, *, delay: float = 1.0, interval: float = 0.25):
        import threading

        self.stream = stream
        self.start = time.monotonic()
        self.delay = delay
        self.interval = interval
        self.label = "working"
        self.fraction: float | None = None
        self.shown = False
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="ridecomfort-progress",
                                        daemon=True)
        self._thread.start()

    def __call__(self, label: str, fraction: float) -> None:
        self.label, self.fraction = label, min(max(float(fraction), 0.0), 1.0)

    def _run(self) -> None:
        if self._stop.wait(self.delay):
            return
        while not self._stop.is_set():
            self._draw()
            self._stop.wait(self.interval)

    def _draw(self) -> None:
        elapsed = time.monotonic() - self.start
        fraction = self.fraction
        if fraction is None:
            text = f"{self.label} ({elapsed:.0f} s)"
        else:
            left = (f", about {elapsed * (1 - fraction) / fraction:.0f} s left"
                    if fraction > 0.02 else "")
            text = f"{self.label} {100 * fraction:.0f} %{left}"
        with self._lock:
            if self._stop.is_set():
                return
            with contextlib.suppress(OSError, ValueError):
                self.stream.write(f"\r\x1b[Kridecomfort: {text}")
                self.stream.flush()
                self.shown = True

    def close(self) -> None:
        """Stop redrawing and clear the line."""
        with self._lock:
            self._stop.set()
        self._thread.join(timeout=1.0)
        if self.shown:
            with contextlib.suppress(OSError, ValueError):
                self.stream.write("\r\x1b[K")
                self.stream.flush()
            self.shown = False
