"""``ridecomfort paper``: the paper's printed matrices against the energy derivation."""

from __future__ import annotations

import argparse
import sys

from .common import add_format_argument, formatter, print_json

EPILOG = """\
examples:
  ridecomfort paper                      # eqs. (5)-(9) and the size table, entry by entry
  ridecomfort paper --format json
  ridecomfort paper --data my-reading.json   # your own transcription, same format

exit status: 0 when the only differences are the misprints the transcription
documents (reporting them is the point), 1 on any other difference or when a
documented misprint is no longer found, 2 bad input.
"""


def register(sub) -> None:
    p = sub.add_parser(
        "paper", help="check every matrix the paper prints against the energy derivation",
        description="Compare each matrix the paper prints (eqs. 5, 6, the printed parts of "
        "[c22], 7, 8, 9 and the size table), transcribed as printed in the data file shipped "
        "with the package, entry by entry with the matrices derived from the energies for the "
        "matching vehicle: agrees, agrees in part (a member printed in part), differs (with "
        "the derived entry and a reading of the difference), or not printed.",
        epilog=EPILOG, formatter_class=formatter())
    p.add_argument("--data", metavar="FILE",
                   help="a transcription in the format of ridecomfort/data/paper-printed.json "
                   "to check instead of the shipped one")
    add_format_argument(p, ("text", "json"))
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..teaching.paper import check_paper
    from ..teaching.printed import load_printed

    report = check_paper(load_printed(args.data))
    if args.format == "json":
        print_json(report.to_dict())
    else:
        sys.stdout.write(report.to_text())
    return 0 if report.ok else 1
