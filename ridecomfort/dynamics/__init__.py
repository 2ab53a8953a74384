"""The dynamics layer: what a linear system does.

===================  ============================================================
:mod:`.statespace`   the paper's state form (eq. 3) and outputs as state-space matrices
:mod:`.modes`        natural frequencies, damping ratios, mode shapes and their names
:mod:`.static`       the static state under the weights: wheel loads, deflections, forces
:mod:`.simulate`     time responses to a road (exact, Runge-Kutta), lift-off
:mod:`.expm`         the matrix exponential of the exact method
:mod:`.frequency`    frequency responses, wheelbase filter, response spectra
:mod:`.quadrature`   Simpson in ln f, doubled until converged (spectra and r.m.s.)
:mod:`.figures`      the figures of a response an engineer reads: refined peaks, band r.m.s.
:mod:`.channels`     output channels: DOF, body points, suspension travel, tire forces
:mod:`.limits`       the plausible ranges of the options (speed, duration, frequencies, ...)
:mod:`.resources`    memory estimates and budgets, progress on a terminal
:mod:`.fit`          which vehicle a system belongs to (the road needs its geometry)
===================  ============================================================
"""
