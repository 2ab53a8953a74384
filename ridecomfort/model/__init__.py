"""The model layer: the vehicle description and the linear system it leads to.

=================  ===============================================================
:mod:`.vehicle`    the vehicle description (docs/CONTRACT.md section 3), validated where it enters
:mod:`.system`     ``M q'' + B q' + C q = Kh h + Bh h'``: matrices, DOF and input names, blocks
:mod:`.validate`   small checks of typed values (``where: rule, got value``)
=================  ===============================================================

Nothing here derives a matrix: both derivations (:mod:`ridecomfort.derive`)
start from this layer and share nothing else.
"""
