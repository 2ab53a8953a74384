"""Documents that run: the shell sessions of README.md and docs/tutorial.md, as tests.

One mechanism for both documents (``tests/test_readme.py``,
``tests/test_tutorial.py``):

- A fenced block whose info string starts with ``console`` is a terminal
  session: each ``$ ridecomfort ...`` line is run through
  :func:`ridecomfort.cli.main` (no shell), and what it prints, standard output
  then standard error as a terminal shows them, must equal the lines under it
  exactly, up to trailing spaces and trailing blank lines.
- The only thing a document may leave out is whole lines, and it says where:
  a line that is exactly ``...`` (:data:`ELIDED`) stands for one or more
  lines of output left out.  Nothing else is elided or normalised, so an
  output that holds a time or another number that changes from run to run
  cannot be shown in full.
- The exit status must be the one the output shows: 2 when it ends with
  ``ridecomfort: error: ...`` (bad input), 1 when it ends with ``DISAGREE``
  or ``FAIL`` (a failed check), else 0.
- The commands of a block run in order in one fresh temporary directory, so
  a command may read what an earlier one of its block wrote (``-o``); before
  them, every block of the document whose info string names a file
  (````` ```toml file=car.toml `````) is written there, so ``ridecomfort
  check car.toml`` runs on the file the document shows.
- A block whose info string names an output (````` ```csv output=hc/C.csv `````)
  shows a file the console block before it writes: the file must hold
  exactly the lines shown (no ``...``).
- ``COLUMNS`` is fixed at :data:`COLUMNS` while a command runs, so argparse's
  usage lines (``$ ridecomfort matrices --help``) wrap the same everywhere.

After a deliberate change of an output, regenerate the documents with
``python tests/clidoc.py --update README.md docs/tutorial.md`` and review the
diff: a block that still matches is left as it is; in one that does not, the
lines around each ``...`` are taken again from the new output at the place
that matches best.  ``pycon`` blocks (doctests with one namespace per
document) are regenerated too.
"""

from __future__ import annotations

import contextlib
import difflib
import io
import os
import re
import shlex
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

#: A line of a document's output that stands for lines left out.
ELIDED = "..."
#: The terminal width argparse formats usage lines for while a command runs.
COLUMNS = 100


@dataclass(frozen=True)
class Block:
    """One fenced block of a Markdown document.

    Attributes
    ----------
    kind : str
        The first word of the info string (``console``, ``pycon``, ``toml``, ...).
    attrs : dict of str to str
        The ``key=value`` words after it (``file=car.toml``).
    lineno : int
        1-based line of the block's first content line.
    lines : list of str
        The content, without the fences.
    """

    kind: str
    attrs: dict = field(default_factory=dict)
    lineno: int = 0
    lines: list = field(default_factory=list)


_FENCE = re.compile(r"^(\s*)(`{3,})(.*)$")


def blocks(text: str) -> list[Block]:
    """Every fenced block of `text`, in order (also indented ones, inside lists)."""
    out = []
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        i += 1
        if not m:
            continue
        indent, ticks, info = m.groups()
        words = info.split()
        start = i
        while i < len(lines) and lines[i].strip() != ticks:
            i += 1
        body = [line[len(indent):] if line.startswith(indent) else line
                for line in lines[start:i]]
        attrs = dict(w.split("=", 1) for w in words[1:] if "=" in w)
        out.append(Block(words[0] if words else "", attrs, start + 1, body))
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


def session(text: str) -> list[tuple[int, str, list[str]]]:
    """(line number, command, expected lines) of every command of every console block."""
    out = []
    for b in blocks(text):
        if b.kind != "console":
            continue
        for k, (cmd, want) in enumerate(commands(b.lines)):
            out.append((b.lineno + _offset(b.lines, k), cmd, want))
    return out


def _offset(lines: list[str], k: int) -> int:
    return [i for i, line in enumerate(lines) if line.startswith("$ ")][k]


def console_blocks(text: str) -> list[tuple[int, list[tuple[str, list[str]]]]]:
    """(line number, commands) of each console block: the unit that shares a directory."""
    return [(b.lineno, commands(b.lines)) for b in blocks(text) if b.kind == "console"]


