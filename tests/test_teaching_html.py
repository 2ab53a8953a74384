"""The teaching pages (ridecomfort.teaching.html): structure, and a real headless browser.

Structural tests parse the pages with :mod:`html.parser` and check that every
member of every block, every change and every claim is on the page, that the
markup nests validly with unique ids, and that nothing refers outside the
file.  Browser tests run Debian's ``chromium`` (installed by
``.ci/install-browser``; skipped with the reason when it is missing, except
in CI, where a missing browser is a failure) through
the DevTools protocol over ``--remote-debugging-pipe``: a screenshot per page
checked for content and for the highlighted blocks where the page's layout
puts them, the step selector driven by real key and mouse events, and
``--dump-dom`` of a page opened at ``#step=N``.

The pages the tutorial links and the README's screenshot are made here too:
``python tests/test_teaching_html.py --update`` writes ``docs/induction.html``,
``docs/induction-beyond.html`` (the elements beyond the paper, issue 14),
``docs/paper-4-wheel.html``, ``docs/truck-cab.html`` and
``docs/teaching-induction.png`` (the screenshot carries the SHA-256 of the
page it shows in a PNG text chunk);
:func:`test_docs_pages_are_current` and :func:`test_readme_screenshot_is_current`
fail when the program's pages have changed since (no browser needed for these).
"""

from __future__ import annotations

import base64
import contextlib
import hashlib
import io
import json
import os
import re
import select
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from collections import Counter
from dataclasses import dataclass, field, replace
from html.parser import HTMLParser
from pathlib import Path

import pytest
import sympy
from repository import ROOT
from test_induction_elements import BEYOND
from test_induction_elements import beyond_walk as walk_beyond

from ridecomfort.derive.crosscheck import compare
from ridecomfort.examples import example_names, load_example
from ridecomfort.teaching.explain import explain, symbol_table
from ridecomfort.teaching.html import explain_page, formula_html, induction_page, symbol_html
from ridecomfort.teaching.induction import walk

DOCS = ROOT / "docs"
SCREENSHOT = DOCS / "teaching-induction.png"
EXPLAINED = ("paper-4-wheel", "truck-cab")      # the examples whose explain pages docs/ keeps

UPDATE = "docs/ is stale: run 'python tests/test_teaching_html.py --update'"
SCREENSHOT_KEY = "ridecomfort-page-sha256"
CHROMIUM = shutil.which("chromium")
NO_BROWSER = "chromium is not installed (.ci/install-browser installs it with apt-get)"


def require_browser() -> None:
    """Skip without chromium; in CI (CI set) fail instead, so the browser tests cannot be
    skipped there unnoticed."""
    if CHROMIUM is None:
        if os.environ.get("CI", "").lower() not in ("", "0", "false"):
            pytest.fail(f"{NO_BROWSER}: .ci/run must call it before the tests")
        pytest.skip(NO_BROWSER)

# -- parsing ------------------------------------------------------------------------------

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}
PHRASING_ONLY = {"p", "span", "a", "code", "var", "sub", "sup", "strong", "em", "b", "kbd",
                 "summary", "h1", "h2", "h3", "h4", "figcaption", "caption", "label", "button"}
FLOW = {"div", "p", "ul", "ol", "li", "table", "tr", "td", "th", "section", "article",
        "figure", "details", "nav", "header", "footer", "main", "aside", "h1", "h2", "h3",
        "h4"}
PARENTS = {"li": {"ul", "ol"}, "tr": {"table", "thead", "tbody", "tfoot"}, "td": {"tr"},
           "th": {"tr"}, "summary": {"details"}, "caption": {"table"},
           "figcaption": {"figure"}}
URL_ATTRIBUTES = {"href", "src", "action", "formaction", "poster", "data", "srcset", "cite",
                  "background", "manifest", "ping", "xlink:href"}


@dataclass(eq=False)
class Element:
    tag: str
    attrs: dict
    parent: Element | None
    parts: list = field(default_factory=list)
    first: int = 0     # its descendants are Page.elements[first:last]
    last: int = 0

    @property
    def text(self) -> str:
        return "".join(self.parts)

    @property
    def classes(self) -> set[str]:
        return set((self.attrs.get("class") or "").split())

    def ancestors(self):
        e = self.parent
        while e is not None:
            yield e
            e = e.parent


class Page(HTMLParser):
    """The elements of a page, with the nesting errors and the ids found."""

    def __init__(self, text: str):
        super().__init__(convert_charrefs=True)
        self.stack: list[Element] = []
        self.elements: list[Element] = []
        self.errors: list[str] = []
        self.feed(text)
        self.close()
        if self.stack:
            self.errors.append(f"unclosed at the end: {[e.tag for e in self.stack]}")
        self.ids = Counter(e.attrs["id"] for e in self.elements if "id" in e.attrs)
        self.by_id = {e.attrs["id"]: e for e in self.elements if "id" in e.attrs}

    def handle_starttag(self, tag, attrs):
        parent = self.stack[-1] if self.stack else None
        el = Element(tag, dict(attrs), parent)
        where = f"line {self.getpos()[0]}"
        if tag in PARENTS and (parent is None or parent.tag not in PARENTS[tag]):
            self.errors.append(f"{where}: <{tag}> inside <{parent.tag if parent else None}>")
        if tag in FLOW and parent is not None:
            bad = [a.tag for a in [parent, *parent.ancestors()] if a.tag in PHRASING_ONLY]
            if bad and tag != "li":
                self.errors.append(f"{where}: block <{tag}> inside <{bad[0]}>")
        if tag in ("a", "button") and any(a.tag in ("a", "button") for a in el.ancestors()):
            self.errors.append(f"{where}: interactive <{tag}> inside another")
        self.elements.append(el)
        el.first = el.last = len(self.elements)
        if tag not in VOID:
            self.stack.append(el)

    def handle_startendtag(self, tag, attrs):
        if tag not in VOID:
            self.errors.append(f"line {self.getpos()[0]}: <{tag}/> is not a void element")
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            self.errors.append(f"line {self.getpos()[0]}: end tag of void <{tag}>")
            return
        if not self.stack or self.stack[-1].tag != tag:
            self.errors.append(f"line {self.getpos()[0]}: </{tag}> closes "
                               f"<{self.stack[-1].tag if self.stack else None}>")
            return
        self.stack.pop().last = len(self.elements)

    def handle_data(self, data):
        for e in self.stack:
            e.parts.append(data)

    def find(self, tag: str | None = None, cls: str | None = None, within: Element | None = None):
        pool = self.elements if within is None else self.elements[within.first:within.last]
        return [e for e in pool if (tag is None or e.tag == tag)
                and (cls is None or cls in e.classes)]


