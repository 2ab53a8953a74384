"""``ridecomfort matrices``: print or export M, B, C, Kh, Bh."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..exceptions import InputError
from .common import add_kinematics_argument, add_vehicle_arguments, formatter, load_vehicle

EPILOG = """\
examples:
  ridecomfort matrices                                   # built-in 8-wheel truck
  ridecomfort matrices car.toml --format json
  ridecomfort matrices --example paper-4-wheel --symbolic
  ridecomfort matrices --example paper-4-wheel --symbolic --format latex > eq5.tex
  ridecomfort matrices --example car --method lagrange   # derived from the energies
  ridecomfort matrices --example car -o car.npz          # numpy: M, B, C, Kh, Bh, dof, inputs
  ridecomfort matrices --example car -o car.mat          # MATLAB/Octave: load('car.mat')
  ridecomfort matrices --example car --format csv -o car-csv   # car-csv/M.csv ... Bh.csv

Every file written reads back with 'ridecomfort check --against PATH'.
"""

#: Output formats; the text ones go to stdout (or -o), the export ones need -o.
TEXT_FORMATS = ("text", "json", "latex")
EXPORT_FORMATS = ("npz", "mat", "csv")
#: An -o ending that names a format, used when --format is not given.
_BY_ENDING = {".json": "json", ".tex": "latex", ".latex": "latex", ".npz": "npz",
              ".mat": "mat"}


def register(sub) -> None:
    p = sub.add_parser(
        "matrices", help="print or export M, B, C, Kh, Bh of a vehicle",
        description="Print the matrices of M q'' + B q' + C q = Kh h + Bh h' for a vehicle, "
        "filled by the paper's block pattern (--method formal) or derived from the energies "
        "with Lagrange's equation (--method lagrange). Text output shows the DOF names and "
        "the block boundaries n | p | m; json, latex, npz, mat and csv are for other tools "
        "and read back with 'check --against'.",
        epilog=EPILOG, formatter_class=formatter())
    add_vehicle_arguments(p)
    p.add_argument("--symbolic", action="store_true",
                   help="entries in the symbols of CONTRACT.md section 6 instead of numbers "
                   "(not with npz or mat, which hold numbers)")
    p.add_argument("--method", choices=("formal", "lagrange"), default="formal",
                   help="formal: the paper's block assembly (default); lagrange: the energy "
                   "derivation")
    add_kinematics_argument(p)
    p.add_argument("--format", choices=TEXT_FORMATS + EXPORT_FORMATS, default=None,
                   help="output format (default: from the ending of -o, .json .tex .npz .mat; "
                   "else text)")
    p.add_argument("-o", "--output", metavar="PATH",
                   help="write to PATH instead of stdout; needed by npz and mat (the file) and "
                   "csv (a directory, created if needed, of M.csv, B.csv, C.csv, Kh.csv, Bh.csv)")
    p.set_defaults(run=run)


def build_system(vehicle, *, method: str, symbolic: bool, kinematics: str = "small"):
    """The system of `vehicle` by the named method."""
    if method == "lagrange":
        from ..derive.energy import derive_system

        return derive_system(vehicle, symbolic=symbolic, kinematics=kinematics)
    from ..derive.assembly import assemble

    return assemble(vehicle, symbolic=symbolic)


def output_format(fmt: str | None, output: str | None) -> str:
    """The format to write: --format, else the ending of -o, else text.

    Raises
    ------
    InputError
        An export format without -o, ``-o x.csv`` (CSV is a directory), or an
        -o ending that names another format than --format.
    """
    ending = Path(output).suffix.lower() if output else ""
    implied = _BY_ENDING.get(ending)
    if fmt is None:
        fmt = implied or "text"
    elif implied and implied != fmt:
        raise InputError(f"-o {output}: the ending {ending} names --format {implied}, not "
                         f"--format {fmt}")
    if fmt in EXPORT_FORMATS and not output:
        where = "a directory" if fmt == "csv" else "a file"
        raise InputError(f"--format {fmt}: writes {where}; give -o PATH")
    if fmt == "csv" and ending == ".csv":
        raise InputError(f"-o {output}: --format csv writes one file per matrix into a "
                         "directory; give the directory, e.g. -o car-csv")
    return fmt


def run(args: argparse.Namespace) -> int:
    from ..io.formats import system_json, system_latex, system_text

    fmt = output_format(args.format, args.output)
    if args.symbolic and fmt in ("npz", "mat"):
        raise InputError(f"--format {fmt}: holds numbers, not formulas; drop --symbolic, or "
                         "write symbolic matrices with --format json, latex or csv")
    vehicle = load_vehicle(args)
    system = build_system(vehicle, method=args.method, symbolic=args.symbolic,
                          kinematics=args.kinematics)
    if fmt in EXPORT_FORMATS:
        from ..io.exports import write_export

        written = write_export(system, fmt, args.output)
        where = args.output if fmt != "csv" else \
            f"{args.output} ({', '.join(p.name for p in written)})"
        sys.stdout.write(_summary(vehicle.name, system, where))
        return 0
    if fmt == "json":
        text = json.dumps(system_json(system), indent=2, allow_nan=False) + "\n"
    elif fmt == "latex":
        text = system_latex(system)
    else:
        text = f"{vehicle.name}\n" + system_text(system)
    if args.output:
        try:
            Path(args.output).write_text(text, encoding="utf-8")
        except OSError as exc:
            raise InputError(f"-o {args.output}: cannot write ({exc.strerror or exc})") from None
        sys.stdout.write(_summary(vehicle.name, system, args.output))
    else:
        sys.stdout.write(text)
    return 0


def _summary(name: str, system, where: str) -> str:
    kind = "symbolic" if system.symbolic else "numeric"
    return (f"{name}: M, B, C, Kh, Bh ({system.method}, {kind}; {system.n_dof} DOF, "
            f"{len(system.inputs)} inputs) written to {where}\n")
