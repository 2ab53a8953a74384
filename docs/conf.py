"""Sphinx configuration of the ridecomfort reference manual.

Build (from the repository; needs the ``docs`` extra)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html
    python -m sphinx -W --keep-going -b doctest docs docs/_build/doctest

``-W`` makes every warning an error, and the manual is strict on purpose:

- ``nitpicky``: every cross-reference must resolve (``:func:`assemble```, a type
  in a signature).  References into numpy, scipy, sympy, hypothesis and
  matplotlib are let through unresolved: the build needs no network, so it
  has no intersphinx inventories of those projects.
- numpydoc validates the public docstrings (:data:`numpydoc_validation_checks`):
  no docstring, a parameter left out or one documented that the signature
  does not have, a section numpydoc cannot parse.
- :func:`_check_public_names`: every name in the ``__all__`` of a public
  module (:data:`PUBLIC`) is on a page of the API reference, and no page
  documents a name that is not public; :func:`_docstring_shown`: every
  documented object shows a docstring (a constant its ``#:`` comment), and
  every function documents its parameters.
"""

from __future__ import annotations

import importlib
import inspect
import re
import sys
from pathlib import Path

from docutils import nodes
from sphinx.transforms import SphinxTransform
from sphinx.util import logging

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import ridecomfort  # noqa: E402

project = "ridecomfort"
author = "the ridecomfort developers"
copyright = "2026, the ridecomfort developers"
release = ridecomfort.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "myst_parser",  # the README, the tutorial and the contract are Markdown files, included as is
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.doctest",
    "sphinx.ext.mathjax",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "api/generated/*.md"]
templates_path = ["_templates"]
# the teaching pages the tutorial and the README link to, copied beside the manual's pages
html_extra_path = ["induction.html", "paper-4-wheel.html"]

# -- Markdown ----------------------------------------------------------------------------------

myst_heading_anchors = 4  # the README's links to its own sections (#conventions) resolve
myst_enable_extensions = ["colon_fence", "dollarmath"]

# -- API reference -----------------------------------------------------------------------------

autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "signature"
autodoc_member_order = "bysource"
autodoc_default_options = {"exclude-members": "__init__, __new__"}
add_module_names = False

numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False  # type lines carry shapes and units: text, not references
numpydoc_attributes_as_param_list = False
# PR02 a documented parameter that the signature does not have; GL07 sections out of order;
# SS01 no summary line.  Two more checks are _docstring_shown's: an object whose page would
# show no docstring (numpydoc's GL08 also flags a method whose docstring is inherited), and
# numpydoc's PR01 (a parameter not documented) for functions (a class documents its fields
# under Attributes, a method's few parameters in its sentence)
numpydoc_validation_checks = {"PR02", "GL07", "SS01"}
numpydoc_validation_exclude = {
    r"\._[a-z]", r"\.__[a-z]+__$",
    # hypothesis strategies (@composite) are made at run time: numpydoc cannot read their source
    r"^ridecomfort\.testing\.(vehicles|vehicle_dicts|vehicle_tomls|axle_dicts|added_mass_dicts)$",
}

nitpicky = True
nitpick_ignore_regex = [
    # other projects' names: no intersphinx inventories without the network
    (r"py:.*", r"(numpy|np|npt|scipy|sympy|sp|hypothesis|matplotlib|control)(\..*)?"),
    (r"py:.*", r"(ndarray|ArrayLike|NDArray|Matrix|Expr|Symbol|Basic|SearchStrategy)"),
    # the standard library's, likewise
    (r"py:.*", r"(collections|typing|types|pathlib|os|io|enum|fractions|decimal|numbers|re)"
               r"(\..*)?"),
    # a subscripted annotation that autodoc split at its commas (tuple[str, ...])
    (r"py:class", r".*[\[\]].*"),
]

# the docstrings' examples use the names of their own module, as pytest's doctests see them;
# here they run on the API pages, with the public names
doctest_global_setup = """
import numpy as np
from lagrange import *
from ridecomfort import *
from ridecomfort.comfort import *
from ridecomfort.road import *
from ridecomfort.testing import *
"""

# -- HTML --------------------------------------------------------------------------------------

html_theme = "furo"
html_title = f"ridecomfort {release}"
html_static_path: list[str] = []
html_show_sourcelink = False


# -- Doctests in Markdown ----------------------------------------------------------------------


class MarkdownDoctests(SphinxTransform):
    """Run the ``>>>`` examples of the Markdown pages under ``-b doctest``.

    MyST turns a fenced block into a literal block; sphinx.ext.doctest runs
    doctest blocks.  A fenced block whose first line starts with ``>>>`` is
    made a doctest block, so the README's and the tutorial's Python examples
    run in the manual's doctest build as they do in their own tests.
    """

    default_priority = 200

    def apply(self, **kwargs):
        if not self.document.get("source", "").endswith(".md"):
            return
        for block in list(self.document.findall(nodes.literal_block)):
            text = block.astext()
            if text.lstrip().startswith(">>>") and block.get("language") in {
                    None, "python", "pycon", "default"}:
                block.replace_self(nodes.doctest_block(text, text))


