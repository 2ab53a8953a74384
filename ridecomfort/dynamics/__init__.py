"""The dynamics layer: what a linear system does.

===================  ============================================================
:mod:`.statespace`   the paper's state form (eq. 3) and outputs as state-space matrices
:mod:`.modes`        natural frequencies, damping ratios, mode shapes
:mod:`.simulate`     time responses to a road (exact, Runge-Kutta)
:mod:`.frequency`    frequency responses, wheelbase filter, response spectra
:mod:`.channels`     output channels: DOF, body points, suspension travel, tire forces
:mod:`.fit`          which vehicle a system belongs to (the road needs its geometry)
===================  ============================================================
"""
