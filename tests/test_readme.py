"""The README's examples stay true: its doctests run, its commands exist."""

from __future__ import annotations

import doctest
import re

from repository import ROOT

from ridecomfort.cli import COMMANDS, build_parser

README = ROOT / "README.md"


def test_readme_doctests():
    result = doctest.testfile(str(README), module_relative=False,
                              optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0


def test_every_command_is_documented_and_registered():
    text = README.read_text(encoding="utf-8")
    build_parser()  # every registered module imports and registers
    for name in COMMANDS:
        assert f"ridecomfort {name}" in text, name
    used = set(re.findall(r"^\$ ridecomfort (\w+)", text, flags=re.M))
    assert used <= set(COMMANDS)


def test_quickstart_has_exactly_two_commands():
    text = README.read_text(encoding="utf-8")
    quick = text.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    commands = [line.strip() for line in quick.splitlines() if line.startswith("    python3")]
    assert len(commands) == 2
    assert commands[0].endswith("ridecomfort check")
    assert "'.[test]'" in commands[1] and commands[1].endswith("pytest -q")