# -- The README as pages --------------------------------------------------------------------

#: The pages the README is split into, in its order: each page starts at the README section
#: (``## title``) named here and runs to the next page's first section; the index takes what
#: comes before the first.  A section added to the README joins the page before it; a title
#: named here that the README no longer has is an error.
README_PAGES = (
    ("guide", "Quickstart"),
    ("architecture", "How the two derivations stay independent"),
    ("stability", "What is public and how it changes"),
    ("development", "Performance"),
)

_README = ROOT / "README.md"
#: Files at the repository's top that the README links to and the manual has as pages.
_PAGES_OF_FILES = {"CHANGELOG.md": "changelog.md"}


def _readme_sections(text: str) -> list[tuple[int, str]]:
    """(line index, title) of each ``## `` heading outside fenced code."""
    found, fence = [], None
    for i, line in enumerate(text.split("\n")):
        stripped = line.lstrip()
        if fence is None and stripped.startswith(("```", "~~~")):
            fence = stripped[:3]
        elif fence is not None and stripped.startswith(fence):
            fence = None
        elif fence is None and line.startswith("## "):
            found.append((i, line[3:].strip()))
    return found


def _readme_split(text: str) -> dict[str, tuple[int, int]]:
    """The line range [start, end) of the README on each page."""
    lines = text.count("\n") + 1
    sections = dict((title, i) for i, title in reversed(_readme_sections(text)))
    starts = []
    for page, title in README_PAGES:
        if title not in sections:
            raise ValueError(f"README.md has no section '## {title}' (docs/conf.py README_PAGES "
                             f"starts the page '{page}' there)")
        starts.append((page, sections[title]))
    bounds = [("index", 0), *starts, ("", lines)]
    return {page: (start, bounds[k + 1][1]) for k, (page, start) in enumerate(bounds[:-1])}


def _readme_links(text: str, page: str, split: dict[str, tuple[int, int]]) -> str:
    """Links to the README's own sections (``](#conventions)``) made links to their page."""
    from myst_parser.slugs import github_slugify

    lines = text.split("\n")
    home = {}
    for name, (start, end) in split.items():
        for line in lines[start:end]:
            if line.startswith("#") and line.lstrip("#").startswith(" "):
                home.setdefault(github_slugify(line.lstrip("#").strip()), name)

    def link(match: re.Match) -> str:
        if match.group(2):  # a file of the repository that is a page of the manual
            return f"]({_PAGES_OF_FILES.get(match.group(2), match.group(2))})"
        target = home.get(match.group(1) or "")
        if target is None or target == page:
            return match.group(0)
        return f"]({target}.md#{match.group(1)})"

    return re.sub(r"\]\(#([\w-]+)\)|\]\(([\w-]+\.md)\)", link, text)


def _include_readme_part(app, relative_path, parent_docname, content) -> None:
    """Keep the part of the README that belongs on the including page (blank lines elsewhere,
    so the line numbers of warnings stay the README's)."""
    if Path(app.srcdir, relative_path).resolve() != _README:
        return
    text = content[0]
    split = _readme_split(text)
    if parent_docname not in split:
        raise ValueError(f"docs/{parent_docname}: includes README.md but is not one of its "
                         f"pages (docs/conf.py README_PAGES)")
    start, end = split[parent_docname]
    lines = _readme_links(text, parent_docname, split).split("\n")
    content[0] = "\n".join(line if start <= i < end else "" for i, line in enumerate(lines))


# -- Docstrings: shown, and their parameters documented ----------------------------------------


def _constant_doc(app, what, name, obj, options, lines) -> None:
    """A public constant's docstring: the ``#:`` comment where it is defined.

    autodoc looks for it in the module it documents the constant under
    (``ridecomfort.comfort``), which only imports it, and shows the docstring
    of the value's type instead (``float``'s).
    """
    if what != "data":
        return
    from sphinx.pycode import ModuleAnalyzer

    module_name, _, attr = name.rpartition(".")
    for source in sorted(m for m in sys.modules if m == module_name
                         or m.startswith(module_name + ".")):
        if vars(sys.modules[source]).get(attr, _MISSING) is not obj:
            continue
        try:
            docs = ModuleAnalyzer.for_module(source).find_attr_docs()
        except Exception:  # noqa: BLE001 - a module without source
            continue
        if ("", attr) in docs:
            lines[:] = list(docs[("", attr)])
            return
    lines[:] = []


def _docstring_shown(app, what, name, obj, options, lines) -> None:
    """Warn when a documented object shows no docstring, or a function leaves a parameter out."""
    if what == "module" or name.rpartition(".")[2].startswith("_"):
        return
    if not any(line.strip() for line in lines):
        _logger.warning(f"{name} has no docstring", type="ridecomfort", subtype="docstring")
    elif what == "function":
        from numpydoc.validate import validate

        try:
            errors = validate(name)["errors"]
        except (OSError, TypeError):  # no source to read (a function made at run time)
            errors = []
        for code, message in errors:
            if code == "PR01":
                _logger.warning(f"{name}: {message}", type="ridecomfort", subtype="docstring")


