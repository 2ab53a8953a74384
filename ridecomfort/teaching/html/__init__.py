"""Self-contained HTML pages: the induction walk and a vehicle's explanation.

Two pages for a lecture or for self-study, each one file that opens offline
(no network: inline CSS, one small inline script, no fonts, images or
scripts from elsewhere; a Content-Security-Policy in the page forbids any
fetch):

- :func:`induction_page` shows an :class:`~ridecomfort.teaching.induction.InductionReport`
  (the paper's sequence 4 -> 6 -> 8 wheels, 0 -> 1 -> 2 added masses,
  section 2): a step selector; per step the 3 x 3 block grids of C, M, B
  (and the road matrices Kh, Bh) drawn to scale with n, p, m, the blocks
  that are new or gain members highlighted by colour *and* pattern *and*
  label; every member with its formula and the element it comes from (on
  hover, focus or click, and in a list that needs no script); every claim
  with its PASS / FAIL / COND / N/A verdict and its evidence or
  counter-example; and a table of the claims over all steps.
- :func:`explain_page` shows an :class:`~ridecomfort.teaching.explain.Explanation`
  (paper eqs. 4 and 10): the block layout, the grids of M, B, C, the
  symbols element by element, every submatrix with each member traced to its
  element, and the cross-check of the block pattern against Lagrange's
  equation (:func:`ridecomfort.crosscheck`), numeric and, for vehicles up to
  :data:`SYMBOLIC_LIMIT` coordinates, symbolic, with the verdict entry by
  entry.

Formulas are HTML built from the sympy expression tree
(:func:`formula_html`, :mod:`.formula`), symbols written as the paper writes
them with the names of the vehicle's parameter table.

Without the script every step is listed one after the other and every
member is in a visible list; with it the page shows one step at a time
(tabs: arrow keys, Home, End; a URL fragment ``#step=3`` selects step 3 on
load), moves through a grid with the arrow keys, and shows a member's
formula and source beside the grid.  Colours are paired with patterns and
glyphs (new: blue, hatched, ``●``; gains: orange, dotted, ``+``), so no
information is carried by red against green.

==================  ==============================================================
:mod:`.formula`     members as HTML mathematics (:func:`formula_html`, :class:`Formulas`)
:mod:`.frame`       the document, its style sheet and script (``page.css``, ``page.js``),
                    the block grids, legends, tracing, :func:`save`
:mod:`.induction`   :func:`induction_page`
:mod:`.explain`     :func:`explain_page`
==================  ==============================================================
"""

from .explain import SYMBOLIC_LIMIT, explain_page
from .formula import Formulas, formula_html, symbol_html
from .frame import save
from .induction import induction_page

__all__ = [
    "SYMBOLIC_LIMIT",
    "Formulas",
    "formula_html",
    "symbol_html",
    "induction_page",
    "explain_page",
    "save",
]