def grid_cells(page: Page, ident: str) -> dict[tuple[int, int], Element]:
    """The entries of the grid `ident`, by (row, column): they come in row-major order."""
    grid = page.by_id[ident]
    [box] = page.find("div", "grid", within=grid)
    cols = int(box.attrs["data-cols"])
    cells = [c for c in page.find(within=box) if "c" in c.classes]
    return {divmod(k, cols): c for k, c in enumerate(cells)}


def plain(fragment: str) -> str:
    """The text a browser shows for an HTML fragment (tags dropped, entities decoded)."""
    p = Page(f"<div>{fragment}</div>")
    return p.elements[0].text


def assert_well_formed(text: str) -> Page:
    page = Page(text)
    assert not page.errors, page.errors[:10]
    dup = [k for k, n in page.ids.items() if n > 1]
    assert not dup, f"ids used more than once: {dup[:10]}"
    for e in page.elements:
        for key in ("href", "aria-controls", "aria-labelledby"):
            ref = e.attrs.get(key)
            if key == "href" and ref is not None:
                assert ref.startswith("#"), f"<{e.tag} href={ref!r}>: not an in-page link"
                ref = ref[1:]
            if ref:
                assert ref in page.ids, f"<{e.tag} {key}={ref!r}>: no such id"
    return page


def assert_offline(text: str, page: Page) -> None:
    """Nothing on the page can reach outside the file."""
    for needle in ("http:", "https:", "//", "url(", "@import", "<iframe", "<object", "<embed",
                   "<link", "<img", "srcset"):
        assert needle not in text.lower(), f"{needle!r} on the page"
    for e in page.elements:
        for key, value in e.attrs.items():
            if key in URL_ATTRIBUTES and value is not None:
                assert value.startswith(("#", "data:")), f"<{e.tag} {key}={value!r}>"
    scripts = [e for e in page.elements if e.tag == "script"]
    assert len(scripts) == 1 and "src" not in scripts[0].attrs
    csp = [e for e in page.elements if e.tag == "meta"
           and e.attrs.get("http-equiv") == "Content-Security-Policy"]
    assert csp and "default-src 'none'" in csp[0].attrs["content"]
    digest = base64.b64encode(hashlib.sha256(scripts[0].text.encode()).digest()).decode()
    assert f"'sha256-{digest}'" in csp[0].attrs["content"], "the CSP does not allow the script"


def test_docstring_examples():
    """The examples of the html package's modules, and of the teaching layer's others."""
    import doctest
    import importlib
    import pkgutil

    import ridecomfort.teaching as teaching
    import ridecomfort.teaching.html as package

    attempted: dict[str, int] = {}
    failed = 0
    for pkg in (package, teaching):
        for info in pkgutil.iter_modules(pkg.__path__):
            module = importlib.import_module(f"{pkg.__name__}.{info.name}")
            result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
            attempted[pkg.__name__] = attempted.get(pkg.__name__, 0) + result.attempted
            failed += result.failed
    assert failed == 0
    assert attempted[package.__name__] >= 4 and attempted[teaching.__name__] >= 12


# -- formulas ---------------------------------------------------------------------------------

a1, a2, b1, c1, c2, cg1, cc1, eY1, mu1, Ix = sympy.symbols("a1 a2 b1 c1 c2 cg1 cc1 eY1 mu1 Ix")
NNB = "\u202f"
MINUS = "\u2212"


def v(name: str, sub: str) -> str:
    return f"<var>{name}<sub>{sub}</sub></var>"


@pytest.mark.parametrize(("expr", "expected"), [
    (2 * a1 * c1 - 2 * a2 * c2,
     f"2{NNB}{v('a', '1')}{NNB}{v('c', '1')} {MINUS} 2{NNB}{v('a', '2')}{NNB}{v('c', '2')}"),
    (-cc1 * eY1, f"{MINUS}{v('cc', '1')}{NNB}{v('e', 'Y1')}"),
    (2 * b1**2 * c1, f"2{NNB}{v('b', '1')}<sup>2</sup>{NNB}{v('c', '1')}"),
    (c1 + cg1, f"{v('c', '1')} + {v('c', 'g1')}"),
    (mu1, v("m", "u1")),
    (Ix, v("I", "x")),
    (c1 / (2 * b1**2),
     f'<span class="frac"><span>{v("c", "1")}</span><span>2{NNB}{v("b", "1")}<sup>2</sup>'
     "</span></span>"),
    (sympy.Rational(-3, 4), f'{MINUS}<span class="frac"><span>3</span><span>4</span></span>'),
    ((a1 + a2)**2, f"({v('a', '1')} + {v('a', '2')})<sup>2</sup>"),
    (c1 * (a1 - a2), f"{v('c', '1')}{NNB}({v('a', '1')} {MINUS} {v('a', '2')})"),
    (sympy.sqrt(c1 * cg1), f'√<span class="rad">{v("c", "1")}{NNB}{v("c", "g1")}</span>'),
    (sympy.Integer(0), "0"),
    (sympy.Integer(-7), f"{MINUS}7"),
    (-1250.0, f"{MINUS}1250"),
    (2.5e-7, f"2.5{NNB}×{NNB}10<sup>{MINUS}7</sup>"),
    (412000.0, "412000"),
    (1.0e12, "10<sup>12</sup>"),
])
def test_formula_html(expr, expected):
    assert formula_html(expr) == expected


def test_formula_html_reads_as_the_expression():
    """Dropping the markup leaves the expression in ordinary notation."""
    e = 2 * a1**2 * c1 + 2 * a2**2 * c2 - cc1 * eY1
    text = plain(formula_html(e)).replace(NNB, "*").replace(MINUS, "-")
    assert text == "2*a12*c1 + 2*a22*c2 - cc1*eY1"   # a1² reads a12 once the sup is gone


