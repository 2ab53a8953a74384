"""The teaching layer: the paper's induction argument made visible.

Read from the bottom up: :mod:`.elements` says what every symbol of a
vehicle stands for, from the formal side's parameter table; :mod:`.explain`
traces one vehicle's members to its elements; :mod:`.sequence`,
:mod:`.increment` and :mod:`.claims` are the parts of the induction walk
that :mod:`.induction` puts together; :mod:`.paper` checks what the paper
prints; :mod:`.html` turns the walk and an explanation into pages.

=========================  ======================================================================
:mod:`.elements`           each symbol's element, quantity and name, from the parameter table;
                           the coordinates by element; a term traced to its element
:mod:`.explain`            one vehicle's block layout, every member traced to its element
:mod:`.explain_render`     an explanation as text, Markdown, LaTeX, Jupyter
:mod:`.sequence`           the paper's sequence of generic vehicles, its route, rows by element
:mod:`.increment`          what a step adds; the closed form read off the formal side's block rules
:mod:`.claims`             the paper's structural claims, checked at one step
:mod:`.induction`          the walk 4 -> 6 -> 8 wheels, 0 -> 2 added masses: steps and verdicts
:mod:`.induction_render`   a walk as text, Markdown, LaTeX, JSON
:mod:`.paper`              every matrix the paper prints, compared with the derivation
:mod:`.html`               self-contained HTML pages of the induction and of an explanation
=========================  ======================================================================
"""