def files(text: str) -> dict[str, str]:
    """The blocks that name a file (``file=NAME``): name -> content."""
    out = {}
    for b in blocks(text):
        name = b.attrs.get("file")
        if name:
            if name in out or "/" in name or name.startswith("."):
                raise ValueError(f"line {b.lineno}: file block {name!r} given twice or not a "
                                 "plain file name")
            out[name] = "\n".join(b.lines) + "\n"
    return out


# -- running ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Run:
    """What one command did: its exit status and what it printed."""

    status: int
    stdout: str
    stderr: str

    @property
    def shown(self) -> list[str]:
        """The lines a terminal shows: standard output, then standard error."""
        return tidy((self.stdout + self.stderr).split("\n"))


def run_command(line: str) -> Run:
    """Run ``ridecomfort ARGS`` through the real ``main()`` in the current directory."""
    from ridecomfort.cli import main

    argv = shlex.split(line)
    if argv[0] != "ridecomfort":
        raise ValueError(f"not a ridecomfort command: {line!r}")
    out, err = io.StringIO(), io.StringIO()
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(COLUMNS)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(argv[1:])
            except SystemExit as exc:  # --help, and argparse's usage errors
                status = exc.code if isinstance(exc.code, int) else 2
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    return Run(status, out.getvalue(), err.getvalue())


def run_block(cmds: list[str], text_files: dict[str, str], *,
              read: tuple[str, ...] = ()) -> tuple[list[Run], dict[str, list[str]]]:
    """Run the commands of one block, in order, in a fresh directory holding `text_files`.

    Returns the runs and the lines of each file named in `read` (relative to
    that directory) as the commands left it; a file not written is an error.
    """
    with tempfile.TemporaryDirectory(prefix="ridecomfort-doc-") as tmp:
        for name, content in text_files.items():
            Path(tmp, name).write_text(content, encoding="utf-8")
        with contextlib.chdir(tmp):
            runs = [run_command(c) for c in cmds]
        written = {}
        for name in read:
            path = Path(tmp, name)
            if not path.is_file():
                raise FileNotFoundError(f"{name}: not written by {'; '.join(cmds)}")
            written[name] = tidy(path.read_text(encoding="utf-8").split("\n"))
        return runs, written


def outputs(text: str) -> list[tuple[int, str, list[str], list[str]]]:
    """(line number, file, lines shown, commands of the console block before) per output block."""
    out = []
    cmds: list[str] | None = None
    for b in blocks(text):
        if b.kind == "console":
            cmds = [c for c, _ in commands(b.lines)]
        elif "output" in b.attrs:
            if cmds is None:
                raise ValueError(f"line {b.lineno}: an output block with no console block before")
            out.append((b.lineno, b.attrs["output"], b.lines, cmds))
    return out


# -- comparing -------------------------------------------------------------------------------


def tidy(lines: list[str]) -> list[str]:
    out = [line.rstrip() for line in lines]
    while out and not out[-1]:
        out.pop()
    return out


def expected_status(want: list[str]) -> int:
    """The exit status the shown output implies (module docstring)."""
    shown = [line for line in tidy(want) if line != ELIDED]
    last = shown[-1] if shown else ""
    if re.match(r"ridecomfort( \w+)?: error: ", last):
        return 2
    if last == "DISAGREE" or last.startswith("DISAGREE:"):
        return 1
    return 0


def _segments(want: list[str]) -> list[list[str]]:
    segs: list[list[str]] = [[]]
    for line in want:
        if line == ELIDED:
            segs.append([])
        else:
            segs[-1].append(line)
    return segs


def matches(want: list[str], got: list[str]) -> bool:
    """True when `got` is `want` with each ``...`` line standing for one or more lines."""
    want, got = tidy(want), tidy(got)
    segs = _segments(want)
    if len(segs) == 1:
        return want == got
    first, *middle, last = segs
    if got[:len(first)] != first:
        return False
    pos = len(first)
    for seg in middle:
        found = _find(got, seg, pos + 1)  # at least one line left out before it
        if found is None:
            return False
        pos = found + len(seg)
    return len(got) - len(last) >= pos + 1 and (not last or got[-len(last):] == last)