@pytest.mark.parametrize("bad", ["c1 + c2", b"x", True, [1, 2], None])
def test_formula_html_parses_nothing(bad):
    with pytest.raises(TypeError, match="expected a sympy expression or a number"):
        formula_html(bad)


def test_symbols_are_told_apart():
    """Every symbol of every example and of the walk looks different on the page."""
    from ridecomfort.teaching.induction import generic_vehicle

    vehicles = [load_example(n) for n in example_names()]
    vehicles.append(generic_vehicle(6, 4, kind="multi_point"))
    for vehicle in vehicles:
        shown = {}
        for s in symbol_table(vehicle):
            html = symbol_html(s)
            assert html.startswith("<var>") and html.endswith("</var>")
            assert shown.setdefault(html, s) == s, f"{s} and {shown[html]} both show as {html}"


# -- the induction page -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def default_walk():
    return walk()


@pytest.fixture(scope="module")
def default_page(default_walk):
    return induction_page(default_walk)


def check_induction_page(report, text: str) -> Page:
    page = assert_well_formed(text)
    assert_offline(text, page)
    steps = page.find("section", "step")
    assert [s.attrs["id"] for s in steps] == [f"step-{s.index}" for s in report.steps]
    tabs = page.find("a", "tab")
    assert [t.attrs["href"] for t in tabs] == [f"#step-{s.index}" for s in report.steps]
    assert report.summary() in page.elements[0].text
    for s, section in zip(report.steps, steps, strict=True):
        assert s.label in section.text
        system = s.derived
        rates = {sym: role for sym, role in symbol_table(s.vehicle).items()
                 if role.kind != "geometry"}
        lost = {(c.matrix, c.row, c.col) for c in s.changes if c.kind == "loses"}
        for mat in ("M", "B", "C", "Kh", "Bh"):
            value = system.matrix(mat)
            cols = system.dof if mat in ("M", "B", "C") else system.inputs
            assert section in page.by_id[f"s{s.index}-{mat}"].ancestors()
            cells = grid_cells(page, f"s{s.index}-{mat}")
            assert set(cells) == {(i, j) for i in range(value.shape[0])
                                  for j in range(value.shape[1])}
            for i in range(value.shape[0]):
                for j in range(value.shape[1]):
                    if value[i, j] == 0:
                        if (mat, system.dof[i], cols[j]) in lost:
                            assert cells[i, j].text == "○"
                            assert "= 0 (was" in page.by_id[cells[i, j].attrs["href"][1:]].text
                        elif mat not in ("M", "B", "C") or (mat, cols[j], system.dof[i]) \
                                not in lost:
                            assert cells[i, j].tag == "span" and cells[i, j].text == ""
                        continue
                    item = page.by_id[f"s{s.index}-{mat}-{i}-{j}"]
                    for sym in value[i, j].free_symbols & set(rates):
                        assert rates[sym].source in item.text, (item.text, rates[sym].source)
                    assert section in item.ancestors()
                    assert f"{mat}[{system.dof[i]}, {cols[j]}]" in item.text
                    assert plain(formula_html(value[i, j])) in item.text
                    assert f"[{system.block_name(mat, i, j)}]" in item.text
                    assert cells[i, j].tag == "a"
                    assert cells[i, j].attrs["href"] == f"#s{s.index}-{mat}-{i}-{j}"
                    assert f"{mat}[{system.dof[i]}, {cols[j]}]" in cells[i, j].attrs["title"]
        changes = page.find("ul", "changes", within=section)
        listed = "".join(u.text for u in changes)
        for ch in s.changes:
            assert f"{ch.matrix}[{ch.row}, {ch.col}]" in listed
            gone = ch.kind in ("loses", "removed")
            assert plain(formula_html(ch.old if gone else ch.delta)) in listed
        for d in s.removed_dof:
            assert d in section.text and d not in system.dof
        for c in s.claims:
            row = page.by_id[f"s{s.index}-claim-{re.sub(r'[^A-Za-z0-9_-]+', '-', c.id)}"]
            assert c.status in row.text and c.id in row.text
            assert c.evidence in row.text and c.statement in row.text
            if c.status == "COND":
                assert c.condition in row.text
    overview = page.by_id["overview"]
    badges = [e for e in page.find("span", "st", within=overview)]
    assert len(badges) == sum(len(s.claims) for s in report.steps)
    assert Counter(b.text.split()[-1] for b in badges) == Counter(
        {k: n for k, n in report.counts().items() if n})
    return page


def block_state(page: Page, step: int, mat: str, block: str) -> str:
    grid = page.by_id[f"s{step}-{mat}"]
    [blk] = [e for e in page.find("div", "blk", within=grid) if e.attrs["data-block"] == block]
    [state] = [c[2:] for c in blk.classes if c.startswith("b-")]
    return state


def test_induction_page_default_walk(default_walk, default_page):
    page = check_induction_page(default_walk, default_page)
    # step 2 adds seat 1: [c11], [c12] are new, the members of [c22] gain its spring
    assert block_state(page, 2, "C", "c11") == "new"
    assert block_state(page, 2, "C", "c12") == "new"
    # step 4 adds the unsprung masses: the wheel blocks are new, [c22] keeps its members
    for b in ("c23", "c32", "c33"):
        assert block_state(page, 4, "C", b) == "new"
    assert block_state(page, 4, "C", "c22") == "member"
    assert block_state(page, 4, "C", "c13") == "zero"
    # ... and the road now acts on the wheels: the body rows of Kh become 0
    assert block_state(page, 4, "Kh", "kh2") == "loses"
    assert block_state(page, 4, "Kh", "kh3") == "new"
    assert block_state(page, 2, "C", "c22") == "gains"
    # step 6 adds axle 4: [c32] gains rows, the members of [c22] gain terms, [c11] unchanged
    assert block_state(page, 6, "C", "c32") == "grows"
    assert block_state(page, 6, "C", "c22") == "gains"
    assert block_state(page, 6, "C", "c11") == "member"
    # a new member is drawn as new, an old one that gains terms as gaining
    s6 = default_walk.steps[5]
    w = s6.derived.dof.index("w4L.z")
    z = s6.derived.dof.index("body.z")
    cells = grid_cells(page, "s6-C")
    assert "e-new" in cells[w, z].classes and cells[w, z].text == "●"
    assert "e-gains" in cells[z, z].classes and cells[z, z].text == "+"
    assert "e-member" in cells[0, 0].classes and cells[0, 0].text == "•"
    assert "suspension spring c4 of axle 4" in page.by_id[f"s6-C-{w}-{z}"].text


