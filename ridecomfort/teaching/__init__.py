"""The teaching layer: the paper's induction argument made visible.

==================  ================================================================
:mod:`.explain`     one vehicle's block layout, every member traced to its element
:mod:`.induction`   the paper's sequence 4 -> 6 -> 8 wheels, 0 -> 2 added masses, claims checked
:mod:`.paper`       every matrix the paper prints, compared with the derivation
:mod:`.html`        self-contained HTML pages of the induction and of an explanation
==================  ================================================================
"""
