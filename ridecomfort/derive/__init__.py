"""The derivation layer: M, B, C two independent ways, and their cross-check.

=====================  ==========================================================
formal side            the paper's block pattern, eqs. (4)-(10)
:mod:`.parameters`     the formal side's parameters: numbers or symbols, per element
:mod:`.assembly`       the block rules, filled per topology layout
:mod:`.batch`          the same layout with a batch axis: many parameter sets at once
energy side            the physics and Lagrange's equation
:mod:`.energy`         T, Pi, R written from the elements, through :mod:`lagrange`
both                   (they never import each other: an import-linter contract)
:mod:`.crosscheck`     formal against energy, entry by entry
:mod:`.family`         random vehicles for property tests and ``check --family``
=====================  ==========================================================
"""