@pytest.fixture(scope="module")
def beyond_walk():
    """The walk of docs/induction-beyond.html, made once (tests/test_induction_elements.py)."""
    return walk_beyond()


@pytest.fixture(scope="module")
def beyond_page(beyond_walk):
    return induction_page(beyond_walk)


def test_induction_page_beyond_the_paper(beyond_walk, beyond_page):
    """The steps that turn an axle solid, add the bars and put a seat on the cab are on the page:
    what each adds to which block, the members it removes, the claims that become COND."""
    page = check_induction_page(beyond_walk, beyond_page)
    assert [s.attrs["id"] for s in page.find("section", "step")] == [
        f"step-{k}" for k in range(1, 7)]
    # step 3: axle 2 becomes a beam; its rows are new, the wheels' members are listed as removed
    assert block_state(page, 3, "C", "c33") == "grows"
    assert block_state(page, 3, "C", "c22") == "gains"
    s3 = page.by_id["step-3"]
    assert "Removed coordinates: w2L.z, w2R.z" in s3.text
    assert "C[w2L.z, w2L.z] removed (was" in s3.text and "removed with its coordinate" in s3.text
    # step 4: the bar of axle 1 couples its wheels in [c33]; the claim is COND
    assert block_state(page, 4, "C", "c33") == "gains"
    assert block_state(page, 4, "M", "m33") == "member"
    row = page.by_id["s4-claim-c33_diagonal"]
    assert page.find("span", "st-cond", within=row) and "without anti-roll bars" in row.text
    s4 = beyond_walk.steps[3]
    wl, wr = s4.derived.dof.index("w1L.z"), s4.derived.dof.index("w1R.z")
    assert "rate ks1 of the anti-roll bar of axle 1" in page.by_id[f"s4-C-{wl}-{wr}"].text
    # step 6: the seat on the cab joins the cab's rows in [c11], nothing in [c12]
    assert block_state(page, 6, "C", "c11") == "grows"
    assert block_state(page, 6, "C", "c12") == "member"
    for cid in ("c11_blocks", "c12_rows"):
        assert page.find("span", "st-cond", within=page.by_id[f"s6-claim-{cid}"])


@pytest.mark.parametrize("options", [
    {"kind": "multi_point", "axles": (2, 2), "added": (0, 1), "unsprung": "no"},
    {"model": "plane", "axles": (2, 3), "added": (1, 2), "unsprung": "yes"},
    {"axles": (3, 3), "added": (2, 2), "unsprung": "no"},
])
def test_induction_page_other_walks(options):
    report = walk(**options)
    page = check_induction_page(report, induction_page(report))
    if options.get("kind") == "multi_point" or options.get("model") == "plane":
        assert report.counts()["COND"] > 0
        assert page.find("span", "st-cond")


def test_induction_page_shows_a_failed_claim(default_walk):
    """A FAIL verdict (planted) is on the page with its evidence, in the overview too."""
    s = default_walk.steps[2]
    bad = replace(s.claims[0], status="FAIL", evidence="[c11] is 9 x 9, expected 2 x 2")
    report = replace(default_walk, steps=(*default_walk.steps[:2],
                                          replace(s, claims=(bad, *s.claims[1:])),
                                          *default_walk.steps[3:]))
    text = induction_page(report)
    page = check_induction_page(report, text)
    row = page.by_id[f"s3-claim-{bad.id}"]
    assert page.find("span", "st-fail", within=row) and "expected 2 x 2" in row.text
    assert "1 FAIL" in page.elements[0].text


def test_induction_page_a_member_that_becomes_zero(default_walk):
    """A member of C that becomes 0 (planted) is drawn on both sides of the diagonal,
    linked to the change that says what it was."""
    from ridecomfort.teaching.induction import Change

    s = default_walk.steps[2]
    lost = Change("C", "c11", "a1.z", "a2.z", "loses", -c1, c1)
    report = replace(default_walk, steps=(*default_walk.steps[:2],
                                          replace(s, changes=(*s.changes, lost)),
                                          *default_walk.steps[3:]))
    page = check_induction_page(report, induction_page(report))
    cells = grid_cells(page, "s3-C")
    i, j = s.derived.dof.index("a1.z"), s.derived.dof.index("a2.z")
    assert cells[i, j].attrs["href"] == cells[j, i].attrs["href"]
    assert cells[i, j].text == cells[j, i].text == "○"
    item = page.by_id[cells[i, j].attrs["href"][1:]]
    assert "C[a1.z, a2.z] = 0 (was" in item.text and plain(formula_html(c1)) in item.text
    assert block_state(page, 3, "C", "c11") == "grows"   # seat 2 adds its row and column


# -- the explain page ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def explained():
    return {name: explain(load_example(name)) for name in example_names()}


def check_explain_page(ex, text: str) -> Page:
    page = assert_well_formed(text)
    assert_offline(text, page)
    dof = ex.system.dof
    for c in ex.coordinates:
        assert c.name in page.by_id["layout"].text and c.source in page.by_id["layout"].text
    for s in ex.shown():
        article = page.by_id[f"sub-{s.name}"]
        for e in s.entries:
            i, j = dof.index(e.row), dof.index(e.col)
            item = page.by_id[f"m-{s.matrix}-{i}-{j}"]
            assert article in item.ancestors()
            assert plain(formula_html(e.value)) in item.text
            for t in e.terms:
                assert t.source in item.text
    shown = {s.name for s in ex.shown()}
    for mat in ("M", "B", "C"):
        value = ex.system.matrix(mat)
        cells = grid_cells(page, f"grid-{mat}")
        assert len(cells) == value.shape[0] * value.shape[1]
        for (i, j), c in cells.items():
            if value[i, j] == 0:
                assert c.classes == {"c"} and c.text == ""
                continue
            assert "e-member" in c.classes
            block = ex.system.block_name(mat, i, j)
            if block in shown:     # linked to its traced member (the mirror below the diagonal)
                lo, hi = sorted((i, j)) if block[1] == block[2] else (i, j)
                assert c.tag == "a" and c.attrs["href"] == f"#m-{mat}-{lo}-{hi}", c.attrs
            else:
                assert c.tag == "span"
    for role in ex.symbols.values():
        assert plain(symbol_html(role.symbol)) in page.by_id["symbols"].text
    return page


