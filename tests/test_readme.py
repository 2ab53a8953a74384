"""The README cannot drift from the program.

- Every ``$ ridecomfort ...`` session runs, by the mechanism of
  ``tests/clidoc.py`` (shared with docs/tutorial.md): its output is compared
  exactly, a line ``...`` standing for lines left out and nothing else
  elided; files the README shows (``file=NAME``) are there, files it shows
  as written (``output=PATH``) must hold what it shows.
- The usage lines are those of ``--help`` (they are sessions too), one per
  command; the table of commands says which take a vehicle, as the parsers do.
- The vehicle file shown runs as written; the pytest file shown passes under
  pytest; the Python examples are doctests.
- The Quickstart has exactly two commands, and what to do next follows it.

After a deliberate change of an output: ``python tests/clidoc.py --update
README.md`` and review the diff.
"""

from __future__ import annotations

import doctest
import re
import subprocess
import sys
from pathlib import Path

import pytest
from clidoc import (
    ELIDED,
    blocks,
    console_blocks,
    difference,
    expected_status,
    files,
    matches,
    outputs,
    regenerate,
    run_block,
    session,
)

from ridecomfort.cli import COMMANDS, build_parser

README = Path(__file__).resolve().parents[1] / "README.md"
TEXT = README.read_text(encoding="utf-8")
CONSOLE = console_blocks(TEXT)
FILES = files(TEXT)


def _section(title: str) -> str:
    start = TEXT.index(f"\n## {title}\n")
    end = TEXT.find("\n## ", start + 4)
    return TEXT[start:end if end >= 0 else len(TEXT)]


# -- every session runs ------------------------------------------------------------------------


@pytest.mark.parametrize("lineno, cmds", CONSOLE, ids=[f"line{n}" for n, _ in CONSOLE])
def test_console_block(lineno, cmds):
    runs, _ = run_block([c for c, _ in cmds], FILES)
    for (line, want), result in zip(cmds, runs, strict=True):
        where = f"README.md line {lineno}: {line}"
        assert result.status == expected_status(want), \
            f"{where} exited {result.status}\n{result.stdout}{result.stderr}"
        assert matches(want, result.shown), difference(want, result.shown, where)


OUTPUTS = outputs(TEXT)


@pytest.mark.parametrize("lineno, name, want, cmds", OUTPUTS,
                         ids=[f"line{n}:{name}" for n, name, _, _ in OUTPUTS])
def test_a_file_shown_as_written_is_what_the_command_writes(lineno, name, want, cmds):
    assert ELIDED not in want
    _, written = run_block(cmds, FILES, read=(name,))
    assert written[name] == want, difference(want, written[name], f"README.md line {lineno}")


def test_no_command_is_shown_outside_a_session():
    inside = {lineno for lineno, _, _ in session(TEXT)}
    shown = {i for i, line in enumerate(TEXT.split("\n"), start=1)
             if re.match(r"\s*\$ ridecomfort\b", line)}
    assert shown - inside == set(), "a '$ ridecomfort' line outside a ```console block"
    assert len(inside) >= 25


# -- the usage lines and the table of commands ---------------------------------------------------


def test_each_command_shows_its_usage_from_help():
    helps = {cmd.split()[1]: want for _, cmd, want in session(TEXT)
             if cmd.endswith(" --help") and len(cmd.split()) == 3}
    assert sorted(helps) == sorted(COMMANDS)
    for name, want in helps.items():
        assert want[0].startswith(f"usage: ridecomfort {name} ") and want[-1] == ELIDED, name


def test_every_command_is_documented_and_registered():
    build_parser()  # every registered module imports and registers
    for name in COMMANDS:
        assert f"### `ridecomfort {name}`" in TEXT or f"`{name}`" in _section("Commands"), name
    used = {cmd.split()[1] for _, cmd, _ in session(TEXT)}
    assert used <= set(COMMANDS)


def _subparsers():
    parser = build_parser()
    action = next(a for a in parser._actions if a.dest == "command")
    return action.choices


def test_the_table_of_commands_says_which_take_a_vehicle():
    table = _section("Commands").split("| command | gives | the vehicle |", 1)[1]
    rows = re.findall(r"^\| `(\w+)` \| [^|]+ \| ([^|]+) \|$", table.split("\n\n", 1)[0],
                      flags=re.M)
    assert [name for name, _ in rows] == list(COMMANDS)
    for name, vehicle in rows:
        dests = {a.dest for a in _subparsers()[name]._actions}
        takes = {"file", "example"} <= dests
        assert (vehicle.strip() == "`FILE` or `--example NAME`") is takes, name
        if not takes:
            assert vehicle.startswith("none"), name


# -- the files it shows --------------------------------------------------------------------------


