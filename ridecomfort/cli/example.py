"""``ridecomfort example``: list the built-in vehicles and paper transcriptions, or print one."""

from __future__ import annotations

import argparse
import sys

from .common import formatter

EPILOG = """\
examples:
  ridecomfort example --list
  ridecomfort example truck-8-wheel > truck.toml    # a file to start from
  ridecomfort example paper:eq5                     # the paper's eq. (5), as printed (JSON)
  ridecomfort check --example paper-eq5 --against paper:eq5
"""


def register(sub) -> None:
    p = sub.add_parser("example", help="list the built-in vehicles and paper transcriptions, "
                       "or print one",
                       description="List the built-in example vehicles and the paper's printed "
                       "matrices shipped with the package, or print one: a vehicle as TOML to "
                       "start a vehicle file from, a transcription (paper:NAME) as the JSON "
                       "that 'check --against paper:NAME' reads.", epilog=EPILOG,
                       formatter_class=formatter())
    p.add_argument("name", nargs="?", metavar="NAME",
                   help="the example vehicle, or paper:NAME for a transcription, to print")
    p.add_argument("--list", action="store_true", help="list the examples")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..examples import EXAMPLES, PAPER_PREFIX, TRANSCRIPTIONS, example_text
    from ..exceptions import InputError

    if args.list or args.name is None:
        if args.name:
            raise InputError("give either NAME or --list, not both")
        papers = {PAPER_PREFIX + k: f"{t.about} (for {t.example})"
                  for k, t in TRANSCRIPTIONS.items()}
        width = max(map(len, [*EXAMPLES, *papers]))
        print("vehicles (FILE to start from: example NAME > my.toml; or --example NAME):")
        for name, about in EXAMPLES.items():
            print(f"  {name.ljust(width)}  {about}")
        print("")
        print("the paper's printed matrices (check --against paper:NAME; print: example "
              "paper:NAME):")
        for name, about in papers.items():
            print(f"  {name.ljust(width)}  {about}")
        return 0
    if args.name.startswith(PAPER_PREFIX):
        from ..examples import transcription_file

        with transcription_file(args.name) as path:
            sys.stdout.write(path.read_text(encoding="utf-8"))
        return 0
    sys.stdout.write(example_text(args.name))
    return 0