@pytest.mark.parametrize("name", example_names())
def test_explain_page_examples(explained, name):
    ex = explained[name]
    page = check_explain_page(ex, explain_page(ex))
    # the default cross-check: numeric and (the examples are small) symbolic, every entry
    box = page.by_id["crosscheck"]
    assert "numeric" in box.text and "symbolic" in box.text
    for mat in ("M", "B", "C", "Kh", "Bh"):
        cells = grid_cells(page, f"x-{mat}").values()
        value = ex.system.matrix(mat)
        assert len(cells) == value.shape[0] * value.shape[1]
        assert all("e-agree" in c.classes and c.text == "✓" for c in cells)
        assert all("numeric and symbolic agree" in c.attrs["aria-label"] for c in cells)


def test_explain_page_only_numeric_past_the_limit(explained):
    ex = explained["car"]
    page = Page(explain_page(ex, symbolic_limit=ex.n_dof - 1))
    assert "symbolic" not in page.by_id["crosscheck"].text
    none = Page(explain_page(ex, crosscheck=()))
    assert "crosscheck" not in none.by_id


def test_explain_page_names_a_differing_entry(explained):
    """A planted wrong member of the formal side is shown as differing, with both values."""
    from ridecomfort.derive.assembly import assemble
    from ridecomfort.derive.energy import derive_system

    ex = explained["car"]
    formal = assemble(ex.vehicle)
    derived = derive_system(ex.vehicle)
    C = formal.C.copy()
    C[1, 5] += 1234.5
    report = compare(replace(formal, C=C), derived)
    assert not report.agree
    page = check_explain_page(ex, explain_page(ex, crosscheck=report))
    bad = {k: c for k, c in grid_cells(page, "x-C").items() if "e-differ" in c.classes}
    assert list(bad) == [(1, 5)] and bad[1, 5].text == "✗"
    row = page.by_id[bad[1, 5].attrs["href"][1:]]
    assert f"C[{ex.system.dof[1]}, {ex.system.dof[5]}]" in row.text
    formal_text = plain(formula_html(float(C[1, 5])))
    assert formal_text in row.text and "✗ FAIL" in page.by_id["crosscheck"].text


def test_explain_page_refuses_another_vehicles_report(explained):
    """A report on other matrices is bad input with the parameter's name, not a ValueError."""
    from ridecomfort.derive.assembly import assemble
    from ridecomfort.derive.energy import derive_system
    from ridecomfort.exceptions import InputError

    truck = load_example("truck-8-wheel")
    formal = assemble(truck)
    C = formal.C.copy()
    C[0, 15] += 1.0
    report = compare(replace(formal, C=C), derive_system(truck))
    with pytest.raises(InputError, match=r"^crosscheck: expected reports on this vehicle"):
        explain_page(explained["half-car"], crosscheck=report)


def test_page_formulas_use_the_parameter_tables_names():
    """The pages name symbols from the table: a name the bare symbol would not get shows."""
    from ridecomfort.teaching.elements import SymbolName
    from ridecomfort.teaching.html import Formulas

    fm = Formulas({sympy.Symbol("c1"): SymbolName("k", "s1")})
    assert fm(2 * c1 * a1) == f"2{NNB}{v('a', '1')}{NNB}{v('k', 's1')}"
    assert formula_html(2 * c1 * a1) == f"2{NNB}{v('a', '1')}{NNB}{v('c', '1')}"


def test_explain_page_only_some_blocks():
    ex = explain(load_example("paper-4-wheel"), only=("c12", "c22"))
    page = check_explain_page(ex, explain_page(ex))
    assert {"sub-c12", "sub-c22"} <= set(page.ids)
    assert not {"sub-c11", "sub-m11", "sub-b22"} & set(page.ids)


# -- the command line ------------------------------------------------------------------------


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    from ridecomfort import cli

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(argv)
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def test_cli_html(tmp_path, default_walk, default_page):
    target = tmp_path / "induction.html"
    code, out, _ = run_cli(["induction", "--format", "html", "-o", str(target)])
    assert code == 0 and out == ""
    assert target.read_text(encoding="utf-8") == default_page
    code, out, _ = run_cli(["explain", "--example", "half-car", "--format", "html"])
    assert code == 0
    check_explain_page(explain(load_example("half-car")), out)
    code, _, err = run_cli(["explain", "--example", "car", "--format", "html", "-o",
                            str(tmp_path / "no" / "such" / "dir.html")])
    assert code == 2 and "-o/--output: cannot write" in err and "Traceback" not in err
    code, _, _ = run_cli(["explain", "--example", "car", "-o", str(tmp_path / "car.txt")])
    assert code == 0 and "Block layout" in (tmp_path / "car.txt").read_text(encoding="utf-8")


# -- the README's screenshot ---------------------------------------------------------------------


def png_chunks(data: bytes) -> list[tuple[bytes, bytes]]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    out, k = [], 8
    while k < len(data):
        (length,) = struct.unpack(">I", data[k:k + 4])
        kind, body = data[k + 4:k + 8], data[k + 8:k + 8 + length]
        (crc,) = struct.unpack(">I", data[k + 8 + length:k + 12 + length])
        assert zlib.crc32(kind + body) == crc, f"bad CRC in chunk {kind!r}"
        out.append((kind, body))
        k += 12 + length
    return out


def png_with_text(data: bytes, key: str, value: str) -> bytes:
    chunks = [c for c in png_chunks(data) if not (c[0] == b"tEXt" and c[1].startswith(
        key.encode() + b"\0"))]
    body = key.encode("latin-1") + b"\0" + value.encode("latin-1")
    text = [(b"tEXt", body)]
    out = [data[:8]]
    for kind, chunk in [*chunks[:-1], *text, chunks[-1]]:
        out.append(struct.pack(">I", len(chunk)) + kind + chunk
                   + struct.pack(">I", zlib.crc32(kind + chunk)))
    return b"".join(out)