def _find(got: list[str], seg: list[str], start: int) -> int | None:
    for i in range(start, len(got) - len(seg) + 1):
        if got[i:i + len(seg)] == seg:
            return i
    return None


def difference(want: list[str], got: list[str], where: str) -> str:
    """A message for a mismatch: where, then a diff of the shown and the real output."""
    diff = difflib.unified_diff(tidy(want), tidy(got), "shown", "printed", lineterm="", n=2)
    return f"{where}: the output changed ('{ELIDED}' lines stand for lines left out)\n" + \
        "\n".join(diff)


# -- regenerating (by hand, never in a test run) ---------------------------------------------


def regenerate(want: list[str], got: list[str]) -> list[str]:
    """`want` made to match `got`, keeping its ``...`` where the text around them still fits.

    The lines before the first ``...`` and after the last are taken again from
    the start and the end of `got`, each segment between from the place of
    `got` it resembles most; when that does not give a match, all of `got`.
    """
    want, got = tidy(want), tidy(got)
    if matches(want, got):
        return want
    segs = _segments(want)
    if len(segs) == 1:
        return got
    first, *middle, last = segs
    tail = got[len(got) - len(last):] if last else []
    end = len(got) - len(tail)
    out = got[:len(first)]
    pos = len(first)
    for seg in middle:
        at = _best(got[:end], seg, pos + 1)
        out += [ELIDED, *got[at:at + len(seg)]]
        pos = at + len(seg)
    out += [ELIDED, *tail]
    return out if matches(out, got) else got


def _best(got: list[str], seg: list[str], start: int) -> int:
    best, score = start, -1.0
    for i in range(start, max(len(got) - len(seg), start) + 1):
        ratio = difflib.SequenceMatcher(None, seg, got[i:i + len(seg)]).ratio()
        if ratio > score:
            best, score = i, ratio
    return best


def update(path: Path) -> None:
    """Rewrite the outputs of `path`'s console and pycon blocks from the current code."""
    text = path.read_text(encoding="utf-8")
    text_files = files(text)
    lines = text.split("\n")
    namespace: dict = {"__name__": path.stem}
    out: list[str] = []
    last: list[str] = []
    i = 0
    while i < len(lines):
        out.append(lines[i])
        m = _FENCE.match(lines[i])
        i += 1
        words = m.group(3).split() if m else []
        written = [w.split("=", 1)[1] for w in words[1:] if w.startswith("output=")]
        if not m or (words[:1] not in (["console"], ["pycon"]) and not written):
            continue
        indent, ticks = m.group(1), m.group(2)
        start = i
        while lines[i].strip() != ticks:
            i += 1
        block = [line[len(indent):] for line in lines[start:i]]
        if written:
            new = run_block(last, text_files, read=(written[0],))[1][written[0]]
            out += [(indent + line).rstrip() for line in new]
        elif words[0] == "console":
            cmds = commands(block)
            last = [c for c, _ in cmds]
            runs, _ = run_block(last, text_files)
            for (cmd, want), result in zip(cmds, runs, strict=True):
                new = regenerate(want, result.shown)
                if result.status != expected_status(new):
                    print(f"{path}:{start}: {cmd}: exit status {result.status}", file=sys.stderr)
                out += [indent + f"$ {cmd}"] + [(indent + line).rstrip() for line in new]
        else:
            out += [indent + line for line in _pycon(block, namespace)]
        out.append(lines[i])
        i += 1
    path.write_text("\n".join(out), encoding="utf-8")


def _pycon(block: list[str], namespace: dict) -> list[str]:
    out = []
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
            exec(compile("\n".join(s[4:] for s in src) + "\n", "<doc>", "single"), namespace)
        out += [line or "<BLANKLINE>" for line in tidy(buf.getvalue().split("\n"))]
    return out


if __name__ == "__main__":
    if sys.argv[1:2] != ["--update"] or len(sys.argv) < 3:
        raise SystemExit("usage: python tests/clidoc.py --update FILE.md [FILE.md ...]")
    for name in sys.argv[2:]:
        update(Path(name))
