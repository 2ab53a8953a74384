"""``ridecomfort explain``: the block layout of a vehicle and where each member comes from."""

from __future__ import annotations

import argparse
import sys

from .common import add_format_argument, add_vehicle_arguments, formatter, load_vehicle

EPILOG = """\
examples:
  ridecomfort explain                                # the built-in 8-wheel truck
  ridecomfort explain --example paper-4-wheel        # the paper's eqs. (5)-(6) case
  ridecomfort explain --block c22 --block c32        # only these submatrices
  ridecomfort explain --example car-anti-roll --block c33   # the bars join their wheels
  ridecomfort explain --example truck-cab --block c11       # the seat on the cab
  ridecomfort explain car.toml --format markdown > car.md
  ridecomfort explain --example half-car --format latex
  ridecomfort explain car.toml --format html -o car.html
  ridecomfort explain --example truck-8-wheel --format html -o truck.html

--format html writes one self-contained page (no network needed to view it):
the block layout, the grids of M, B, C to scale, every member traced to its
element, and the cross-check entry by entry (numeric, and symbolic for vehicles
of modest size). Without -o it goes to standard output.
"""


def register(sub) -> None:
    p = sub.add_parser(
        "explain", help="the block layout n | p | m and where each matrix member comes from",
        description="Show the paper's block layout of a vehicle (n added-mass, p body and m wheel "
        "DOF, which element gives which rows), the 3 x 3 grid of submatrices [c11] ... [c33] "
        "with their sizes, and each non-zero submatrix of M, B, C in the symbols of CONTRACT.md "
        "section 6 with every member traced to the element it comes from.",
        epilog=EPILOG, formatter_class=formatter())
    add_vehicle_arguments(p)
    p.add_argument("--block", action="append", default=[], metavar="NAME", type=_block,
                   help="show only this submatrix (c22, m11, b32, ...: [mbc][123][123]); "
                   "repeatable")
    p.add_argument("--method", choices=("formal", "lagrange"), default="formal",
                   help="whose matrices: the block assembly (default) or the energy derivation")
    add_format_argument(p, ("text", "markdown", "latex", "html"))
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the output to FILE instead of standard output")
    p.set_defaults(run=run)


def _block(text: str) -> str:
    """A submatrix name of the paper, any case: ``C22`` -> ``c22``."""
    from ..teaching.explain import BLOCK_NAMES

    name = text.strip().lower()
    if name not in BLOCK_NAMES:
        raise argparse.ArgumentTypeError(f"expected a submatrix name like c22, m11 or b32, got "
                                         f"{text!r}")
    return name


def run(args: argparse.Namespace) -> int:
    from ..teaching.explain import explain

    vehicle = load_vehicle(args)
    ex = explain(vehicle, method=args.method, only=args.block)
    if args.format == "html":
        from ..teaching.html import explain_page

        text = explain_page(ex)
    elif args.format == "markdown":
        text = ex.to_markdown()
    elif args.format == "latex":
        text = ex.to_latex()
    else:
        text = ex.to_text()
    emit(text, args.output)
    return 0


def emit(text: str, output: str | None) -> None:
    """Write `text` to standard output, or to the file of ``-o/--output``."""
    if not output:
        sys.stdout.write(text)
        return
    from ..exceptions import InputError
    from ..teaching.html import save

    try:
        save(text, output)
    except InputError as exc:  # the library names its parameter, the command line its option
        raise InputError(f"-o/--output: {str(exc).partition(': ')[2]}") from None
