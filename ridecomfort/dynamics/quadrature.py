"""Integrals over bands of several decades: Simpson's rule in ln f, refined until converged.

A response PSD to a road spans decades and falls off as a power of f, so
it is integrated in ``u = ln f``: ``int_a^b g(f) df = int g(e^u) e^u du``,
by the composite Simpson rule on every segment (the segments end where the
integrand may jump: band edges), starting at ``start`` points per decade
and doubling until the largest relative change of any integral between two
doublings is below ``rtol``.  A doubling keeps the nodes it has and adds the
midpoints, so each refinement costs as many evaluations as the grid had.
Simpson's error falls 16-fold per doubling, so the last change bounds the
error of the result by about 1/15 of it.  If ``max_per_decade`` is reached
first, the result is returned with ``converged=False`` and its last change
(the caller decides: warn and report the bound, or refuse).

Used by the frequency-domain comfort integral
(:mod:`ridecomfort.comfort.frequency_domain`) and the r.m.s. of
``ridecomfort frf --road-class``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .resources import progress

__all__ = ["LogIntegral", "log_simpson"]


@dataclass(frozen=True, eq=False)
class LogIntegral:
    """The result of :func:`log_simpson`.

    Attributes
    ----------
    values : ndarray, shape (k,)
        ``int g df`` over the segments, per column of g.
    freqs : ndarray, shape (n,), Hz
        The nodes of the final grid, ascending within each segment.
    integrand : ndarray, shape (n, k)
        g at the nodes.
    weights : ndarray, shape (n,)
        Simpson weights for ``int g df`` (``weights @ integrand == values``).
    points_per_decade : int
    rel_change : float
        Largest relative change of a value on the last doubling (inf if none).
    converged : bool
        ``rel_change < rtol``.
    """

    values: np.ndarray
    freqs: np.ndarray
    integrand: np.ndarray
    weights: np.ndarray
    points_per_decade: int
    rel_change: float
    converged: bool


def _intervals(a: float, b: float, per_decade: int) -> int:
    """Even number of Simpson intervals of [a, b] at `per_decade` points per decade."""
    return max(2, 2 * math.ceil(0.5 * per_decade * math.log10(b / a)))


def _weights(u: np.ndarray) -> np.ndarray:
    """Simpson weights in u for int g(e^u) e^u du on a uniform grid u (odd length)."""
    n = u.size - 1
    h = (u[-1] - u[0]) / n
    w = np.ones(n + 1)
    w[1:-1:2] = 4.0
    w[2:-1:2] = 2.0
    return w * h / 3.0


def log_simpson(func: Callable[[np.ndarray], np.ndarray], segments: Sequence[tuple[float, float]],
                *, rtol: float, start: int = 200, max_per_decade: int = 51200,
                label: str = "integrating") -> LogIntegral:
    """``int g(f) df`` over `segments` by Simpson's rule in ln f, doubled until converged.

    Parameters
    ----------
    func : callable
        ``func(f)`` for a 1-D array of frequencies (Hz, > 0) returns g at
        them, shape (n,) or (n, k).
    segments : sequence of (a, b), Hz
        ``0 < a < b``; the integral is the sum over them.  g is evaluated at
        both ends of every segment.
    rtol : float
        Convergence: largest relative change of a value between doublings.
    start, max_per_decade : int
        Points per decade of the first grid, and the refinement limit.
    label : str
        Shown by a progress reporter (:func:`ridecomfort.dynamics.resources.progress`).

    Returns
    -------
    LogIntegral
    """
    segs = [(float(a), float(b)) for a, b in segments if b > a]
    if not segs:
        return LogIntegral(np.zeros(0), np.zeros(0), np.zeros((0, 0)), np.zeros(0), start,
                           math.inf, False)
    ppd = int(start)
    nodes = []      # per segment: (u grid, g values)
    for a, b in segs:
        u = np.linspace(math.log(a), math.log(b), _intervals(a, b, ppd) + 1)
        nodes.append([u, None])
    for node, (a, b) in zip(nodes, segs, strict=True):
        f = np.exp(node[0])
        f[0], f[-1] = a, b
        node[1] = np.asarray(func(f), dtype=float)
    prev = None
    change = math.inf
    steps = max(1, round(math.log2(max(max_per_decade / start, 1.0))))
    done = 0
    while True:
        values = np.atleast_1d(np.asarray(sum((_weights(u) * np.exp(u)) @ g
                                              for u, g in nodes), dtype=float))
        if prev is not None:
            scale = max(float(np.max(np.abs(values))), 1e-300)
            change = float(np.max(np.abs(values - prev)
                                  / np.maximum(np.abs(values), 1e-12 * scale)))
            if change < rtol:
                break
        if 2 * ppd > max_per_decade:
            break
        prev, ppd = values, 2 * ppd
        done += 1
        progress(label, min(done / steps, 0.99))
        for node in nodes:
            u, g = node
            mid = 0.5 * (u[:-1] + u[1:])
            gm = np.asarray(func(np.exp(mid)), dtype=float)
            uu = np.empty(2 * u.size - 1)
            uu[0::2], uu[1::2] = u, mid
            gg = np.empty((uu.size,) + g.shape[1:])
            gg[0::2], gg[1::2] = g, gm
            node[0], node[1] = uu, gg
    freqs, weights, values_g = [], [], []
    for (u, g), (a, b) in zip(nodes, segs, strict=True):
        f = np.exp(u)
        f[0], f[-1] = a, b
        freqs.append(f)
        weights.append(_weights(u) * np.exp(u))
        values_g.append(g if g.ndim == 2 else g[:, None])
    return LogIntegral(values, np.concatenate(freqs), np.concatenate(values_g),
                       np.concatenate(weights), ppd, change, change < rtol)
