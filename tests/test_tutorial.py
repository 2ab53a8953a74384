"""docs/tutorial.md runs as a test: its Python examples and its shell commands.

``pycon`` blocks are doctests, run in order with one shared namespace
(``NORMALIZE_WHITESPACE``; no ``ELLIPSIS``: the paper's own "..." must match
literally).  ``console`` blocks run as the README's do, by the mechanism of
``tests/clidoc.py``: each ``$ ridecomfort ...`` line through
:func:`ridecomfort.cli.main`, its output compared exactly with the lines shown
under it (a line ``...`` stands for lines left out; the tutorial leaves none
out today).

After a deliberate change of an output, regenerate the file with
``python tests/clidoc.py --update docs/tutorial.md`` and review the diff.
"""

from __future__ import annotations

import doctest
from pathlib import Path

import pytest
from clidoc import blocks, console_blocks, difference, expected_status, files, matches, run_block

TUTORIAL = Path(__file__).resolve().parent.parent / "docs" / "tutorial.md"
OUR_COMMANDS = ("explain", "induction", "paper")

TEXT = TUTORIAL.read_text(encoding="utf-8")
CONSOLE = console_blocks(TEXT)


def test_the_tutorial_has_both_kinds_of_block():
    kinds = [b.kind for b in blocks(TEXT)]
    assert kinds.count("pycon") >= 5 and kinds.count("console") >= 5
    shown = " ".join(cmd for _, cmds in CONSOLE for cmd, _ in cmds)
    for name in OUR_COMMANDS:
        assert f"ridecomfort {name}" in shown


@pytest.mark.parametrize("lineno, cmds", CONSOLE, ids=[f"line{n}" for n, _ in CONSOLE])
def test_console_block(lineno, cmds):
    runs, _ = run_block([c for c, _ in cmds], files(TEXT))
    for (line, want), result in zip(cmds, runs, strict=True):
        where = f"docs/tutorial.md line {lineno}: {line}"
        assert result.status == expected_status(want), f"{where} exited {result.status}"
        assert matches(want, result.shown), difference(want, result.shown, where)


def test_pycon_blocks():
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    globs: dict = {"__name__": "tutorial"}
    examples = 0
    for block in blocks(TEXT):
        if block.kind != "pycon":
            continue
        test = parser.get_doctest("\n".join(block.lines), globs, f"tutorial.md:{block.lineno}",
                                  str(TUTORIAL), block.lineno - 1)
        examples += len(test.examples)
        runner.run(test, clear_globs=False)
        globs = test.globs  # DocTest copies its globals: carry them to the next block
    result = runner.summarize(verbose=False)
    assert examples >= 20 and result.attempted == examples
    assert result.failed == 0, "docs/tutorial.md: a Python example's output changed (above)"