def png_text(data: bytes) -> dict[str, str]:
    return dict(body.decode("latin-1").split("\0", 1) for kind, body in png_chunks(data)
                if kind == b"tEXt")


def page_digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def test_docs_pages_are_current(default_page, beyond_page, explained):
    """The pages the tutorial links are those the program makes now."""
    assert (DOCS / "induction.html").read_text(encoding="utf-8") == default_page, UPDATE
    assert (DOCS / "induction-beyond.html").read_text(encoding="utf-8") == beyond_page, UPDATE
    tutorial = (DOCS / "tutorial.md").read_text(encoding="utf-8")
    assert "](induction.html)" in tutorial and "](induction-beyond.html)" in tutorial
    for name in EXPLAINED:
        page = explain_page(explained[name])
        assert (DOCS / f"{name}.html").read_text(encoding="utf-8") == page, UPDATE
        assert f"]({name}.html)" in tutorial


def test_readme_screenshot_is_current(default_page):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert f"]({SCREENSHOT.relative_to(ROOT).as_posix()})" in readme
    meta = png_text(SCREENSHOT.read_bytes())
    assert meta.get(SCREENSHOT_KEY) == page_digest(default_page), UPDATE + " (needs chromium)"


# -- the browser ------------------------------------------------------------------------------


