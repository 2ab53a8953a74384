"""The ``ridecomfort`` command line.

Each subcommand lives in a module of this package that exposes
``register(subparsers)``; it adds its parser and sets ``run`` to a function
``run(args) -> int``.  Exit status: 0 success, 1 a failed check or a
computation that failed on valid input (one line, asking for a report), 2
bad input or usage (one line on stderr, no traceback).  Warnings (a wheel
that lifts off, an estimate that could not be made) are one line each on
stderr, ``ridecomfort: warning: ...``, and do not change the status.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import re
import sys
import warnings

from ..exceptions import ComputationError, RideComfortError

__all__ = ["main"]

#: Subcommand modules, in the order ``--help`` lists them.
COMMANDS = (
    "summary",
    "matrices",
    "check",
    "equations",
    "static",
    "modes",
    "frf",
    "simulate",
    "comfort",
    "explain",
    "induction",
    "paper",
    "example",
)

_EPILOG = """\
examples:
  ridecomfort summary                       # the 8-wheel truck: cross-check, loads, modes
  ridecomfort check                         # the 8-wheel truck: block pattern = Lagrange?
  ridecomfort matrices                      # the built-in 8-wheel truck, formal assembly
  ridecomfort matrices --example paper-4-wheel --symbolic
  ridecomfort check --family 100            # 100 random 4-8 wheel vehicles
  ridecomfort static --example car          # wheel loads, sag, spring forces
  ridecomfort modes --example car
  ridecomfort simulate --example car --road bump:height=0.05,length=0.5 --speed 10 --duration 2
  ridecomfort comfort --example car --road iso8608:class=C --speed 20
  ridecomfort explain --example paper-4-wheel --block c12
  ridecomfort induction --brief               # 4 -> 6 -> 8 wheels, the paper's claims checked
  ridecomfort paper                           # every matrix the paper prints, checked
  ridecomfort example --list
  ridecomfort example car > my-car.toml

Run 'ridecomfort COMMAND --help' for a command's options and examples.
"""


class _Parser(argparse.ArgumentParser):
    """Usage errors exit 2 with one line naming the problem."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="ridecomfort",
        description="Verified ride-comfort models of road vehicles: M, B, C by the paper's "
        "block pattern and by Lagrange's equation, and what follows from them.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from .._version import __version__

    parser.add_argument("--version", action="version", version=f"ridecomfort {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "run", None) is None:
        parser.print_help(sys.stderr)
        return 2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        status = _run(args)
    _print_warnings(caught)
    return status


def _run(args: argparse.Namespace) -> int:
    shown = None
    try:
        with contextlib.ExitStack() as stack:
            if getattr(args, "max_memory", None) is not None:
                from ..dynamics.resources import memory_budget, parse_size

                stack.enter_context(memory_budget(parse_size(args.max_memory)))
            if _is_terminal(sys.stderr):
                from ..dynamics.resources import TerminalProgress, reporting

                shown = TerminalProgress(sys.stderr)
                stack.enter_context(reporting(shown))
            try:
                return int(args.run(args) or 0)
            finally:
                if shown is not None:
                    shown.close()
    except ComputationError as exc:
        print(f"ridecomfort: internal error: {_one_line(exc)}", file=sys.stderr)
        return 1
    except RideComfortError as exc:
        print(f"ridecomfort: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print("ridecomfort: interrupted", file=sys.stderr)
        return 130


def _is_terminal(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


#: Problems of one error listed on its line; the rest are counted.
MAX_PROBLEMS = 10
#: Longest line of one problem, characters.
MAX_PROBLEM_CHARS = 300


def _one_line(exc: Exception) -> str:
    """The error on one bounded line: the first problems and the count of the others.

    A reader that stopped listing ends with ``... and N more problems``: that
    count is added to the ones not shown here.
    """
    lines = str(exc).splitlines() or [exc.__class__.__name__]
    unlisted = 0
    tail = _MORE.fullmatch(lines[-1].strip()) if len(lines) > 1 else None
    if tail:
        unlisted, lines = int(tail.group(1)), lines[:-1]
    lines = [ln if len(ln) <= MAX_PROBLEM_CHARS else ln[:MAX_PROBLEM_CHARS - 3] + "..."
             for ln in lines]
    total = len(lines) - 1 + unlisted
    if total == 0:
        return lines[0]
    listed = lines[1:MAX_PROBLEMS]
    rest = total - len(listed)
    more = f"; and {rest} more" if rest else ""
    return (f"{lines[0]} (and {total} more problem{'s' if total > 1 else ''}: "
            + "; ".join(listed) + more + ")")


_MORE = re.compile(r"\.\.\. and (\d+) more problems?")


#: Warnings for developers, not for the user of the command line.
_QUIET = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)


def _print_warnings(caught: list) -> None:
    """Each distinct warning once, on one line."""
    seen: set[str] = set()
    for w in caught:
        if issubclass(w.category, _QUIET):
            continue
        text = " ".join(str(w.message).split())
        if text in seen:
            continue
        seen.add(text)
        print(f"ridecomfort: warning: {text}", file=sys.stderr)
