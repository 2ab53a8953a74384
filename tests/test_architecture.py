"""The README's Architecture section names every module, and only modules that exist."""

import re

from repository import ROOT


def _section() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("## Architecture")
    return text[start:text.index("\n## ", start + 5)]


def test_every_module_is_in_the_architecture_table_and_every_row_exists():
    listed = set(re.findall(r"^\| `([\w/]+\.py)` \|", _section(), flags=re.M))
    modules = {str(p.relative_to(ROOT)) for pkg in ("ridecomfort", "lagrange")
               for p in (ROOT / pkg).rglob("*.py") if "__pycache__" not in p.parts}
    commands = {m for m in modules if m.startswith("ridecomfort/cli/")}
    inits = {m for m in modules if m.endswith("/__init__.py") and m.count("/") == 2}
    assert listed - modules == set(), "rows for modules that do not exist"
    missing = modules - listed - (commands - {"ridecomfort/cli/common.py",
                                              "ridecomfort/cli/roadspec.py",
                                              "ridecomfort/cli/__init__.py"})
    missing -= inits - {"ridecomfort/examples/__init__.py"}
    missing -= {"lagrange/__init__.py"}
    assert missing == set(), "modules the Architecture table does not list"


def test_the_layers_drawn_are_the_layers_checked():
    picture = re.search(r"```\n(.*?)```", _section(), re.S).group(1)
    drawn = [re.split(r"\s{2,}", line.strip())[0].replace(" ", "")
             for line in picture.splitlines() if line.strip() and not line.startswith("lagrange")]
    toml = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    layers = re.search(r"layers = \[(.*?)\]", toml, re.S).group(1)
    checked = ["|".join(part.rsplit(".", 1)[-1] for part in q.split(" | "))
               for q in re.findall(r'"([^"]+)"', layers)]
    assert drawn == checked