def test_the_vehicle_file_runs_as_written_and_shows_every_key():
    from ridecomfort import crosscheck, loads
    from ridecomfort.model.schema import TABLES

    (shown,) = [b for b in blocks(_section("The vehicle file")) if b.kind == "toml"
                and b.attrs.get("file") == "my-van.toml"]
    text = "\n".join(shown.lines)
    vehicle = loads(text)
    assert vehicle.spatial and vehicle.unsprung and len(vehicle.added_masses) == 3
    assert crosscheck(vehicle).agree
    keys = set(re.findall(r"^#? ?(\w+) = ", text, flags=re.M))
    assert {k.name for keys_ in TABLES.values() for k in keys_} - {"mount"} <= keys


def _pytest_example(tmp_path: Path) -> tuple[Path, list[str]]:
    (example,) = [b for b in blocks(_section("For other projects' test suites"))
                  if b.kind == "python" and "file" in b.attrs]
    path = tmp_path / example.attrs["file"]
    path.write_text("\n".join(example.lines) + "\n", encoding="utf-8")
    tests = re.findall(r"^def (test_\w+)", path.read_text(), flags=re.M)
    assert len(tests) >= 2
    return path, tests


class _Passed:
    """A pytest plugin that notes the tests that pass."""

    def __init__(self):
        self.names: list[str] = []

    def pytest_runtest_logreport(self, report):
        if report.when == "call" and report.passed:
            self.names.append(report.nodeid.rsplit("::", 1)[1])


def test_the_pytest_example_passes_under_pytest(tmp_path):
    """In this process, under the suite's hypothesis profile."""
    path, tests = _pytest_example(tmp_path)
    passed = _Passed()
    code = pytest.main(["-q", "-p", "no:cacheprovider", "--import-mode=importlib",
                        "--rootdir", str(tmp_path), str(path)], plugins=[passed])
    assert code == 0 and passed.names == tests


@pytest.mark.slow
def test_the_pytest_example_passes_under_pytest_as_a_user_runs_it(tmp_path):
    """In a fresh interpreter with hypothesis's defaults (100 examples, a deadline)."""
    path, tests = _pytest_example(tmp_path)
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "--rootdir", str(tmp_path), str(path)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"{len(tests)} passed" in done.stdout


def test_readme_doctests():
    result = doctest.testfile(str(README), module_relative=False,
                              optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 20 and result.failed == 0


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces made '-'."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_every_link_within_the_readme_has_its_heading():
    anchors = {_slug(h) for h in re.findall(r"^#+ (.*)$", TEXT, flags=re.M)}
    links = set(re.findall(r"\]\(#([^)]+)\)", TEXT))
    assert links and links - anchors == set()


# -- the Quickstart ------------------------------------------------------------------------------


def test_quickstart_has_exactly_two_commands_and_what_next_follows():
    quick = _section("Quickstart")
    commands = [line for b in blocks(quick) if b.kind == "sh" for line in b.lines if line.strip()]
    assert len(commands) == 2
    assert commands[0].startswith("python3 -m venv") and commands[0].endswith("ridecomfort summary")
    assert "'.[test]'" in commands[1] and commands[1].endswith("pytest -q")
    shown = [b for b in blocks(quick) if b.kind == "console"]
    assert [b.lines[0] for b in shown] == ["$ ridecomfort summary"]  # its output, run above
    after = TEXT.split("\n## Quickstart\n", 1)[1].split("\n## ")[1]
    assert after.startswith("What next\n") and len(after.splitlines()) < 30


# -- the mechanism itself ------------------------------------------------------------------------


@pytest.mark.parametrize("want, got, same", [
    (["a", "b"], ["a", "b  ", ""], True),
    (["a", "b"], ["a", "c"], False),
    (["a", "..."], ["a", "x", "y"], True),
    (["a", "..."], ["a"], False),                  # '...' stands for at least one line
    (["...", "z"], ["x", "z"], True),
    (["...", "z"], ["x", "z", "w"], False),        # the end is anchored
    (["a", "...", "m", "...", "z"], ["a", "b", "m", "n", "z"], True),
    (["a", "...", "m", "...", "z"], ["a", "m", "n", "z"], False),
    (["a", "...", "m", "...", "z"], ["a", "b", "n", "z"], False),
    (["a ... b"], ["a x b"], False),              # only a whole line '...' elides
    (["  ..."], ["  x"], False),
])
def test_elision_marks_whole_lines_only(want, got, same):
    assert matches(want, got) is same


def test_the_exit_status_is_the_one_the_output_shows():
    assert expected_status(["AGREE"]) == 0
    assert expected_status(["", "DISAGREE", ""]) == 1
    assert expected_status(["ridecomfort: error: axle[1].tire: must be > 0, got -3.0"]) == 2
    assert expected_status(["ridecomfort check: error: argument --family: ..."]) == 2


def test_regenerating_keeps_the_elisions_where_they_still_fit():
    assert regenerate(["a", "...", "z"], ["a", "b", "c", "z"]) == ["a", "...", "z"]
    assert regenerate(["a", "...", "z"], ["A", "b", "c", "Z"]) == ["A", "...", "Z"]
    assert regenerate(["a", "...", "m", "...", "z"], ["a", "b", "m2", "n", "z"]) == \
        ["a", "...", "m2", "...", "z"]
    assert regenerate(["a", "b"], ["c"]) == ["c"]
