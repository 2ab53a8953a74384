"""The matrix exponential of the exact time response: balanced, then Padé 13.

:func:`expm` is what :mod:`ridecomfort.dynamics.simulate` uses for its hold
matrices (its docstring says why it is ours and not ``scipy.linalg.expm``,
with the measurements); :func:`balance` the diagonal scaling before it.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["expm", "balance"]


#: Padé [13/13] coefficients b_0 ... b_13 and the largest 1-norm theta_13 for which
#: it meets double precision (Higham 2005, Table 2.3 and eq. 2.3).
_PADE13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
           1187353796428800.0, 129060195264000.0, 10559470521600.0, 670442572800.0,
           33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152


def expm(X: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring with the [13/13] Padé approximant.

    The algorithm of N. J. Higham, "The scaling and squaring method for the
    matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005,
    pp. 1179-1193 (Algorithm 2.3, degree 13 only), after balancing
    (:func:`balance`: the squarings follow the balanced norm, which keeps a
    stiff hold matrix accurate), with numpy's products.  The tests check it
    against exact exponentials, a 40-digit one of a stiff hold matrix, and
    scipy's.

    It is here, not ``scipy.linalg.expm``, because numpy and scipy link
    separate OpenBLAS builds with separate thread pools, and a simulation
    alternates between them (the exponential, then numpy's products).
    ``python -m benchmarks.expm`` measures ``simulate`` called 10 times
    back to back (a bump, 2 s at 1 kHz) with each exponential, side by side;
    three runs on 2 cores shared with other work (load 3 to 5, spreads of
    40-500 %), ``benchmarks/results/2026-12-15-expm.txt``:

    - default thread pools (what a caller gets): scipy's made ``simulate``
      slower in 8 of 9 cases, 1.6-5.5x at 23 and 35 DOF, 2.1-3.4x at 11 DOF
      in two runs (0.89x, i.e. faster, in the quietest one);
    - under ``threadpoolctl.threadpool_limits(1)`` around the loop, scipy's
      is faster in every case: ``simulate`` 1.1-2.1x, the exponential alone
      (54 to 102 square) 1.6-4.6x; and ``simulate`` itself is then 1.8-6.6x
      faster at 23-35 DOF than on the default pools;
    - scipy's with the pools held at one thread for its own call only
      (threadpoolctl, 13 us per call) is about as fast as this one
      (0.44-1.7x of its time).

    So the gain is real for the default configuration (from 11 DOF up), not
    under a thread limit; the alternative that would serve both needs
    threadpoolctl at run time, and on a loaded machine the larger gain is
    to limit the BLAS threads of the whole simulation.
    """
    X, scale = balance(X)
    b = _PADE13
    norm = float(np.linalg.norm(X, 1))
    s = max(0, math.ceil(math.log2(norm / _THETA13))) if norm > _THETA13 else 0
    X = X / 2.0**s
    eye = np.eye(X.shape[0])
    X2 = X @ X
    X4 = X2 @ X2
    X6 = X2 @ X4
    U = X @ (X6 @ (b[13] * X6 + b[11] * X4 + b[9] * X2)
             + b[7] * X6 + b[5] * X4 + b[3] * X2 + b[1] * eye)
    V = X6 @ (b[12] * X6 + b[10] * X4 + b[8] * X2) + b[6] * X6 + b[4] * X4 + b[2] * X2 \
        + b[0] * eye
    F = np.linalg.solve(V - U, V + U)
    for _ in range(s):
        F = F @ F
    return F * (scale[:, None] / scale[None, :])


def balance(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``D^-1 X D`` with D = diag(`scale`), powers of 2, rows and columns of like size.

    The exponential of a balanced matrix needs fewer squarings, and its error
    follows the smaller norm: ``e^X = D e^(D^-1 X D) D^-1`` (the scaling is
    exact in binary).  LAPACK's gebal without permutations, through
    ``scipy.linalg.matrix_balance`` (level-1 operations only: no thread pool
    is woken, unlike scipy's matrix products).
    """
    from scipy.linalg import matrix_balance

    B, (scale, _) = matrix_balance(X, permute=False, separate=True)
    return B, scale
