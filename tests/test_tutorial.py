"""docs/tutorial.md runs as a test: its Python examples and its shell commands.

``pycon`` blocks are doctests, run in order with one shared namespace
(``NORMALIZE_WHITESPACE``; no ``ELLIPSIS``: the paper's own "..." must match
literally).  In ``console`` blocks each ``$ ridecomfort ...`` line is run
through :func:`ridecomfort.cli.main` and its standard output must equal the
lines shown under it, up to trailing spaces; the exit status must be 0.

After a deliberate change of an output, regenerate the file with
``python tests/test_tutorial.py --update`` and review the diff.
"""

from __future__ import annotations

import contextlib
import doctest
import io
import shlex
import sys
from pathlib import Path

import pytest
from repository import ROOT

TUTORIAL = ROOT / "docs" / "tutorial.md"
OUR_COMMANDS = ("explain", "induction", "paper")


def blocks(text: str) -> list[tuple[str, int, list[str]]]:
    """(kind, line number of the first content line, lines) of each pycon/console block."""
    out = []
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        fence = lines[i].strip()
        i += 1
        if fence in ("```pycon", "```console"):
            start = i
            while lines[i].strip() != "```":
                i += 1
            out.append((fence[3:], start + 1, lines[start:i]))
            i += 1
    return out


def commands(block: list[str]) -> list[tuple[str, list[str]]]:
    """(command line, expected output lines) of a console block."""
    out: list[tuple[str, list[str]]] = []
    for line in block:
        if line.startswith("$ "):
            out.append((line[2:], []))
        elif out:
            out[-1][1].append(line)
        elif line.strip():
            raise ValueError(f"output before any command: {line!r}")
    return out


def _with_our_commands(monkeypatch=None):
    from ridecomfort import cli

    extra = tuple(c for c in OUR_COMMANDS if c not in cli.COMMANDS)
    if monkeypatch is not None:
        monkeypatch.setattr(cli, "COMMANDS", tuple(cli.COMMANDS) + extra)
    else:
        cli.COMMANDS = tuple(cli.COMMANDS) + extra
    return cli


def run_command(cli, line: str) -> tuple[int, str]:
    argv = shlex.split(line)
    assert argv[0] == "ridecomfort", line
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = cli.main(argv[1:])
    return code, buf.getvalue()


def _tidy(lines: list[str]) -> list[str]:
    out = [line.rstrip() for line in lines]
    while out and not out[-1]:
        out.pop()
    return out


TEXT = TUTORIAL.read_text(encoding="utf-8")
CONSOLE = [(lineno, cmd, want) for kind, lineno, b in blocks(TEXT) if kind == "console"
           for cmd, want in commands(b)]


def test_the_tutorial_has_both_kinds_of_block():
    kinds = [k for k, _, _ in blocks(TEXT)]
    assert kinds.count("pycon") >= 5 and kinds.count("console") >= 5
    shown = " ".join(cmd for _, cmd, _ in CONSOLE)
    for name in OUR_COMMANDS:
        assert f"ridecomfort {name}" in shown


@pytest.mark.parametrize("lineno, line, want", CONSOLE,
                         ids=[f"line{n}:{c[12:40]}" for n, c, _ in CONSOLE])
def test_console_block(monkeypatch, lineno, line, want):
    cli = _with_our_commands(monkeypatch)
    code, out = run_command(cli, line)
    assert code == 0, f"docs/tutorial.md line {lineno}: {line} exited {code}"
    got = _tidy(out.split("\n"))
    assert got == _tidy(want), f"docs/tutorial.md line {lineno}: the output of {line!r} changed"


def test_pycon_blocks():
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    globs: dict = {"__name__": "tutorial"}
    examples = 0
    for kind, lineno, block in blocks(TEXT):
        if kind != "pycon":
            continue
        test = parser.get_doctest("\n".join(block), globs, f"tutorial.md:{lineno}",
                                  str(TUTORIAL), lineno - 1)
        examples += len(test.examples)
        runner.run(test, clear_globs=False)
        globs = test.globs  # DocTest copies its globals: carry them to the next block
    result = runner.summarize(verbose=False)
    assert examples >= 20 and result.attempted == examples
    assert result.failed == 0, "docs/tutorial.md: a Python example's output changed (above)"


# -- regeneration (by hand, never in a test run) ------------------------------------------------


def update_tutorial(path: Path = TUTORIAL) -> None:
    """Rewrite the outputs in `path` from the current code."""
    cli = _with_our_commands()
    lines = path.read_text(encoding="utf-8").split("\n")
    out: list[str] = []
    namespace: dict = {"__name__": "tutorial"}
    i = 0
    while i < len(lines):
        out.append(lines[i])
        fence = lines[i].strip()
        i += 1
        if fence not in ("```pycon", "```console"):
            continue
        start = i
        while lines[i].strip() != "```":
            i += 1
        block = lines[start:i]
        if fence == "```console":
            for cmd, _ in commands(block):
                code, text = run_command(cli, cmd)
                if code != 0:
                    raise SystemExit(f"{cmd}: exit status {code}")
                out += [f"$ {cmd}", *_tidy(text.split("\n"))]
        else:
            k = 0
            while k < len(block):
                if not block[k].startswith(">>> "):
                    k += 1  # an old output line
                    continue
                src = [block[k]]
                k += 1
                while k < len(block) and block[k].startswith("... "):
                    src.append(block[k])
                    k += 1
                out += src
                buf = io.StringIO()
                with contextlib.redirect_stdout(buf):
                    exec(compile("\n".join(s[4:] for s in src) + "\n", "<tutorial>", "single"),
                         namespace)
                out += [line or "<BLANKLINE>" for line in _tidy(buf.getvalue().split("\n"))]
        out.append(lines[i])
        i += 1
    path.write_text("\n".join(out), encoding="utf-8")


if __name__ == "__main__":
    if sys.argv[1:] != ["--update"]:
        raise SystemExit("usage: python tests/test_tutorial.py --update")
    update_tutorial()