# -- Every public name documented ---------------------------------------------------------------

#: The public modules: their ``__all__`` is the public API (README, "What is public").  A
#: name in two of them is documented under the first (``ridecomfort.road.Road``, also
#: ``ridecomfort.Road``).
PUBLIC = ("ridecomfort.comfort", "ridecomfort.road", "ridecomfort.design", "ridecomfort.testing",
          "ridecomfort", "lagrange")

_logger = logging.getLogger(__name__)


def _public_modules():
    for name in PUBLIC:
        try:
            yield name, importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise


def _documented(env) -> set[str]:
    names = set(env.domaindata["py"]["objects"])
    names |= set(env.domaindata["py"].get("modules", {}))
    return names


def _public_objects() -> dict[int, str]:
    """id of each public object: the public name it is documented under (the first)."""
    found: dict[int, str] = {}
    for name, module in _public_modules():
        for attr in module.__all__:
            value = getattr(module, attr)
            if inspect.ismodule(value) or inspect.isclass(value) or inspect.isroutine(value):
                found.setdefault(id(value), f"{name}.{attr}")
    return found


def _resolve_by_object(app, env, node, contnode):
    """A reference by a module path of the layout (``ridecomfort.dynamics.simulate.simulate``)
    to a public object resolves to the page of its public name (``ridecomfort.simulate``)."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    if not target.startswith(("ridecomfort.", "lagrange.")):
        return None
    value = _lookup(target)
    public = _public_objects().get(id(value)) if value is not _MISSING else None
    if public is None or public == target:
        return None
    domain = env.get_domain("py")
    return domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], public,
                               node, contnode)


_MISSING = object()


def _lookup(dotted: str):
    """The object a dotted name of ridecomfort or lagrange names (dataclass fields included),
    or ``_MISSING``."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            value = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for attr in parts[cut:]:
            fields = getattr(value, "__dataclass_fields__", {})
            if attr in fields and not hasattr(value, attr):
                value = fields[attr]
            elif hasattr(value, attr):
                value = getattr(value, attr)
            else:
                return _MISSING
        return value
    return _MISSING


def _internal_reference(app, env, node, contnode):
    """A docstring's reference to an object of the layout that exists but is not public
    (``:func:`output_map``` in ridecomfort.dynamics.statespace) stays as text, without a
    link: the manual documents the public names only.  A reference to a name that exists
    nowhere (a typo, something renamed or removed) still fails the build."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "").lstrip(".~")
    module, cls = node.get("py:module") or "", node.get("py:class") or ""
    candidates = [target]
    if module:
        candidates += [f"{module}.{cls}.{target}" if cls else "", f"{module}.{target}"]
    # the docstring's own place (autodoc: "path.py:docstring of ridecomfort.x.y.f")
    where = (node.source or "").rpartition("docstring of ")[2].split(".")
    candidates += [".".join([*where[:k], target]) for k in range(len(where), 0, -1)]
    if "<autosummary>" in (node.source or ""):  # a summary line: the docstring's place unknown
        candidates += [f"{name}.{target}" for name in list(sys.modules)
                       if name.startswith(("ridecomfort.", "lagrange."))]
    for candidate in filter(None, candidates):
        if candidate.startswith(("ridecomfort.", "lagrange.")) \
                and _lookup(candidate) is not _MISSING:
            return contnode
    return None


def _check_public_names(app, env) -> None:
    """Warn (an error under ``-W``) where the API reference and ``__all__`` disagree."""
    documented = _documented(env)
    # a name that is another public name's object (ridecomfort.Road is ridecomfort.road.Road)
    # is documented on that name's page
    canonical = _public_objects()
    public = set()
    for name, module in _public_modules():
        for attr in module.__all__:
            full = f"{name}.{attr}"
            public.add(full)
            value = getattr(module, attr)
            if canonical.get(id(value), full) != full and canonical[id(value)] in documented:
                continue
            if full not in documented:
                _logger.warning(f"public name {full} is not in the API reference "
                                f"(docs/api/*.rst)", type="ridecomfort", subtype="public")
    prefixes = tuple(f"{name}." for name, _ in _public_modules())
    for full in sorted(documented):
        owner = full.rsplit(".", 1)[0]
        if full.startswith(prefixes) and owner in PUBLIC and full not in public \
                and full not in PUBLIC:
            _logger.warning(f"the API reference documents {full}, which is not in "
                            f"{owner}.__all__", type="ridecomfort", subtype="public")


def setup(app):
    from pygments.lexers.special import TextLexer

    app.add_lexer("csv", TextLexer)  # the README's CSV files, shown as they are
    app.add_transform(MarkdownDoctests)
    app.connect("autodoc-process-docstring", _constant_doc, priority=300)
    app.connect("autodoc-process-docstring", _docstring_shown, priority=400)
    app.connect("include-read", _include_readme_part)
    app.connect("env-check-consistency", _check_public_names)
    app.connect("missing-reference", _resolve_by_object)
    app.connect("missing-reference", _internal_reference, priority=900)
    return {"parallel_read_safe": True}
