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

Formulas are HTML built here from the sympy expression tree
(:func:`formula_html`): symbols as the paper writes them (``cg1`` ->
c<sub>g1</sub>, via :func:`ridecomfort.io.formats.latex_name`), powers as
superscripts, quotients as stacked fractions.  Not MathML: sympy's
presentation MathML uses elements that browsers implementing MathML Core
ignore (``mfenced``), and plain HTML reads the same in every browser, prints,
copies as text and can be checked with :mod:`html.parser`.  Nothing read from
a user's file is parsed: the expressions come from the derivations.

Without the script every step is listed one after the other and every
member is in a visible list; with it the page shows one step at a time
(tabs: arrow keys, Home, End; a URL fragment ``#step=3`` selects step 3 on
load), moves through a grid with the arrow keys, and shows a member's
formula and source beside the grid.  Colours are paired with patterns and
glyphs (new: blue, hatched, ``●``; gains: orange, dotted, ``+``), so no
information is carried by red against green.
"""

from __future__ import annotations

import base64
import functools
import hashlib
import html
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "SYMBOLIC_LIMIT",
    "formula_html",
    "symbol_html",
    "induction_page",
    "explain_page",
    "save",
]

#: Largest vehicle (number of coordinates) whose explain page runs the symbolic
#: cross-check by default; the numeric one always runs.
SYMBOLIC_LIMIT = 40

_MATRICES = ("C", "M", "B", "Kh", "Bh")
_SQUARE = ("M", "B", "C")
_TITLES = {"M": "inertia matrix M", "B": "damping matrix B", "C": "stiffness matrix C",
           "Kh": "road-height input matrix Kh", "Bh": "road-rate input matrix Bh"}
_LETTER = {1: "n", 2: "p", 3: "m"}
_BLOCK_WHAT = {1: "added masses", 2: "body", 3: "wheels"}
_MINUS = "\u2212"
_TIMES = "\u00d7"
_NNBSP = "\u202f"   # narrow no-break space: between the factors of a product
#: What each entry state draws in a grid cell (a shape, not only a colour).
_GLYPH = {"member": "•", "new": "●", "gains": "+", "loses": "○", "agree": "✓",
          "differ": "✗", "zero": ""}
_ENTRY_WORDS = {"member": "member", "new": "new member", "gains": "gains terms",
                "loses": "becomes 0", "agree": "agrees", "differ": "differs", "zero": "0"}
_BLOCK_WORDS = {"new": "new", "grows": "+ members", "gains": "+ terms", "loses": "− members",
                "member": "", "zero": "zero", "empty": "empty", "agree": "agrees",
                "differ": "differs"}
_STATUS_GLYPH = {"PASS": "✓", "FAIL": "✗", "COND": "◐", "N/A": "–"}
_STATUS_MEANING = {
    "PASS": "holds at this step",
    "FAIL": "does not hold where it should: the walk's exit status is 1",
    "COND": "holds only under a condition that this step does not meet; the "
            "counter-example is shown",
    "N/A": "nothing to check at this step (a block is empty, or the base case)",
}
_GREEK = {"\\alpha": "α", "\\beta": "β", "\\gamma": "γ", "\\delta": "δ", "\\kappa": "κ",
          "\\mu": "μ", "\\phi": "φ", "\\varphi": "φ", "\\theta": "θ", "\\Sigma": "Σ",
          "\\sigma": "σ", "\\tau": "τ", "\\omega": "ω", "\\lambda": "λ", "\\rho": "ρ",
          "\\eta": "η", "\\xi": "ξ", "\\psi": "ψ", "\\epsilon": "ε", "\\zeta": "ζ"}


def _esc(text: Any) -> str:
    return html.escape(str(text), quote=True)


# -- formulas --------------------------------------------------------------------------------


def _explain_module():
    """The explain module: its symbol table and attribution, shown on the pages."""
    from . import explain

    return explain


@functools.lru_cache(maxsize=4096)
def symbol_html(symbol: Any) -> str:
    """A symbol of CONTRACT.md section 6 as the paper writes it, in HTML.

    The subscript is the one :func:`ridecomfort.io.formats.latex_name` gives
    (``eY1`` -> e<sub>Y1</sub>, ``cg2`` -> c<sub>g2</sub>, ``cc1_2`` ->
    cc<sub>1,2</sub>); a name it leaves alone is written as it is.

    Parameters
    ----------
    symbol : sympy.Symbol

    Returns
    -------
    str
        ``<var>c<sub>g2</sub></var>``.

    Examples
    --------
    >>> import sympy
    >>> symbol_html(sympy.Symbol("cg2"))
    '<var>c<sub>g2</sub></var>'
    """
    name = str(symbol)
    from ..io.formats import latex_name

    tex = latex_name(symbol)
    m = re.fullmatch(r"(\\?[A-Za-z]+)_\{([A-Za-z0-9,]*)\}", tex)
    if m is None or tex == name:
        return f"<var>{_esc(name)}</var>"
    base = m[1]
    if base.startswith("\\"):
        if base not in _GREEK:
            return f"<var>{_esc(name)}</var>"
        base = _GREEK[base]
    return f"<var>{_esc(base)}<sub>{_esc(m[2])}</sub></var>"


def _number_html(value: float | int) -> str:
    if isinstance(value, int):
        return f"{_MINUS}{-value}" if value < 0 else str(value)
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return ("" if value > 0 else _MINUS) + "∞"
    text = f"{value:.6g}"
    sign = ""
    if text.startswith("-"):
        sign, text = _MINUS, text[1:]
    if "e" in text:
        mantissa, _, exponent = text.partition("e")
        power = int(exponent)
        exp = f"{_MINUS}{-power}" if power < 0 else str(power)
        head = "" if mantissa == "1" else f"{mantissa}{_NNBSP}{_TIMES}{_NNBSP}"
        return f"{sign}{head}10<sup>{exp}</sup>"
    return sign + text


def formula_html(value: Any) -> str:
    """A matrix member (sympy expression or number) as HTML mathematics.

    Walks the expression tree: sums with true minus signs, products as
    juxtaposed factors (numbers first), powers as ``<sup>``, negative powers
    and non-integer rationals as stacked fractions (``<span class="frac">``),
    square roots with a bar, functions as ``name(args)``; floats to six
    significant digits with ``× 10<sup>k</sup>``.

    Parameters
    ----------
    value : sympy.Basic, int or float
        Never a string: nothing is parsed.

    Returns
    -------
    str
        An HTML fragment (no enclosing element).

    Raises
    ------
    TypeError
        `value` is a string or another type that is not a number or a sympy expression.

    Examples
    --------
    >>> import sympy
    >>> a1, c1 = sympy.symbols("a1 c1")
    >>> formula_html(2*a1*c1 - c1)
    '2\u202f<var>a<sub>1</sub></var>\u202f<var>c<sub>1</sub></var> \u2212 <var>c<sub>1</sub></var>'
    """
    import numpy as np
    import sympy

    if isinstance(value, bool) or isinstance(value, str | bytes):
        raise TypeError(f"formula_html: expected a sympy expression or a number, got "
                        f"{type(value).__name__}")
    if isinstance(value, int | np.integer):
        return _number_html(int(value))
    if isinstance(value, float | np.floating):
        return _number_html(float(value))
    if not isinstance(value, sympy.Basic):
        raise TypeError(f"formula_html: expected a sympy expression or a number, got "
                        f"{type(value).__name__}")
    return _expr(value)


@functools.lru_cache(maxsize=8192)
def _expr(e: Any) -> str:
    import sympy

    if e.is_Integer:
        return _number_html(int(e))
    if e.is_Rational:
        sign = _MINUS if e < 0 else ""
        return sign + _frac(str(abs(e.p)), str(e.q))
    if e.is_Float:
        return _number_html(float(e))
    if e.is_Symbol:
        return symbol_html(e)
    if e.is_Add:
        out = ""
        for k, term in enumerate(e.as_ordered_terms()):
            if term.could_extract_minus_sign():
                out += (f" {_MINUS} " if k else _MINUS) + _expr(-term)
            else:
                out += (" + " if k else "") + _expr(term)
        return out
    if e.is_Mul:
        if e.could_extract_minus_sign():
            return _MINUS + _expr(-e)
        coeff, rest = e.as_coeff_Mul()
        num: list[str] = []
        den: list[str] = []
        if coeff != 1:
            if coeff.is_Rational and coeff.q != 1:
                if coeff.p != 1:
                    num.append(str(coeff.p))
                den.append(str(coeff.q))
            else:
                num.append(_expr(coeff))
        for f in rest.as_ordered_factors():
            base, exp = f.as_base_exp()
            if f.is_Pow and exp.could_extract_minus_sign():
                den.append(_power(base, -exp))
            else:
                num.append(_factor(f))
        top = _NNBSP.join(num) or "1"
        return _frac(top, _NNBSP.join(den)) if den else top
    if e.is_Pow:
        base, exp = e.as_base_exp()
        if exp.could_extract_minus_sign():
            return _frac("1", _power(base, -exp))
        return _power(base, exp)
    if isinstance(e, sympy.Function) or e.is_Function:
        name = getattr(e.func, "__name__", str(e.func))
        return f"{_esc(name)}({', '.join(_expr(a) for a in e.args)})"
    if e.is_Number or e.is_NumberSymbol or e.is_Atom:
        return _esc(e)
    return _esc(e)


def _frac(top: str, bottom: str) -> str:
    return f'<span class="frac"><span>{top}</span><span>{bottom}</span></span>'


def _factor(f: Any) -> str:
    """A factor of a product, in parentheses when it is a sum."""
    if f.is_Add:
        return f"({_expr(f)})"
    return _expr(f)


def _power(base: Any, exp: Any) -> str:
    import sympy

    if exp == 1:
        return _factor(base) if not base.is_Mul else f"({_expr(base)})"
    if exp == sympy.Rational(1, 2):
        return f'√<span class="rad">{_expr(base)}</span>'
    simple = base.is_Symbol or (base.is_Integer and base >= 0) or base.is_Function
    b = _expr(base) if simple else f"({_expr(base)})"
    return f"{b}<sup>{_expr(exp)}</sup>"


def _math(value: Any) -> str:
    return f'<span class="math">{formula_html(value)}</span>'


# -- the page frame ----------------------------------------------------------------------------

_CSS = """\
:root{--cell:1.6rem;--ink:#1b1b1b;--muted:#555;--line:#9a9a9a;--soft:#f3f3f3;
--new:#2166ac;--new-bg:#c6dbef;--grow:#b35806;--grow-bg:#fde3c8;--lose:#542788;
--lose-bg:#dadaeb;--pass:#1a6e36;--fail:#b2182b;--cond:#8a5300;--na:#5f5f5f;
--focus:#ffb000}
*{box-sizing:border-box}
body{margin:0;font:15px/1.5 system-ui,"Segoe UI",Roboto,"DejaVu Sans","Liberation Sans",
sans-serif;color:var(--ink);background:#fff}
header,main,footer{max-width:82rem;margin:0 auto;padding:0 1.25rem}
header{padding-top:.8rem}
footer{color:var(--muted);font-size:.85rem;margin:2rem auto 4rem}
h1{font-size:1.55rem;margin:.3rem 0}
h2{font-size:1.3rem;margin:1.6rem 0 .5rem;border-bottom:1px solid var(--line)}
h3{font-size:1.1rem;margin:1.3rem 0 .4rem}
h4{font-size:1rem;margin:1rem 0 .3rem}
a{color:#0b4f8a}
code,.mono{font-family:ui-monospace,"DejaVu Sans Mono","Liberation Mono",monospace;
font-size:.9em}
.muted{color:var(--muted)}
:focus-visible{outline:3px solid var(--focus);outline-offset:1px;box-shadow:0 0 0 5px var(--ink)}
.skip{position:absolute;left:-9999px;top:0}
.skip:focus{left:1rem;top:.5rem;background:#fff;padding:.4rem .8rem;z-index:30}
.lead{font-size:1.05rem;max-width:60rem}
.toc{display:flex;flex-wrap:wrap;gap:.3rem 1.2rem;padding:0;list-style:none}
nav.steps ol{display:flex;flex-wrap:wrap;gap:.4rem;list-style:none;margin:.5rem 0;padding:0}
nav.steps a.tab{display:block;padding:.3rem .65rem;border:2px solid var(--line);
border-radius:.4rem;text-decoration:none;color:var(--ink);background:var(--soft);
font-size:.88rem;max-width:22rem}
nav.steps a.tab .n{font-weight:700;margin-right:.35rem}
nav.steps a.tab[aria-selected=true]{background:var(--ink);color:#fff;border-color:var(--ink)}
.tools{display:flex;gap:1rem;align-items:center;flex-wrap:wrap}
button{font:inherit;padding:.25rem .7rem;border:2px solid var(--ink);border-radius:.35rem;
background:#fff;color:var(--ink);cursor:pointer}
button[aria-pressed=true]{background:var(--ink);color:#fff}
.stepnav{display:flex;gap:1.5rem;margin:.4rem 0 .8rem}
.facts{margin:.2rem 0}
.math{font-family:"DejaVu Serif","Latin Modern Math","STIX Two Math","Cambria Math",
"Times New Roman",serif}
.math var{font-style:italic}
.math sub,.math sup{font-size:.72em;font-style:normal;line-height:0}
.frac{display:inline-flex;flex-direction:column;vertical-align:middle;text-align:center;
font-size:.92em;line-height:1.15}
.frac>span:first-child{border-bottom:1px solid currentColor;padding:0 .15em}
.rad{border-top:1px solid currentColor;padding-left:.1em}
.grids{display:flex;flex-wrap:wrap;gap:1.5rem 2.5rem;align-items:flex-start}
figure.matrix{margin:.3rem 0}
figure.matrix figcaption{font-weight:600;margin-bottom:.3rem}
.grid{display:grid;grid-template-columns:auto auto repeat(var(--cols),var(--cell));
grid-template-rows:auto auto repeat(var(--rows),var(--cell));width:max-content;position:relative}
.grid .corner{grid-row:1/3;grid-column:1/3}
.grid .bh{grid-row:1}
.grid .bv{grid-column:1}
.grid .bh{font-size:.72rem;color:var(--muted);text-align:center;white-space:nowrap;
overflow:hidden;border-bottom:2px solid var(--ink);padding:0 .1rem}
.grid .bv{font-size:.72rem;color:var(--muted);writing-mode:vertical-rl;
transform:rotate(180deg);text-align:center;white-space:nowrap;overflow:hidden;
border-left:2px solid var(--ink);padding:.1rem 0}
.grid .cn{font:.66rem/1 ui-monospace,"DejaVu Sans Mono",monospace;writing-mode:vertical-rl;
transform:rotate(180deg);justify-self:center;align-self:end;padding:.2rem 0;white-space:nowrap}
.grid .rn{font:.66rem/1 ui-monospace,"DejaVu Sans Mono",monospace;justify-self:end;
align-self:center;padding:0 .3rem;white-space:nowrap}
.grid .blk{position:absolute;inset:0;border:2px solid var(--ink);pointer-events:none;z-index:0}
.grid .c{z-index:1;display:flex;align-items:center;justify-content:center;font-size:.85rem;
line-height:1;color:var(--ink);text-decoration:none;border:1px solid rgba(0,0,0,.13)}
.grid a.c:hover{outline:2px solid var(--ink);outline-offset:-2px}
.grid .c:focus-visible{z-index:2}
.b-member{background:#ececec}
.b-zero{background:#fff}
.b-new{background:repeating-linear-gradient(135deg,var(--new-bg) 0 5px,#fff 5px 8px)}
.b-grows,.b-gains{background:radial-gradient(circle,#d9822b 1.2px,transparent 1.7px) 0 0/9px 9px,
var(--grow-bg)}
.b-loses{background:repeating-linear-gradient(45deg,var(--lose-bg) 0 4px,#fff 4px 7px)}
.b-agree{background:#ececec}
.b-differ{background:repeating-linear-gradient(45deg,#f4c7c3 0 4px,#fff 4px 7px)}
.e-new{background:var(--new);color:#fff!important}
.e-gains{background:var(--grow);color:#fff!important;font-weight:700}
.e-loses{background:#fff;border:2px dashed var(--lose)!important;color:var(--lose)!important}
.e-agree{color:var(--pass)!important}
.e-differ{background:var(--fail);color:#fff!important;font-weight:700}
.legend{display:flex;flex-wrap:wrap;gap:.3rem 1rem;align-items:center;font-size:.85rem}
.legend .sep{width:1rem}
.swatch{display:inline-block;width:2.2em;height:1.2em;vertical-align:middle;
border:2px solid var(--ink);margin-right:.3em}
.glyph{display:inline-flex;width:1.4em;height:1.4em;align-items:center;justify-content:center;
border:1px solid rgba(0,0,0,.2);vertical-align:middle;margin-right:.3em}
table{border-collapse:collapse}
table.sizes{font-size:.78rem;margin-top:.45rem}
table.sizes td,table.sizes th{border:1px solid var(--line);padding:.1rem .4rem;text-align:left}
table.sizes td.k-new{border-left:6px solid var(--new)}
table.sizes td.k-grows,table.sizes td.k-gains{border-left:6px solid var(--grow)}
table.sizes td.k-loses{border-left:6px dashed var(--lose)}
table.sizes td.k-differ{border-left:6px solid var(--fail)}
table.sizes td.k-empty{color:var(--muted);background:var(--soft)}
table.data{margin:.4rem 0;font-size:.9rem}
table.data th,table.data td{border:1px solid var(--line);padding:.2rem .5rem;text-align:left;
vertical-align:top}
table.data th{background:var(--soft)}
table.data th .muted{font-weight:400}
table.mat td{border:1px solid #ccc;padding:.2rem .5rem;text-align:center;white-space:nowrap}
table.mat th{font:.75rem ui-monospace,"DejaVu Sans Mono",monospace;padding:.1rem .4rem;
color:var(--muted)}
.scroll{overflow-x:auto;max-width:100%}
.tag{display:inline-block;font-size:.75rem;padding:0 .35em;border-radius:.25em;
border:1px solid var(--line);margin-left:.3em;white-space:nowrap}
.t-new{background:var(--new);color:#fff;border-color:var(--new)}
.t-gains,.t-grows{background:var(--grow);color:#fff;border-color:var(--grow)}
.t-loses{border:1px dashed var(--lose);color:var(--lose)}
.t-differ{background:var(--fail);color:#fff;border-color:var(--fail)}
.st{display:inline-block;min-width:4.6em;padding:0 .35em;border-radius:.3em;font-weight:700;
font-size:.85em;border:2px solid;white-space:nowrap;text-align:center}
.st-pass{color:var(--pass);border-color:var(--pass);background:#e7f4ea}
.st-fail{color:#fff;background:var(--fail);border-color:var(--fail)}
.st-cond{color:var(--cond);border-color:var(--cond);background:#fff3d6;border-style:dashed}
.st-na{color:var(--na);border-color:#bbb;background:var(--soft);font-weight:400}
.st-other{color:var(--ink);border-color:var(--ink)}
ul.changes,ul.members{padding-left:1.2rem;margin:.3rem 0}
ul.changes li,ul.members li{margin:.15rem 0}
ul.src{margin:.1rem 0 .3rem;padding-left:1.2rem;font-size:.92em}
.where{font-family:ui-monospace,"DejaVu Sans Mono",monospace;font-size:.88em}
details{margin:.4rem 0}
summary{cursor:pointer;font-weight:600}
#inspector{position:fixed;right:1rem;bottom:1rem;width:min(34rem,calc(100vw - 2rem));
max-height:45vh;overflow:auto;background:#fff;border:2px solid var(--ink);border-radius:.5rem;
box-shadow:0 .3rem 1.2rem rgba(0,0,0,.28);padding:.5rem .9rem .6rem;z-index:20}
#inspector .close{float:right;margin-left:.5rem}
#inspector .inspector-head{font-weight:700;margin:.2rem 0}
#inspector ul{padding-left:1.1rem}
@media print{.js section.step[hidden]{display:block!important}#inspector,nav.steps .tools,
.stepnav,.skip{display:none!important}}
"""

_JS = """\
(function () {
  "use strict";
  var d = document, root = d.documentElement;
  root.classList.add("js");
  var steps = Array.prototype.slice.call(d.querySelectorAll("section.step"));
  var tabs = Array.prototype.slice.call(d.querySelectorAll("a.tab"));
  var allButton = d.getElementById("all-steps");
  var insp = d.getElementById("inspector");
  var inspBody = insp ? insp.querySelector(".inspector-body") : null;
  var current = 0, pinned = null;

  function stepOf(hash) {
    var m = /^#step[=-]([0-9]+)$/.exec(hash || "");
    if (m) { return +m[1]; }
    if (!hash || hash.length < 2) { return 0; }
    var t = d.getElementById(decodeURIComponent(hash.slice(1)));
    var s = t && t.closest ? t.closest("section.step") : null;
    return s ? steps.indexOf(s) + 1 : 0;
  }
  function select(k, focus) {
    if (!steps.length) { return; }
    k = Math.max(1, Math.min(steps.length, k || 1));
    current = k;
    var all = root.classList.contains("all");
    steps.forEach(function (s, i) { s.hidden = !all && i + 1 !== k; });
    tabs.forEach(function (t, i) {
      var on = i + 1 === k;
      t.setAttribute("aria-selected", on ? "true" : "false");
      t.tabIndex = on ? 0 : -1;
    });
    d.body.setAttribute("data-step", String(k));
    var status = d.getElementById("step-status");
    if (status) { status.textContent = "Showing step " + k + " of " + steps.length + "."; }
    if (focus && tabs[k - 1]) { tabs[k - 1].focus(); }
    try { history.replaceState(null, "", "#step=" + k); } catch (e) { return; }
  }
  var list = d.querySelector("nav.steps ol");
  if (list && steps.length) {
    list.setAttribute("role", "tablist");
    list.setAttribute("aria-label", "Steps of the walk");
    tabs.forEach(function (t, i) {
      t.setAttribute("role", "tab");
      t.setAttribute("aria-controls", steps[i].id);
      t.parentNode.setAttribute("role", "presentation");
      steps[i].setAttribute("role", "tabpanel");
      steps[i].setAttribute("aria-labelledby", t.id);
      t.addEventListener("click", function (e) { e.preventDefault(); select(i + 1, true); });
      t.addEventListener("keydown", function (e) {
        var keys = {ArrowRight: current + 1, ArrowLeft: current - 1, Home: 1,
                    End: steps.length};
        if (keys[e.key] !== undefined) { e.preventDefault(); select(keys[e.key], true); }
      });
    });
  }
  Array.prototype.forEach.call(d.querySelectorAll("a.goto"), function (a) {
    a.addEventListener("click", function (e) {
      e.preventDefault();
      select(+a.getAttribute("data-step"), true);
    });
  });
  if (allButton && steps.length) {
    allButton.hidden = false;
    allButton.addEventListener("click", function () {
      var on = !root.classList.contains("all");
      root.classList.toggle("all", on);
      allButton.setAttribute("aria-pressed", on ? "true" : "false");
      select(current);
    });
  }

  function hide() { pinned = null; if (insp) { insp.hidden = true; } }
  function show(cell, pin) {
    if (!insp || (pinned && !pin && cell !== pinned)) { return; }
    if (pin) { pinned = cell; }
    inspBody.textContent = "";
    var head = d.createElement("p");
    head.className = "inspector-head";
    head.textContent = cell.getAttribute("aria-label");
    inspBody.appendChild(head);
    var href = cell.getAttribute("href");
    var target = href ? d.getElementById(href.slice(1)) : null;
    if (target) {
      var copy = d.createElement("div");
      copy.className = "inspector-copy";
      copy.innerHTML = target.innerHTML;
      Array.prototype.forEach.call(copy.querySelectorAll("[id]"), function (x) {
        x.removeAttribute("id");
      });
      inspBody.appendChild(copy);
    }
    insp.hidden = false;
  }
  if (insp) {
    insp.querySelector(".close").addEventListener("click", hide);
    d.addEventListener("keydown", function (e) { if (e.key === "Escape") { hide(); } });
  }
  function names(g, cls) {
    return Array.prototype.map.call(g.querySelectorAll(cls), function (e) {
      return e.textContent;
    });
  }
  Array.prototype.forEach.call(d.querySelectorAll(".grid"), function (g) {
    var cells = Array.prototype.slice.call(g.querySelectorAll(".c"));
    var cols = +g.getAttribute("data-cols"), rows = names(g, ".rn"), heads = names(g, ".cn");
    var first = g.querySelector("a.c") || cells[0];
    cells.forEach(function (c, k) {
      c.tabIndex = c === first ? 0 : -1;
      if (!c.hasAttribute("aria-label")) {
        c.setAttribute("aria-label", g.getAttribute("data-matrix") + "[" +
          rows[Math.floor(k / cols)] + ", " + heads[k % cols] + "] = 0");
      }
      c.addEventListener("mouseenter", function () { show(c, false); });
      c.addEventListener("focus", function () { pinned = null; show(c, false); });
      c.addEventListener("click", function (e) { e.preventDefault(); show(c, true); });
    });
    g.addEventListener("keydown", function (e) {
      var k = cells.indexOf(e.target);
      if (k < 0) { return; }
      var r = Math.floor(k / cols), c = k % cols;
      var moves = {ArrowRight: c + 1 < cols ? k + 1 : -1, ArrowLeft: c > 0 ? k - 1 : -1,
                   ArrowDown: k + cols, ArrowUp: k - cols, Home: r * cols,
                   End: r * cols + cols - 1};
      if (moves[e.key] === undefined) { return; }
      e.preventDefault();
      var t = cells[moves[e.key]];
      if (t) { e.target.tabIndex = -1; t.tabIndex = 0; t.focus(); }
    });
  });
  function reveal(hash) {
    var k = stepOf(hash);
    if (k && k !== current) { select(k); }
    var t = /^#step[=-]/.test(hash) || hash.length < 2 ? null :
      d.getElementById(decodeURIComponent(hash.slice(1)));
    if (t) {
      for (var p = t.parentNode; p && p !== d.body; p = p.parentNode) {
        if (p.tagName === "DETAILS") { p.open = true; }
      }
      t.scrollIntoView();
    }
  }
  window.addEventListener("hashchange", function () { reveal(location.hash); });
  var start = location.hash;
  select(stepOf(start) || 1);
  if (start) { reveal(start); }
}());
"""


def _page(title: str, body: str, *, generator: str) -> str:
    """The whole document: head with the CSP, styles, body, the script."""
    script = "\n" + _JS
    digest = base64.b64encode(hashlib.sha256(script.encode("utf-8")).digest()).decode("ascii")
    csp = (f"default-src 'none'; style-src 'unsafe-inline'; script-src 'sha256-{digest}'; "
           "img-src data:; base-uri 'none'; form-action 'none'")
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{csp}">\n'
        f'<meta name="generator" content="{_esc(generator)}">\n'
        f"<title>{_esc(title)}</title>\n<style>\n{_CSS}</style>\n</head>\n<body>\n"
        f"{body}\n"
        '<aside id="inspector" hidden aria-live="polite" aria-label="Member details">'
        '<button type="button" class="close" aria-label="Close the details">×</button>'
        '<div class="inspector-body"></div></aside>\n'
        f"<script>{script}</script>\n</body>\n</html>\n"
    )


def _generator() -> str:
    from .._version import __version__

    return f"ridecomfort {__version__}"


def _status(status: str) -> str:
    key = {"PASS": "pass", "FAIL": "fail", "COND": "cond", "N/A": "na"}.get(status, "other")
    glyph = _STATUS_GLYPH.get(status, "•")
    return f'<span class="st st-{key}">{glyph} {_esc(status)}</span>'


def _tag(kind: str, text: str | None = None) -> str:
    cls = re.sub(r"[^a-z0-9]+", "-", kind.lower())
    return f'<span class="tag t-{cls}">{_esc(text if text is not None else kind)}</span>'


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "-", text).strip("-") or "x"


# -- the block grid ----------------------------------------------------------------------------


@dataclass(frozen=True)
class _Cell:
    """One non-zero (or changed) entry of a grid: its state, its words, its target."""

    state: str
    label: str          # short, for the inspector and screen readers
    title: str          # long plain text, the browser's tooltip without the script
    href: str = ""


def _blocks(sizes: Sequence[int]) -> list[tuple[int, int, int]]:
    """(block index 1.., first index, size) of consecutive blocks."""
    out, start = [], 0
    for k, size in enumerate(sizes, start=1):
        out.append((k, start, size))
        start += size
    return out


def _block_name(matrix: str, i: int, j: int | None) -> str:
    """The paper's submatrix name: ``c23``; the road matrices by row block only: ``kh3``."""
    return f"{matrix.lower()}{i}" + ("" if j is None else str(j))


def _grid(*, matrix: str, ident: str, rows: Sequence[str], cols: Sequence[str],
          row_sizes: Sequence[int], col_sizes: Sequence[int] | None,
          cells: Mapping[tuple[int, int], _Cell], block_state: Mapping[str, str],
          caption: str, col_label: str = "inputs") -> str:
    """The entries of one matrix drawn to scale, blocks outlined and highlighted.

    `col_sizes` None: a road matrix, its columns one block of inputs.
    """
    nr, nc = len(rows), len(cols)
    rblocks = _blocks(row_sizes)
    cblocks = _blocks(col_sizes) if col_sizes is not None else [(0, 0, nc)]
    # Explicitly placed: the corner, the block labels (row 1, column 1); the block outlines
    # are absolutely positioned on their grid lines, so they take no cells.  Everything
    # else (column names, then each row's name and entries) flows into place in order.
    out = [f'<figure class="matrix" id="{ident}">',
           f"<figcaption>{caption}</figcaption>",
           f'<div class="grid" role="group" aria-label="{_esc(matrix)}: {nr} by {nc} entries" '
           f'data-matrix="{_esc(matrix)}" data-cols="{nc}" style="--rows:{nr};--cols:{nc}">',
           '<div class="corner"></div>']
    for bj, start, size in cblocks:
        if size:
            label = (f"{_LETTER[bj]} = {size}" if size > 1 else f"{_LETTER[bj]}={size}") if bj \
                else f"{col_label} ({size})"
            out.append(f'<div class="bh" style="grid-column:{start + 3}/{start + size + 3}">'
                       f"{_esc(label)}</div>")
    for bi, start, size in rblocks:
        if size:
            label = f"{_LETTER[bi]} = {size}" if size > 1 else f"{_LETTER[bi]}={size}"
            out.append(f'<div class="bv" style="grid-row:{start + 3}/{start + size + 3}">'
                       f"{_esc(label)}</div>")
    for bi, r0, rs in rblocks:
        for bj, c0, cs in cblocks:
            if not (rs and cs):
                continue
            bname = _block_name(matrix, bi, bj or None)
            state = block_state.get(bname, "zero")
            out.append(f'<div class="blk b-{state}" data-block="{bname}" style="grid-area:'
                       f'{r0 + 3}/{c0 + 3}/{r0 + rs + 3}/{c0 + cs + 3}"></div>')
    out += [f'<div class="cn">{_esc(name)}</div>' for name in cols]
    for i in range(nr):
        out.append(f'<div class="rn">{_esc(rows[i])}</div>')
        for j in range(nc):
            cell = cells.get((i, j))
            if cell is None:
                out.append('<span class="c"></span>')
                continue
            attrs = (f'class="c e-{cell.state}" aria-label="{_esc(cell.label)}" '
                     f'title="{_esc(cell.title)}"')
            glyph = _GLYPH.get(cell.state, "◆")
            if cell.href:
                out.append(f'<a {attrs} href="{cell.href}">{glyph}</a>')
            else:
                out.append(f"<span {attrs}>{glyph}</span>")
    out.append("</div>")
    out.append(_size_table(matrix, row_sizes, col_sizes, block_state, nc))
    out.append("</figure>")
    return "\n".join(out)


def _size_table(matrix: str, row_sizes: Sequence[int], col_sizes: Sequence[int] | None,
                block_state: Mapping[str, str], n_cols: int) -> str:
    """The paper's size table of the blocks of one matrix, with each block's state."""
    cols = list(enumerate(col_sizes, start=1)) if col_sizes is not None else [(0, n_cols)]
    head = "".join(f'<th scope="col">{_LETTER[j]} = {s}</th>' if j else
                   f'<th scope="col">inputs ({s})</th>' for j, s in cols)
    out = [f'<table class="sizes"><caption class="muted">blocks of {_esc(matrix)}</caption>',
           f"<tr><td></td>{head}</tr>"]
    for i, rs in enumerate(row_sizes, start=1):
        cells = []
        for j, cs in cols:
            name = _block_name(matrix, i, j or None)
            state = block_state.get(name, "zero") if rs and cs else "empty"
            words = _BLOCK_WORDS.get(state, state)
            tag = _tag(state, words) if state in ("new", "grows", "gains", "loses", "differ") \
                else (
                f' <span class="muted">{_esc(words)}</span>' if words else "")
            cells.append(f'<td class="k-{state}">[{_esc(name)}] {rs} {_TIMES} {cs}{tag}</td>')
        out.append(f'<tr><th scope="row">{_LETTER[i]} = {rs}</th>{"".join(cells)}</tr>')
    out.append("</table>")
    return "\n".join(out)


def _legend_grid() -> str:
    swatch = "".join(
        f'<li><span class="swatch b-{s}"></span>{_esc(w)}</li>' for s, w in (
            ("new", "new block: it had no members before this step (blue, hatched)"),
            ("grows", "block that gains members, or whose members gain terms (orange, dotted)"),
            ("loses", "block that loses members (violet, striped)"),
            ("member", "block with members, unchanged (grey)"),
            ("zero", "block whose members are all 0 (white)")))
    glyphs = "".join(
        f'<li><span class="glyph e-{s}">{_GLYPH[s]}</span>{_esc(w)}</li>' for s, w in (
            ("new", "new member (a new row or column)"),
            ("gains", "old member that gains terms"),
            ("loses", "member that becomes 0"),
            ("member", "member, unchanged")))
    return (f'<div class="grids"><div><h3>Blocks</h3><ul class="members">{swatch}</ul></div>'
            f'<div><h3>Members</h3><ul class="members">{glyphs}</ul></div></div>')


def _legend_compact() -> str:
    blocks = "".join(f'<span class="key"><span class="swatch b-{s}"></span>{_esc(w)}</span>'
                     for s, w in (("new", "new block"), ("grows", "gains members or terms"),
                                  ("member", "unchanged")))
    glyphs = "".join(f'<span class="key"><span class="glyph e-{s}">{_GLYPH[s]}</span>'
                     f"{_esc(w)}</span>" for s, w in (("new", "new member"),
                                                      ("gains", "gains terms"),
                                                      ("loses", "becomes 0"),
                                                      ("member", "unchanged")))
    return (f'<p class="legend" aria-label="Legend">{blocks}<span class="sep"></span>{glyphs}'
            '<a href="#how">legend</a></p>')


def _legend_status() -> str:
    items = "".join(f"<li>{_status(s)} {_esc(m)}</li>" for s, m in _STATUS_MEANING.items())
    return f'<ul class="members">{items}</ul>'


# -- tracing members to elements ---------------------------------------------------------------


def _shares(terms: Iterable[Any]) -> list[tuple[str, Any, list[str]]]:
    """Terms grouped by the element they come from: (source, sum of its terms, geometry)."""
    import sympy

    groups: dict[str, list[Any]] = {}
    geometry: dict[str, list[Any]] = {}
    for t in terms:
        groups.setdefault(t.source, []).append(t.value)
        seen = geometry.setdefault(t.source, [])
        for g in t.geometry:
            if g not in seen:
                seen.append(g)
    return [(source, sympy.Add(*values), geometry[source]) for source, values in groups.items()]


def _trace_html(terms: Iterable[Any]) -> str:
    items = []
    for source, share, geo in _shares(terms):
        where = "; ".join(f"{_math(g.symbol)}: {_esc(g.role)} of {_esc(g.element)}"
                          for g in geo)
        where = f' <span class="muted">(with {where})</span>' if where else ""
        items.append(f"<li>{_math(share)} from {_esc(source)}{where}</li>")
    return f'<ul class="src">{"".join(items)}</ul>' if items else ""


def _sources_text(terms: Iterable[Any]) -> str:
    return "from " + "; ".join(dict.fromkeys(t.source for t in terms))


def _terms(value: Any, table: Mapping, attribute: Callable) -> tuple:
    import sympy

    expanded = sympy.expand(value)
    if expanded == 0:
        return ()
    return tuple(attribute(t, table) for t in sympy.Add.make_args(expanded))


# -- the induction page ------------------------------------------------------------------------


def induction_page(report: Any, *, title: str | None = None) -> str:
    """The induction walk as one self-contained HTML page.

    Parameters
    ----------
    report : InductionReport
        From :func:`ridecomfort.teaching.induction.walk`; read through its ``steps``
        (each with ``vehicle``, ``derived``, ``changes``, ``claims``, ...),
        ``settings``, ``counts()`` and ``summary()``.
    title : str, optional
        The page's title; default from the walk's settings.

    Returns
    -------
    str
        The HTML document.  Per step: C, M, B (and Kh, Bh) as grids of the
        derived matrices (those the claims are checked on, paper section 2),
        each member traced to its element by the symbols of CONTRACT.md section 6;
        the increment over the previous step; the claims.

    Examples
    --------
    >>> from ridecomfort.teaching.induction import walk
    >>> page = induction_page(walk(axles=(2, 2), added=(0, 1), unsprung="no"))
    >>> page.startswith("<!DOCTYPE html>") and 'id="step-2"' in page
    True
    """
    mod = _explain_module()
    st = dict(getattr(report, "settings", {}) or {})
    kind = str(st.get("kind", "")).replace("_", "-")
    heading = title or "The induction argument, step by step"
    what = ", ".join(x for x in (
        f"{st['wheels']} wheels" if st.get("wheels") else "",
        f"{st['added_range']} added masses" + (f" ({kind})" if kind else "")
        if st.get("added_range") else "",
        f"{st['model']} model" if st.get("model") else "") if x)
    steps = tuple(report.steps)
    body = ['<a class="skip" href="#steps">Skip to the steps</a>', "<header>",
            f"<h1>{_esc(heading)}</h1>",
            f'<p class="lead">The paper\'s sequence of vehicles{": " + _esc(what) if what else ""}'
            ". At each step M, B, C, Kh, Bh are derived from the energies by Lagrange's "
            "equation and assembled by the block pattern; the grids show the derived matrices "
            "and what the step adds, and the paper's claims are checked on them.</p>",
            f"<p><strong>{_esc(report.summary())}</strong></p>",
            '<ul class="toc"><li><a href="#steps">Steps</a></li><li><a href="#overview">'
            'Claims at every step</a></li><li><a href="#how">How to read this page</a></li>'
            "</ul>", "</header>", '<main id="main">',
            '<nav class="steps" id="steps" aria-labelledby="steps-h">',
            '<h2 id="steps-h">Steps</h2><ol>']
    for s in steps:
        body.append(f'<li><a class="tab" id="tab-{s.index}" href="#step-{s.index}">'
                    f'<span class="n">{s.index}</span>{_esc(s.label)}</a></li>')
    body += ["</ol>", '<div class="tools"><button type="button" id="all-steps" hidden '
             'aria-pressed="false">Show all steps</button>'
             '<span id="step-status" class="muted" aria-live="polite"></span></div>', "</nav>"]
    previous = None
    for s in steps:
        body.append(_step_html(s, previous, len(steps), mod))
        previous = s
    body.append(_overview_html(steps))
    body += ['<section id="how"><h2>How to read this page</h2>',
             "<p>Each matrix is drawn entry by entry, to scale: its rows and columns are split "
             "into the paper's blocks, n added-mass, p body and m wheel coordinates (eq. 4), so "
             "the block [c<sub>ij</sub>] is a rectangle of its true size. Point at, focus or "
             "click an entry to see its formula and the element it comes from; every entry is "
             "also listed under <em>Members</em> in each step.</p>",
             _legend_grid(), "<h3>Verdicts of the claims</h3>", _legend_status(),
             "<p>Keyboard: <kbd>Tab</kbd> reaches the step tabs, <kbd>←</kbd> <kbd>→</kbd> "
             "<kbd>Home</kbd> <kbd>End</kbd> choose a step; in a grid the arrow keys move from "
             "entry to entry and <kbd>Esc</kbd> closes the details. Without the script all "
             "steps are shown one after the other.</p></section>"]
    body += ["</main>", f"<footer>Generated by {_esc(_generator())}: "
             "<code>ridecomfort induction --format html</code>. Self-contained: no network "
             "access is needed to view it.</footer>"]
    return _page(heading, "\n".join(body), generator=_generator())


def _sizes(system: Any) -> tuple[int, int, int]:
    return (system.n, system.p, system.m)


def _changes_by_entry(step: Any) -> dict[tuple[str, str, str], Any]:
    """(matrix, row, col) -> Change; a change listed for (r, c) of a symmetric matrix is also
    the change of (c, r) (the walk lists the blocks on and above the diagonal; the claims
    c21_c12T and c32_c23T check the symmetry)."""
    out: dict[tuple[str, str, str], Any] = {}
    for ch in step.changes:
        out[ch.matrix, ch.row, ch.col] = ch
    for ch in step.changes:
        if ch.matrix in _SQUARE:
            out.setdefault((ch.matrix, ch.col, ch.row), ch)
    return out


def _block_states(step: Any, previous: Any, matrix: str, by_entry: Mapping) -> dict[str, str]:
    """Each block of `matrix` at `step`: new, grows, loses, member or zero."""
    import sympy

    sysn = step.derived
    square = matrix in _SQUARE
    mat = sysn.matrix(matrix)
    rows = sysn.dof
    cols = sysn.dof if square else sysn.inputs
    kinds: dict[str, set[str]] = {}
    has: dict[str, bool] = {}
    for i in range(mat.shape[0]):
        for j in range(mat.shape[1]):
            name = sysn.block_name(matrix, i, j)
            has.setdefault(name, False)
            if mat[i, j] != 0:
                has[name] = True
            ch = by_entry.get((matrix, rows[i], cols[j]))
            if ch is not None:
                kinds.setdefault(name, set()).add(ch.kind)
    before: dict[str, bool] = {}
    if previous is not None:
        old = previous.derived
        omat = old.matrix(matrix)
        for i in range(omat.shape[0]):
            for j in range(omat.shape[1]):
                name = old.block_name(matrix, i, j)
                before[name] = before.get(name, False) or sympy.expand(omat[i, j]) != 0
    out = {}
    for name, nonzero in has.items():
        k = kinds.get(name, set())
        if previous is not None and nonzero and not before.get(name, False):
            out[name] = "new"
        elif k - {"gains", "loses"}:
            out[name] = "grows"       # new members (new rows or columns)
        elif "gains" in k:
            out[name] = "gains"       # old members gain terms
        elif "loses" in k:
            out[name] = "loses"
        else:
            out[name] = "member" if nonzero else "zero"
    return out


def _step_html(s: Any, previous: Any, total: int, mod: Any) -> str:
    v = s.vehicle
    sysn = s.derived
    n, p, m = _sizes(sysn)
    pre = f"s{s.index}"
    table = mod.symbol_table(v)
    by_entry = _changes_by_entry(s)
    out = [f'<section class="step" id="step-{s.index}">',
           f"<h2>Step {s.index} of {total}: {_esc(s.label)}</h2>",
           f'<p class="facts">n = {n}, p = {p}, m = {m}: C is {sysn.n_dof} {_TIMES} '
           f"{sysn.n_dof}" + (f"; the paper's {_esc(s.paper)}" if s.paper else "") + ".</p>"]
    if s.added:
        facts = [f"Adds <strong>{_esc(s.added)}</strong>."]
        if s.new_dof:
            facts.append("New coordinates: " + ", ".join(f"<code>{_esc(d)}</code>"
                                                         for d in s.new_dof) + ".")
        if s.new_inputs:
            facts.append("New road inputs: " + ", ".join(f"<code>{_esc(d)}</code>"
                                                         for d in s.new_inputs) + ".")
        if s.renamed:
            facts.append("Listed in the paper's order, so these rows move: " + ", ".join(
                f"<code>{_esc(a)}</code> → <code>{_esc(b)}</code>" for a, b in s.renamed) + ".")
        out.append(f"<p>{' '.join(facts)}</p>")
    else:
        out.append("<p>The base case: every member below is derived from the energies.</p>")
    nav = []
    if s.index > 1:
        nav.append(f'<a class="goto" href="#step-{s.index - 1}" data-step="{s.index - 1}">'
                   f"← step {s.index - 1}</a>")
    if s.index < total:
        nav.append(f'<a class="goto" href="#step-{s.index + 1}" data-step="{s.index + 1}">'
                   f"step {s.index + 1} →</a>")
    out.append(f'<div class="stepnav">{"".join(nav)}</div>')
    grids: dict[str, str] = {}
    members: dict[str, list[str]] = {}
    for mat in _MATRICES:
        grids[mat], members[mat] = _step_matrix(s, previous, mat, table, mod, by_entry, pre)
    out.append(_legend_compact())
    out.append('<div class="grids">' + "".join(grids[k] for k in _SQUARE[::-1]) + "</div>")
    out.append('<details class="road"><summary>Road inputs: Kh and Bh</summary>'
               '<div class="grids">' + grids["Kh"] + grids["Bh"] + "</div></details>")
    out.append(_changes_html(s, table, mod, pre))
    out.append(_claims_html(s, pre))
    out.append(f"<h3>Members at step {s.index}</h3>")
    for mat in _MATRICES:
        items = members[mat]
        out.append(f'<details class="members"><summary>{_esc(_TITLES[mat])}: {len(items)} '
                   f'non-zero members</summary><ul class="members">{"".join(items)}</ul>'
                   "</details>")
    out.append("</section>")
    return "\n".join(out)


def _step_matrix(s: Any, previous: Any, mat: str, table: Mapping, mod: Any,
                 by_entry: Mapping, pre: str) -> tuple[str, list[str]]:
    """The grid of one matrix at one step and the list items of its members."""
    sysn = s.derived
    square = mat in _SQUARE
    value = sysn.matrix(mat)
    rows = sysn.dof
    cols = sysn.dof if square else sysn.inputs
    states = _block_states(s, previous, mat, by_entry)
    cells: dict[tuple[int, int], _Cell] = {}
    items: list[str] = []
    for i in range(value.shape[0]):
        for j in range(value.shape[1]):
            x = value[i, j]
            ch = by_entry.get((mat, rows[i], cols[j]))
            if x == 0 and (ch is None or ch.kind != "loses"):
                continue
            block = sysn.block_name(mat, i, j)
            where = f"{mat}[{rows[i]}, {cols[j]}]"
            state = ch.kind if ch is not None else "member"
            ident = f"{pre}-{mat}-{i}-{j}"
            if x == 0:     # linked to the change, listed at its own (row, col)
                ident = _lost_id(pre, mat, rows.index(ch.row), cols.index(ch.col))
                cells[i, j] = _Cell("loses", f"{where}, block [{block}]: becomes 0",
                                    f"{where} = 0 (was {ch.old})", f"#{ident}")
                continue
            terms = _terms(x, table, mod.attribute)
            words = _ENTRY_WORDS.get(state, state)
            change = ""
            if ch is not None and state == "gains":
                change = f" gains {_math(ch.delta)}"
            title = f"{where} = {x} ({words}); " + _sources_text(terms)
            cells[i, j] = _Cell(state, f"{where}, block [{block}]: {words}", title, f"#{ident}")
            tag = _tag(state, words) if state != "member" else ""
            items.append(f'<li id="{ident}"><span class="where">{_esc(where)}</span> '
                         f'<span class="muted">[{_esc(block)}]</span> = {_math(x)}{tag}{change}'
                         f"{_trace_html(terms)}</li>")
    caption = (f"{_esc(_TITLES[mat])}, {len(rows)} {_TIMES} {len(cols)}")
    grid = _grid(matrix=mat, ident=f"{pre}-{mat}", rows=rows, cols=cols,
                 row_sizes=_sizes(sysn), col_sizes=_sizes(sysn) if square else None,
                 cells=cells, block_state=states, caption=caption)
    return grid, items


def _lost_id(pre: str, mat: str, i: int, j: int) -> str:
    """The id of the change that makes entry (i, j) of `mat` 0."""
    return f"{pre}-d{mat}-{i}-{j}"


def _changes_html(s: Any, table: Mapping, mod: Any, pre: str) -> str:
    if not s.added:
        return ""
    out = [f"<h3>What step {s.index} adds</h3>",
           "<p class=\"muted\">Entry by entry, the derived matrices minus those of the previous "
           "step (blocks on and above the diagonal; the others are their transposes).</p>"]
    mats = list(dict.fromkeys([*_MATRICES, *(c.matrix for c in s.changes)]))
    sysn = s.derived
    for mat in mats:
        chs = [c for c in s.changes if c.matrix == mat]
        if not chs:
            out.append(f"<h4>Δ{_esc(mat)}: no change</h4>")
            continue
        blocks: dict[str, set[str]] = {}
        for c in chs:
            blocks.setdefault(c.block, set()).add(c.kind)
        head = ", ".join(f"[{_esc(b)}] {_esc('/'.join(sorted(k)))}" for b, k in blocks.items())
        out.append(f"<h4>Δ{_esc(mat)}: {head}</h4><ul class=\"changes\">")
        cols = sysn.dof if mat in _SQUARE else sysn.inputs
        for c in chs:
            where = f"{c.matrix}[{c.row}, {c.col}]"
            if c.kind == "loses":
                ident = f' id="{_lost_id(pre, mat, sysn.dof.index(c.row), cols.index(c.col))}"' \
                    if c.row in sysn.dof and c.col in cols else ""
                out.append(f'<li{ident}><span class="where">{_esc(where)}</span> = 0 '
                           f"(was {_math(c.old)}){_tag('loses', 'becomes 0')}</li>")
                continue
            op = "=" if c.kind == "new" else "+="
            terms = _terms(c.delta, table, mod.attribute)
            out.append(f'<li><span class="where">{_esc(where)}</span> {op} {_math(c.delta)}'
                       f"{_tag(c.kind, _ENTRY_WORDS.get(c.kind, c.kind))}"
                       f"{_trace_html(terms)}</li>")
        out.append("</ul>")
    return "\n".join(out)


def _claims_html(s: Any, pre: str) -> str:
    out = [f"<h3>Claims at step {s.index}</h3>", '<div class="scroll"><table class="data">',
           '<tr><th scope="col">verdict</th><th scope="col">claim</th><th scope="col">the '
           'paper says</th><th scope="col">evidence or counter-example</th></tr>']
    for c in s.claims:
        cond = (f'<br><span class="muted">holds only {_esc(c.condition)}</span>'
                if c.condition and c.status == "COND" else "")
        out.append(f'<tr id="{pre}-claim-{_slug(c.id)}"><td>{_status(c.status)}</td>'
                   f"<td><code>{_esc(c.id)}</code></td><td>{_esc(c.statement)} "
                   f'<span class="muted">[{_esc(c.source)}]</span></td>'
                   f"<td>{_esc(c.evidence)}{cond}</td></tr>")
    out.append("</table></div>")
    return "\n".join(out)


def _overview_html(steps: Sequence[Any]) -> str:
    ids: dict[str, Any] = {}
    for s in steps:
        for c in s.claims:
            ids.setdefault(c.id, c)
    out = ['<section id="overview"><h2>Claims at every step</h2>',
           '<div class="scroll"><table class="data"><tr><th scope="col">claim</th>'
           + "".join(f'<th scope="col"><a href="#step-{s.index}">step {s.index}</a></th>'
                     for s in steps) + "</tr>"]
    for cid, first in ids.items():
        cells = []
        for s in steps:
            hit = next((c for c in s.claims if c.id == cid), None)
            cells.append("<td></td>" if hit is None else
                         f'<td><a href="#s{s.index}-claim-{_slug(cid)}" '
                         f'title="{_esc(hit.evidence)}">{_status(hit.status)}</a></td>')
        out.append(f'<tr><th scope="row"><code>{_esc(cid)}</code><br><span class="muted">'
                   f"{_esc(first.statement)}</span></th>{''.join(cells)}</tr>")
    out.append("</table></div></section>")
    return "\n".join(out)


# -- the explain page --------------------------------------------------------------------------


def explain_page(explanation: Any, *, crosscheck: Any = None,
                 symbolic_limit: int = SYMBOLIC_LIMIT) -> str:
    """A vehicle's explanation and cross-check as one self-contained HTML page.

    Parameters
    ----------
    explanation : Explanation
        From :func:`ridecomfort.teaching.explain.explain`; read through its attributes
        (``n``, ``p``, ``m``, ``coordinates``, ``symbols``, ``system``,
        ``submatrices``, ``vehicle``) and ``shown()``, ``by_element()``.
    crosscheck : CrosscheckReport or sequence of CrosscheckReport, optional
        The verdicts to show entry by entry.  Default: run
        :func:`ridecomfort.crosscheck` on the explanation's vehicle, numeric,
        and symbolic (exact) too when the vehicle has at most `symbolic_limit`
        coordinates.  An empty sequence leaves the cross-check out.
    symbolic_limit : int, optional
        See `crosscheck`.

    Returns
    -------
    str
        The HTML document.

    Examples
    --------
    >>> from ridecomfort.examples import load_example
    >>> from ridecomfort.teaching.explain import explain
    >>> page = explain_page(explain(load_example("half-car")))
    >>> 'id="crosscheck"' in page and "agree" in page
    True
    """
    ex = explanation
    if crosscheck is None:
        from ..derive.crosscheck import crosscheck as cross_check

        reports = [cross_check(ex.vehicle)]
        if ex.n_dof <= symbolic_limit:
            reports.append(cross_check(ex.vehicle, symbolic=True))
    elif isinstance(crosscheck, Sequence):
        reports = list(crosscheck)
    else:
        reports = [crosscheck]
    system = ex.system
    numeric = None
    if getattr(system, "symbolic", False) and getattr(system, "values", None):
        numeric = system.numeric()
    name = ex.name
    body = ['<a class="skip" href="#main">Skip to the content</a>', "<header>",
            f"<h1>{_esc(name)}</h1>",
            f'<p class="lead">{_esc(ex.model)} model, ' +
            ("with unsprung masses" if ex.unsprung else "reduced (no unsprung masses, springs "
             "in series with the tires, paper eq. 1)") +
            f"; n = {ex.n} added-mass, p = {ex.p} body, m = {ex.m} wheel coordinates, "
            f"C [n+p+m, n+p+m] = [{ex.n_dof}, {ex.n_dof}]. Matrices of the "
            f"{_esc(system.method)} assembly, symbolic (CONTRACT.md section 6).</p>",
            '<ul class="toc"><li><a href="#layout">Block layout</a></li>'
            '<li><a href="#grids">Block grids</a></li><li><a href="#symbols">Symbols</a></li>'
            '<li><a href="#members">Submatrices, traced</a></li>' +
            ('<li><a href="#crosscheck">Cross-check</a></li>' if reports else "") +
            "</ul>", "</header>", '<main id="main">']
    body.append(_layout_html(ex))
    body.append(_explain_grids(ex))
    body.append(_symbols_html(ex))
    body.append(_members_html(ex, numeric))
    if reports:
        body.append(_crosscheck_html(ex, reports))
    body += ["</main>", f"<footer>Generated by {_esc(_generator())}: "
             "<code>ridecomfort explain --format html</code>. Self-contained: no network "
             "access is needed to view it.</footer>"]
    return _page(f"{name}: block layout and members", "\n".join(body), generator=_generator())


def _layout_html(ex: Any) -> str:
    sizes = {1: ex.n, 2: ex.p, 3: ex.m}
    out = ['<section id="layout"><h2>Block layout (paper eq. 4)</h2>',
           "<p>q = [ added masses (n) | body (p) | wheels (m) ]: the coordinates in the "
           "paper's order, each with the element that gives it.</p>",
           '<table class="data"><tr><th scope="col">#</th><th scope="col">coordinate</th>'
           '<th scope="col">block</th><th scope="col">from</th></tr>']
    for c in ex.coordinates:
        out.append(f"<tr><td>{c.index + 1}</td><td><code>{_esc(c.name)}</code></td>"
                   f"<td>{c.block}: {_LETTER[c.block]} = {sizes[c.block]}</td>"
                   f"<td>{_esc(c.source)}</td></tr>")
    out.append("</table>")
    empty = [k for k in (1, 2, 3) if not sizes[k]]
    if empty:
        out.append("<p>" + "; ".join(f"{_LETTER[k]} = 0: no {_BLOCK_WHAT[k]} coordinates, "
                                     f"block {k} is empty" for k in empty) + ".</p>")
    out.append("</section>")
    return "\n".join(out)


def _entry_ids(ex: Any) -> dict[tuple[str, str, str], str]:
    """(matrix, row, col) -> id of the traced member shown on the page."""
    dof = ex.system.dof
    out: dict[tuple[str, str, str], str] = {}
    for s in ex.shown():
        for e in s.entries:
            ident = f"m-{s.matrix}-{dof.index(e.row)}-{dof.index(e.col)}"
            out[s.matrix, e.row, e.col] = ident
    for s in ex.shown():
        if s.name[1] == s.name[2]:
            for e in s.entries:
                out.setdefault((s.matrix, e.col, e.row), out[s.matrix, e.row, e.col])
    return out


def _explain_grids(ex: Any) -> str:
    system = ex.system
    ids = _entry_ids(ex)
    nonzero = {s.name: s for s in ex.submatrices}
    out = ['<section id="grids"><h2>The 3 × 3 block grids of M, B, C</h2>',
           "<p>Each matrix entry by entry, to scale with n, p, m. Grey blocks have members, "
           "white ones are zero; point at or focus an entry for its formula and element.</p>",
           '<div class="grids">']
    for mat in _SQUARE[::-1]:
        value = system.matrix(mat)
        states = {}
        for i in (1, 2, 3):
            for j in (1, 2, 3):
                states[_block_name(mat, i, j)] = "member" if _block_name(mat, i, j) in nonzero \
                    else "zero"
        cells = {}
        for i in range(value.shape[0]):
            for j in range(value.shape[1]):
                x = value[i, j]
                if x == 0:
                    continue
                block = system.block_name(mat, i, j)
                where = f"{mat}[{system.dof[i]}, {system.dof[j]}]"
                ident = ids.get((mat, system.dof[i], system.dof[j]))
                cells[i, j] = _Cell("member", f"{where}, block [{block}]", f"{where} = {x}",
                                    f"#{ident}" if ident else "")
        out.append(_grid(matrix=mat, ident=f"grid-{mat}", rows=system.dof, cols=system.dof,
                         row_sizes=_sizes(ex), col_sizes=_sizes(ex), cells=cells,
                         block_state=states,
                         caption=f"{_esc(_TITLES[mat])}, {ex.n_dof} {_TIMES} {ex.n_dof}"))
    out.append("</div></section>")
    return "\n".join(out)


def _symbols_html(ex: Any) -> str:
    out = ['<section id="symbols"><h2>Symbols (CONTRACT.md section 6), element by element</h2>',
           '<table class="data"><tr><th scope="col">element</th><th scope="col">symbol</th>'
           '<th scope="col">what it is</th><th scope="col">kind</th></tr>']
    for role in ex.symbols.values():
        note = f'<br><span class="muted">{_esc(role.note)}</span>' if role.note else ""
        out.append(f"<tr><td>{_esc(role.element)}</td><td>{_math(role.symbol)} "
                   f"<code>{_esc(role.symbol)}</code></td><td>{_esc(role.role)}{note}</td>"
                   f"<td>{_esc(role.kind)}</td></tr>")
    out.append("</table></section>")
    return "\n".join(out)


def _members_html(ex: Any, numeric: Any) -> str:
    dof = ex.system.dof
    shown = ex.shown()
    names = {s.name for s in shown}
    out = ['<section id="members"><h2>Submatrices, every member traced to its element</h2>',
           "<p>Each term of an expanded member holds one rate (a stiffness, a damping or an "
           "inertia): it names the element the term comes from; the other symbols are its "
           "geometry.</p>"]
    for mat in _SQUARE:
        subs = [s for s in shown if s.matrix == mat]
        if not subs:
            continue
        out.append(f"<h3>{_esc(_TITLES[mat])}</h3>")
        zeros = ex.zero_blocks(mat)
        if zeros:
            out.append(f'<p class="muted">Zero blocks: {", ".join(f"[{z}]" for z in zeros)}.</p>')
        for s in subs:
            rows, cols = s.shape
            out.append(f'<article class="sub" id="sub-{s.name}"><h4>[{_esc(s.name)}], '
                       f"{rows} {_TIMES} {cols}</h4>")
            transposed = s.transpose_of is not None and s.transpose_of in names
            if transposed:
                out.append(f'<p>[{_esc(s.name)}] = <a href="#sub-{s.transpose_of}">'
                           f"[{_esc(s.transpose_of)}]</a><sup>T</sup>: the same members, "
                           "transposed.</p>")
            else:
                out.append(_matrix_table(s))
                groups = ex.by_element(s)
                if groups:
                    out.append("<p>Members by element:</p><ul class=\"members\">" + "".join(
                        f"<li>{_esc(source)}: " + "; ".join(
                            f'<span class="where">({_esc(e.row)}, {_esc(e.col)})</span> '
                            f"{_math(t)}" for e, t in items) + "</li>"
                        for source, items in groups) + "</ul>")
            sym = " (symmetric: on and above the diagonal)" if s.name[1] == s.name[2] else ""
            items = []
            for e in s.entries:
                i, j = dof.index(e.row), dof.index(e.col)
                num = ""
                if numeric is not None:
                    number = formula_html(float(numeric.matrix(mat)[i, j]))
                    num = f' <span class="muted">= {number}</span>'
                items.append(f'<li id="m-{mat}-{i}-{j}"><span class="where">{_esc(mat)}'
                             f"[{_esc(e.row)}, {_esc(e.col)}]</span> "
                             f'<span class="muted">[{_esc(s.name)}]</span> = {_math(e.value)}'
                             f"{num}{_trace_html(e.terms)}</li>")
            summary = f"The {len(items)} member{'s' * (len(items) != 1)}{sym}, traced"
            opened = "" if transposed else " open"
            out.append(f"<details{opened}><summary>{summary}</summary>"
                       f'<ul class="members">{"".join(items)}</ul></details></article>')
    out.append("</section>")
    return "\n".join(out)


def _matrix_table(s: Any) -> str:
    head = "".join(f'<th scope="col">{_esc(c)}</th>' for c in s.cols)
    rows = []
    for i, r in enumerate(s.rows):
        cells = "".join(f'<td>{_math(s.value[i, j])}</td>' for j in range(len(s.cols)))
        rows.append(f'<tr><th scope="row">{_esc(r)}</th>{cells}</tr>')
    return (f'<div class="scroll"><table class="mat"><tr><td></td>{head}</tr>'
            f'{"".join(rows)}</table></div>')


def _report_words(r: Any) -> str:
    if r.symbolic:
        return "symbolic (exact: every difference must expand to 0)"
    return (f"numeric (relative tolerance {r.rtol:g} on the scale √(d<sub>i</sub> "
            f"d<sub>j</sub>) of each entry; largest deviation {r.max_deviation:.2g})")


def _crosscheck_html(ex: Any, reports: Sequence[Any]) -> str:
    system = ex.system
    out = ['<section id="crosscheck"><h2>Cross-check: the block pattern against '
           "Lagrange's equation</h2>",
           "<p>The formal block assembly and the energy derivation share only the vehicle "
           "description; they are compared entry by entry.</p><ul class=\"members\">"]
    bad: dict[tuple[str, str, str], list[tuple[Any, Any]]] = {}
    for r in reports:
        total = sum(r.compared.values())
        verdict = _status("PASS") + f" all {total} entries agree" if r.agree else \
            _status("FAIL") + f" {len(r.mismatches)} of {total} entries differ"
        skipped = sum(getattr(r, "skipped", {}).values())
        extra = f"; {skipped} entries not compared" if skipped else ""
        counts = ", ".join(f"{_esc(m)} {c}" for m, c in r.compared.items())
        out.append(f"<li>{_report_words(r)}: {verdict} ({counts}{extra})</li>")
        for mm in r.mismatches:
            bad.setdefault((mm.matrix, mm.row, mm.col), []).append((r, mm))
    out.append("</ul>")
    kinds = [("symbolic" if r.symbolic else "numeric") for r in reports]
    out.append('<div class="grids">')
    mats = list(dict.fromkeys(m for r in reports for m in r.compared))
    for mat in mats:
        value = system.matrix(mat)
        square = mat in _SQUARE
        cols = system.dof if square else ("F",) if mat == "F" else system.inputs
        cells, states = {}, {}
        for i in range(value.shape[0]):
            for j in range(value.shape[1]):
                key = (mat, system.dof[i], cols[j])
                block = system.block_name(mat, i, j)
                where = f"{mat}[{system.dof[i]}, {cols[j]}]"
                hits = bad.get(key, [])
                if hits:
                    states[block] = "differ"
                    text = "; ".join(f"{'symbolic' if r.symbolic else 'numeric'} differs: "
                                     f"formal {mm.formal}, derived {mm.derived}"
                                     for r, mm in hits)
                    cells[i, j] = _Cell("differ", f"{where}, block [{block}]: differs",
                                        f"{where}: {text}", f"#x-{mat}-{i}-{j}")
                else:
                    states.setdefault(block, "agree")
                    text = " and ".join(kinds) + (" agree" if len(kinds) > 1 else " agrees")
                    cells[i, j] = _Cell("agree", f"{where}, block [{block}]: {text}",
                                        f"{where}: {text}")
        out.append(_grid(matrix=mat, ident=f"x-{mat}", rows=system.dof, cols=cols,
                         row_sizes=_sizes(ex), col_sizes=_sizes(ex) if square else None,
                         cells=cells, block_state=states,
                         caption=f"{_esc(mat)}: the verdict of each entry"))
    out.append("</div>")
    if bad:
        out.append('<h3>Entries that differ</h3><table class="data"><tr><th scope="col">entry'
                   '</th><th scope="col">block</th><th scope="col">check</th><th scope="col">'
                   'formal</th><th scope="col">derived</th></tr>')
        for (mat, row, col), hits in bad.items():
            cols = system.dof if mat in _SQUARE else system.inputs
            ident = f"x-{mat}-{system.dof.index(row)}-{cols.index(col)}"
            for k, (r, mm) in enumerate(hits):
                id_attr = f' id="{ident}"' if k == 0 else ""
                out.append(f'<tr{id_attr}><td class="where">{_esc(mat)}[{_esc(row)}, '
                           f"{_esc(col)}]</td><td>[{_esc(mm.block)}]</td><td>"
                           f"{'symbolic' if r.symbolic else 'numeric'}</td>"
                           f"<td>{_value_html(mm.formal)}</td><td>{_value_html(mm.derived)}"
                           "</td></tr>")
        out.append("</table>")
    out.append("</section>")
    return "\n".join(out)


def _value_html(value: Any) -> str:
    try:
        return _math(value)
    except TypeError:
        return _esc(value)


# -- writing -----------------------------------------------------------------------------------


def save(text: str, path: str | Path) -> None:
    """Write a page (or any text output) to `path`, UTF-8.

    Raises
    ------
    InputError
        The file cannot be written (the CLI's exit status 2).
    """
    from ..exceptions import InputError

    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise InputError(f"-o/--output: cannot write {str(path)!r}: "
                                     f"{exc.strerror or exc}") from None
