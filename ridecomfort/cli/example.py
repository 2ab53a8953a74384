"""``ridecomfort example``: list the built-in vehicles or print one as TOML."""

from __future__ import annotations

import argparse
import sys

from .common import formatter

EPILOG = """\
examples:
  ridecomfort example --list
  ridecomfort example truck-8-wheel > truck.toml    # a file to start from
"""


def register(sub) -> None:
    p = sub.add_parser("example", help="list the built-in example vehicles or print one",
                       description="List the built-in example vehicles, or print one as TOML "
                       "to start a vehicle file from.", epilog=EPILOG,
                       formatter_class=formatter())
    p.add_argument("name", nargs="?", metavar="NAME", help="the example to print")
    p.add_argument("--list", action="store_true", help="list the examples")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..examples import EXAMPLES, example_text
    from ..exceptions import InputError

    if args.list or args.name is None:
        if args.name:
            raise InputError("give either NAME or --list, not both")
        width = max(map(len, EXAMPLES))
        for name, about in EXAMPLES.items():
            print(f"{name.ljust(width)}  {about}")
        return 0
    sys.stdout.write(example_text(args.name))
    return 0
