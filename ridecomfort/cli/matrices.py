"""``ridecomfort matrices``: print M, B, C, Kh, Bh."""

from __future__ import annotations

import argparse
import sys

from .common import add_format_argument, add_vehicle_arguments, formatter, load_vehicle, print_json

EPILOG = """\
examples:
  ridecomfort matrices                                   # built-in 8-wheel truck
  ridecomfort matrices car.toml --format json
  ridecomfort matrices --example paper-4-wheel --symbolic
  ridecomfort matrices --example paper-4-wheel --symbolic --format latex > eq5.tex
  ridecomfort matrices --example car --method lagrange   # derived from the energies
"""


def register(sub) -> None:
    p = sub.add_parser(
        "matrices", help="print M, B, C, Kh, Bh of a vehicle",
        description="Print the matrices of M q'' + B q' + C q = Kh h + Bh h' for a vehicle, "
        "filled by the paper's block pattern (--method formal) or derived from the energies "
        "with Lagrange's equation (--method lagrange). Text output shows the DOF names and "
        "the block boundaries n | p | m.",
        epilog=EPILOG, formatter_class=formatter())
    add_vehicle_arguments(p)
    p.add_argument("--symbolic", action="store_true",
                   help="entries in the symbols of CONTRACT.md section 6 instead of numbers")
    p.add_argument("--method", choices=("formal", "lagrange"), default="formal",
                   help="formal: the paper's block assembly (default); lagrange: the energy "
                   "derivation")
    add_format_argument(p, ("text", "json", "latex"))
    p.set_defaults(run=run)


def build_system(vehicle, *, method: str, symbolic: bool):
    """The system of `vehicle` by the named method."""
    if method == "lagrange":
        from ..derive.energy import derive_system

        return derive_system(vehicle, symbolic=symbolic)
    from ..derive.assembly import assemble

    return assemble(vehicle, symbolic=symbolic)


def run(args: argparse.Namespace) -> int:
    from ..io.formats import system_json, system_latex, system_text

    vehicle = load_vehicle(args)
    system = build_system(vehicle, method=args.method, symbolic=args.symbolic)
    if args.format == "json":
        print_json(system_json(system))
    elif args.format == "latex":
        sys.stdout.write(system_latex(system))
    else:
        sys.stdout.write(f"{vehicle.name}\n" + system_text(system))
    return 0