class Browser:
    """Headless chromium driven through the DevTools protocol on a pipe.

    ``--remote-debugging-pipe`` reads commands from fd 3 and writes answers to fd 4, each
    a JSON message ending in NUL; bash puts the pipes there (dash's redirections take
    one-digit fds only).
    """

    FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync")

    def __init__(self, *, width: int = 1280, height: int = 900):
        self.profile = tempfile.mkdtemp(prefix="ridecomfort-chromium-")
        to_browser, self._cmd = os.pipe()
        self._res, from_browser = os.pipe()
        self.proc = subprocess.Popen(
            ["bash", "-c", f'exec "$0" "$@" 3<&{to_browser} 4>&{from_browser}', CHROMIUM,
             *self.FLAGS, f"--user-data-dir={self.profile}", "--remote-debugging-pipe",
             f"--window-size={width},{height}", "--hide-scrollbars", "about:blank"],
            pass_fds=(to_browser, from_browser), stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(to_browser)
        os.close(from_browser)
        self._buf = b""
        self._id = 0
        self.events: list[dict] = []
        target = next(t for t in self.call("Target.getTargets")["targetInfos"]
                      if t["type"] == "page")
        self.session = self.call("Target.attachToTarget", targetId=target["targetId"],
                                 flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Network"):
            self.page(f"{domain}.enable")
        self.page("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=False)

    def _message(self, timeout: float) -> dict:
        end = time.monotonic() + timeout
        while b"\0" not in self._buf:
            left = end - time.monotonic()
            if left <= 0 or not select.select([self._res], [], [], left)[0]:
                raise TimeoutError("chromium did not answer")
            chunk = os.read(self._res, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the pipe")
            self._buf += chunk
        raw, _, self._buf = self._buf.partition(b"\0")
        return json.loads(raw)

    def call(self, method: str, session: str | None = None, timeout: float = 10.0, **params):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params}
        if session:
            msg["sessionId"] = session
        os.write(self._cmd, json.dumps(msg).encode() + b"\0")
        while True:
            m = self._message(timeout)
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m["result"]
            self.events.append(m)

    def page(self, method: str, **params):
        return self.call(method, self.session, **params)

    def wait_event(self, method: str, timeout: float = 10.0) -> dict:
        for k, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(k)
        end = time.monotonic() + timeout
        while True:
            m = self._message(max(end - time.monotonic(), 0.01))
            if m.get("method") == method:
                return m
            self.events.append(m)

    def open(self, url: str) -> None:
        self.events.clear()
        self.page("Page.navigate", url=url)
        self.wait_event("Page.loadEventFired")

    def js(self, expression: str):
        r = self.page("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def key(self, key: str, code: int) -> None:
        for kind in ("rawKeyDown", "keyUp"):
            self.page("Input.dispatchKeyEvent", type=kind, key=key, code=key,
                      windowsVirtualKeyCode=code, nativeVirtualKeyCode=code)

    def hover(self, x: float, y: float) -> None:
        self.page("Input.dispatchMouseEvent", type="mouseMoved", x=x, y=y)

    def screenshot(self, clip: dict | None = None) -> bytes:
        params = {"format": "png"}
        if clip:
            params["clip"] = {**clip, "scale": 1}
        return base64.b64decode(self.page("Page.captureScreenshot", **params)["data"])

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.call("Browser.close", timeout=3)
        try:
            self.proc.wait(5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(5)
        os.close(self._cmd)
        os.close(self._res)
        shutil.rmtree(self.profile, ignore_errors=True)


@pytest.fixture(scope="module")
def browser():
    require_browser()
    b = Browser()
    yield b
    b.close()


@pytest.fixture(scope="module")
def pages(tmp_path_factory, default_page, beyond_page, explained):
    folder = tmp_path_factory.mktemp("pages")
    out = {"induction": folder / "induction.html", "truck": folder / "truck.html",
           "beyond": folder / "induction-beyond.html", "cab": folder / "truck-cab.html"}
    out["induction"].write_text(default_page, encoding="utf-8")
    out["truck"].write_text(explain_page(explained["truck-8-wheel"]), encoding="utf-8")
    out["beyond"].write_text(beyond_page, encoding="utf-8")
    out["cab"].write_text(explain_page(explained["truck-cab"]), encoding="utf-8")
    return out


def pixels(png: bytes):
    import matplotlib.image

    return (matplotlib.image.imread(io.BytesIO(png), format="png")[..., :3] * 255).round()


def share_of(img, rect: dict, rgb: tuple[int, int, int], tol: float = 6.0) -> float:
    """Share of the pixels inside `rect` (CSS px) within `tol` of the colour `rgb`."""
    x0, y0 = int(rect["x"]) + 3, int(rect["y"]) + 3
    x1, y1 = int(rect["x"] + rect["width"]) - 3, int(rect["y"] + rect["height"]) - 3
    area = img[y0:y1, x0:x1].reshape(-1, 3)
    assert len(area), rect
    return float(((abs(area - rgb)).max(axis=1) <= tol).mean())


def cell_rect(b: Browser, grid: str, k: int, *, scroll: bool = True) -> dict:
    """The rectangle of entry `k` (row-major) of grid `grid`, scrolled into view first."""
    if scroll:
        b.js(f"document.querySelectorAll('#{grid} .c')[{k}].scrollIntoView({{block: 'center'}})")
    return b.js(f"(function(){{var r=document.querySelectorAll('#{grid} .c')[{k}]"
                ".getBoundingClientRect();return {x:r.left,y:r.top,width:r.width,"
                "height:r.height};})()")


def rect(b: Browser, selector: str) -> dict:
    r = b.js(f"(function(){{var e=document.querySelector({json.dumps(selector)});"
             "if(!e){return null;}var r=e.getBoundingClientRect();"
             "return {x:r.left,y:r.top,width:r.width,height:r.height};})()")
    assert r is not None, f"nothing matches {selector}"
    return r


NEW_BG = (0xc6, 0xdb, 0xef)      # --new-bg, the hatch of a new block
NEW = (0x21, 0x66, 0xac)         # --new, a new member
GROW_BG = (0xfd, 0xe3, 0xc8)     # --grow-bg, a block that gains members


def requests(b: Browser) -> list[str]:
    return [e["params"]["request"]["url"] for e in b.events
            if e.get("method") == "Network.requestWillBeSent"]


def errors(b: Browser) -> list:
    return [e for e in b.events if e.get("method") in ("Runtime.exceptionThrown",)
            or (e.get("method") == "Runtime.consoleAPICalled"
                and e["params"].get("type") == "error")]


def test_induction_page_in_the_browser(browser, pages, default_walk):
    b = browser
    url = pages["induction"].as_uri()
    b.open(url + "#step=4")
    assert requests(b) == [url + "#step=4"] or all(u.startswith("file:") for u in requests(b))
    assert not errors(b)
    state = b.js("[location.hash, Array.prototype.map.call(document.querySelectorAll("
                 "'section.step'), function(s){return s.hidden;}), "
                 "document.querySelector('a.tab[aria-selected=true]').id]")
    assert state == ["#step=4", [True, True, True, False, True, True], "tab-4"]
    # the screenshot: not blank, and the new wheel blocks hatched blue where the grid has them
    png = b.screenshot()
    img = pixels(png)
    flat = img.reshape(-1, 3)
    assert len({tuple(p) for p in flat[::7]}) > 50
    assert (flat.min(axis=1) < 250).mean() > 0.05
    b.js("document.getElementById('s4-C').scrollIntoView()")
    img = pixels(b.screenshot())
    new_block = rect(b, "#s4-C .blk[data-block=c33]")
    assert share_of(img, new_block, NEW_BG) + share_of(img, new_block, NEW) > 0.3
    zero_block = rect(b, "#s4-C .blk[data-block=c13]")
    assert share_of(img, zero_block, NEW_BG) < 0.01 and share_of(img, zero_block, NEW) < 0.01
    member = rect(b, "#s4-C .blk[data-block=c22]")
    assert share_of(img, member, NEW_BG) < 0.01
    # the keyboard: arrows, Home and End on the tabs; Tab leaves the tab list
    b.js("document.getElementById('tab-4').focus()")
    b.key("ArrowRight", 39)
    assert b.js("[document.activeElement.id, location.hash, "
                "document.getElementById('step-5').hidden, "
                "document.getElementById('step-4').hidden]") == ["tab-5", "#step=5", False, True]
    b.key("End", 35)
    assert b.js("document.activeElement.id") == "tab-6"
    b.key("Home", 36)
    assert b.js("[document.activeElement.id, location.hash]") == ["tab-1", "#step=1"]
    b.key("ArrowLeft", 37)
    assert b.js("document.activeElement.id") == "tab-1"
    focus = b.js("(function(){var s=getComputedStyle(document.activeElement);"
                 "return [s.outlineStyle, s.outlineWidth];})()")
    assert focus == ["solid", "3px"]
    b.key("Tab", 9)
    assert b.js("document.activeElement.id") == "all-steps"
    # a link into another step (the claims table) selects that step and shows the target
    b.js("location.hash = '#s2-claim-sizes'")
    time.sleep(0.05)
    seen = b.js("(function(){var r=document.getElementById('s2-claim-sizes')"
                ".getBoundingClientRect();return [location.hash, r.height > 0, r.top >= 0, "
                "r.top < innerHeight];})()")
    assert seen == ["#step=2", True, True, True]
    # a grid: the arrow keys move from entry to entry, the details follow the focus
    b.js("location.hash = '#step=6'")
    time.sleep(0.05)
    index = "Array.prototype.indexOf.call(document.querySelectorAll('#s6-C .c'), " \
        "document.activeElement)"
    b.js("document.querySelectorAll('#s6-C .c')[14].focus()")
    assert b.js(index) == 14
    b.key("ArrowDown", 40)
    assert b.js(index) == 14 + 13
    b.key("ArrowRight", 39)
    assert b.js(index) == 14 + 13 + 1
    b.key("Home", 36)
    assert b.js(index) == 26
    b.key("ArrowLeft", 37)
    assert b.js(index) == 26    # the edge of the grid
    b.key("ArrowUp", 38)
    b.key("ArrowUp", 38)
    assert b.js(index) == 0
    assert b.js("document.activeElement.getAttribute('aria-label')") == "C[a1.z, a1.z], " \
        "block [c11]: member"
    b.key("ArrowRight", 39)
    assert b.js("document.activeElement.getAttribute('aria-label')") == "C[a1.z, a2.z] = 0"
    shown = b.js("[document.getElementById('inspector').hidden, "
                 "document.getElementById('inspector').innerText]")
    assert shown[0] is False and "C[" in shown[1]
    # the mouse: point at a new member of axle 4 and read its formula and element
    s6 = default_walk.steps[5]
    w, z = s6.derived.dof.index("w4L.z"), s6.derived.dof.index("body.z")
    b.key("Escape", 27)
    cell = cell_rect(b, "s6-C", w * 13 + z)
    b.hover(cell["x"] + cell["width"] / 2, cell["y"] + cell["height"] / 2)
    text = b.js("document.getElementById('inspector').innerText")
    assert "C[w4L.z, body.z]" in text and "suspension spring c4 of axle 4" in text
    assert "new member" in text
    assert not errors(b)


def test_explain_page_in_the_browser(browser, pages, explained):
    b = browser
    url = pages["truck"].as_uri()
    b.open(url)
    assert all(u.startswith("file:") for u in requests(b)) and not errors(b)
    b.js("document.getElementById('grid-C').scrollIntoView()")
    img = pixels(b.screenshot())
    flat = img.reshape(-1, 3)
    assert len({tuple(p) for p in flat[::7]}) > 30
    grey = (0xec, 0xec, 0xec)    # a block with members
    assert share_of(img, rect(b, "#grid-C .blk[data-block=c22]"), grey) > 0.3
    assert share_of(img, rect(b, "#grid-C .blk[data-block=c13]"), grey) < 0.01
    ex = explained["truck-8-wheel"]
    counts = b.js("[document.querySelectorAll('#x-C .c.e-agree').length, "
                  "document.querySelectorAll('#x-C .c').length]")
    assert counts == [ex.n_dof ** 2, ex.n_dof ** 2]
    b.js("document.querySelector('#grid-C a.c').focus()")
    b.key("ArrowRight", 39)
    label = b.js("document.activeElement.getAttribute('aria-label')")
    assert label.startswith("C[")
    assert b.js("document.getElementById('inspector').hidden") is False


def test_pages_beyond_the_paper_in_the_browser(browser, pages):
    """The walk with the new elements and the cab's explain page open offline, without errors;
    the bar's step is selected and its [c33] drawn as gaining members."""
    b = browser
    url = pages["beyond"].as_uri()
    b.open(url + "#step=4")
    assert all(u.startswith("file:") for u in requests(b)) and not errors(b)
    assert b.js("document.querySelector('a.tab[aria-selected=true]').id") == "tab-4"
    b.js("document.getElementById('s4-C').scrollIntoView()")
    img = pixels(b.screenshot())
    assert share_of(img, rect(b, "#s4-C .blk[data-block=c33]"), GROW_BG) > 0.05
    b.open(pages["cab"].as_uri())
    assert all(u.startswith("file:") for u in requests(b)) and not errors(b)
    assert b.js("document.querySelectorAll('#x-C .c.e-agree').length") == 11 ** 2


def test_dump_dom_after_a_fragment(pages, tmp_path):
    """``--dump-dom`` of ``#step=3``: the script selected step 3 on load."""
    require_browser()
    out = subprocess.run(
        [CHROMIUM, *Browser.FLAGS, f"--user-data-dir={tmp_path / 'profile'}", "--dump-dom",
         pages["induction"].as_uri() + "#step=3"],
        capture_output=True, text=True, timeout=60, check=True).stdout
    page = Page(out)
    steps = page.find("section", "step")
    assert [("hidden" in s.attrs) for s in steps] == [True, True, False, True, True, True]
    assert page.by_id["tab-3"].attrs["aria-selected"] == "true"
    assert page.by_id["tab-2"].attrs["aria-selected"] == "false"
    assert page.by_id["tab-3"].attrs.get("role") == "tab"
    assert "js" in page.elements[0].classes


def test_pages_without_the_script(browser, pages):
    """Scripts disabled: every step is shown, one after the other, its grids drawn."""
    b = browser
    b.page("Emulation.setScriptExecutionDisabled", value=True)
    try:
        b.open(pages["induction"].as_uri() + "#step=3")
        root = b.page("DOM.getDocument")["root"]["nodeId"]
        page = Page(b.page("DOM.getOuterHTML", nodeId=root)["outerHTML"])
        assert "js" not in page.elements[0].classes
        assert len(page.find("section", "step")) == 6
        assert not [s for s in page.find("section", "step") if "hidden" in s.attrs]
        assert "hidden" in page.by_id["all-steps"].attrs
        assert "hidden" in page.by_id["inspector"].attrs
        shown = b.page("DOM.getBoxModel", nodeId=b.page(
            "DOM.querySelector", nodeId=root, selector="#step-1 .blk[data-block=c22]")["nodeId"])
        assert shown["model"]["width"] > 50     # step 1 is laid out, not display: none
    finally:
        b.page("Emulation.setScriptExecutionDisabled", value=False)


# -- making the pages and the README's screenshot ------------------------------------------


def update_docs() -> list[Path]:
    """Write the docs/ pages (the induction walks, the explained examples) and, with chromium,
    the screenshot."""
    text = induction_page(walk())
    pages = {DOCS / "induction.html": text,
             DOCS / "induction-beyond.html": induction_page(walk(**BEYOND))}
    pages |= {DOCS / f"{name}.html": explain_page(explain(load_example(name)))
              for name in EXPLAINED}
    for path, page in pages.items():
        path.write_text(page, encoding="utf-8")
    if CHROMIUM is None:
        sys.exit("chromium is not installed (bash .ci/install-browser): the pages are written, "
                 "the screenshot is not")
    return [*pages, update_screenshot(DOCS / "induction.html", text)]


def update_screenshot(path: Path, text: str) -> Path:
    """docs/teaching-induction.png: the default walk's page at step 6, a new member shown."""
    report_step = walk().steps[5]
    b = Browser(width=1280, height=860)
    try:
        b.open(path.as_uri() + "#step=6")
        b.js("window.scrollTo(0, document.getElementById('step-6').offsetTop - 8)")
        w = report_step.derived.dof.index("w4L.z")
        z = report_step.derived.dof.index("body.z")
        cell = cell_rect(b, "s6-C", w * len(report_step.derived.dof) + z, scroll=False)
        b.hover(cell["x"] + cell["width"] / 2, cell["y"] + cell["height"] / 2)
        png = b.screenshot()
    finally:
        b.close()
    SCREENSHOT.write_bytes(png_with_text(png, SCREENSHOT_KEY, page_digest(text)))
    return SCREENSHOT


if __name__ == "__main__":
    if sys.argv[1:] != ["--update"]:
        sys.exit("usage: python tests/test_teaching_html.py --update")
    for written in update_docs():
        print(f"wrote {written.relative_to(ROOT)}")
