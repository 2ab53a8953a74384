"""``ridecomfort check``: the formal assembly against the energy derivation."""

from __future__ import annotations

import argparse
import sys
import time

from .common import (
    add_format_argument,
    add_kinematics_argument,
    add_vehicle_arguments,
    formatter,
    load_vehicle,
    print_json,
)
from .ranges import range_type

EPILOG = """\
examples:
  ridecomfort check                                  # the built-in 8-wheel truck, numerically
  ridecomfort check --example paper-4-wheel --symbolic
  ridecomfort check --example car --kinematics exact   # true rotations, linearised
  ridecomfort check car.toml --format json
  ridecomfort check --example paper-4-wheel --against paper-C.json
  ridecomfort check --against paper:eq5               # the paper's eq. (5), on its vehicle
  ridecomfort check --family 200 --seed 7            # 200 random 4-8 wheel vehicles

exit status: 0 everything agrees, 1 a disagreement, 2 bad input.
"""


def register(sub) -> None:
    p = sub.add_parser(
        "check", help="cross-check the block assembly against Lagrange's equation",
        description="Compare M, B, C, Kh, Bh from the paper's block pattern with those derived "
        "from the energies by Lagrange's equation, entry by entry; or check matrices from a "
        "paper or another program (--against); or a family of random vehicles (--family).",
        epilog=EPILOG, formatter_class=formatter())
    add_vehicle_arguments(p)
    p.add_argument("--symbolic", action="store_true",
                   help="compare exactly in the symbols of CONTRACT.md section 6")
    p.add_argument("--against", metavar="MATRICES",
                   help="M, B, C, Kh, Bh to check against the energy derivation of the vehicle: "
                   "a JSON, TOML or LaTeX file (numbers or formulas), an .npz or .mat file, a "
                   "CSV file of one matrix or a directory of them; or paper:NAME, a matrix the "
                   "paper prints, shipped with the package (see 'ridecomfort example --list'; "
                   "without FILE or --example, on the vehicle it is for)")
    p.add_argument("--family", type=_positive_int, metavar="N",
                   help="cross-check N random vehicles (2-4 axles, both models, both added-mass "
                   "kinds, with and without unsprung masses)")
    p.add_argument("--seed", type=int, default=0, help="seed of --family (default 0)")
    p.add_argument("--axles", type=range_type(low=2, high=12, what="--axles"), default=(2, 4),
                   metavar="LO..HI", help="axle counts of --family, 2 to 12: N or LO..HI (LO:HI "
                   "also accepted; default 2..4, i.e. 4 to 8 wheels)")
    p.add_argument("--rtol", type=float, default=None,
                   help="numeric tolerance, scaled per entry by sqrt(d_i d_j) (default 1e-9)")
    add_kinematics_argument(p)
    add_format_argument(p, ("text", "json"))
    p.set_defaults(run=run)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def run(args: argparse.Namespace) -> int:
    from ..derive.crosscheck import DEFAULT_RTOL, check_rtol
    from ..exceptions import InputError
    from ..road.limits import SEED

    try:
        rtol = DEFAULT_RTOL if args.rtol is None else check_rtol(args.rtol)
    except InputError as exc:   # the option's name, with the rule of the API
        raise InputError(f"--{exc}") from None
    args.seed = SEED.check("--seed", args.seed)
    if args.family is not None:
        if args.file or args.example or args.against is not None:
            raise InputError("--family draws its own vehicles: give no FILE, --example or "
                             "--against with it")
        return _family(args, rtol)
    vehicle = _against_vehicle(args) or load_vehicle(args)
    if args.against is not None:
        from ..derive.crosscheck import check_against

        report = check_against(vehicle, _read_against(args.against, vehicle), rtol=rtol)
        labels = ("given", "derived")
    else:
        from ..derive.crosscheck import crosscheck

        report = crosscheck(vehicle, symbolic=args.symbolic, rtol=rtol,
                            kinematics=args.kinematics)
        labels = ("formal", "derived")
    if args.format == "json":
        print_json(report.to_dict())
    else:
        sys.stdout.write(report_text(report, vehicle.name, labels, against=args.against))
    return 0 if report.agree else 1


def _against_vehicle(args: argparse.Namespace):
    """The vehicle a ``--against paper:NAME`` is for, when neither FILE nor --example is given."""
    from ..examples import PAPER_PREFIX, load_example, transcription

    if args.against is None or not args.against.startswith(PAPER_PREFIX) or args.file \
            or args.example:
        return None
    return load_example(transcription(args.against).example)


def _read_against(path: str, vehicle):
    """The file of ``--against``, read with the vehicle's symbols and sizes.

    ``paper:NAME`` is a transcription shipped with the package
    (:data:`ridecomfort.examples.TRANSCRIPTIONS`).  Formulas may use only the
    vehicle's symbols (a typo is bad input, not a disagreement), and the shapes
    and names are checked against the vehicle's DOF and inputs before any
    entry is parsed.
    """
    from ..derive.parameters import parameters
    from ..examples import PAPER_PREFIX, transcription, transcription_file
    from ..exceptions import InputError
    from ..io.matrixfile import read_matrices

    names = {s.name for s in parameters(vehicle, symbolic=True).values}
    if path.startswith(PAPER_PREFIX):
        shipped = transcription(path)
        with transcription_file(path) as file:
            try:
                return read_matrices(file, allowed_names=names, dof=vehicle.dof,
                                     inputs=vehicle.inputs)
            except InputError as exc:
                raise InputError(f"{path} is for --example {shipped.example}: "
                                 f"{exc}") from None
    return read_matrices(path, allowed_names=names, dof=vehicle.dof, inputs=vehicle.inputs)


def report_text(report, name: str, labels: tuple[str, str], *, against: str | None = None) -> str:
    """The text form: a summary line per matrix, then the disagreements."""
    what = f"{against} against the energy derivation" if against else \
        "formal block assembly against the energy derivation"
    mode = "exact, symbolic" if report.symbolic else f"numeric, rtol {report.rtol:g}"
    lines = [f"{name}: {what} ({mode})"]
    counts = report.by_matrix()
    for mat, total in report.compared.items():
        skipped = report.skipped.get(mat, 0)
        extra = f", {skipped} not given" if skipped else ""
        state = "agree" if counts[mat] == 0 else f"{counts[mat]} DIFFER"
        lines.append(f"  {mat:<3} {total:4d} entries compared{extra}: {state}")
    if not report.symbolic:
        lines.append(f"  largest scaled deviation {report.max_deviation:.2e} "
                     f"(tolerance {report.rtol:g})")
    if report.mismatches:
        lines.append("")
        lines.append(f"{len(report.mismatches)} disagreement(s):")
        for m in report.mismatches:
            lines.append(f"  {m.matrix}[{m.row}, {m.col}] in [{m.block}]: "
                         f"{labels[0]} {_val(m.formal)}, {labels[1]} {_val(m.derived)}")
    lines.append("")
    lines.append("AGREE" if report.agree else "DISAGREE")
    return "\n".join(lines) + "\n"


def _val(v) -> str:
    try:
        return f"{float(v):.10g}"
    except (TypeError, ValueError):
        return str(v)


def _family(args: argparse.Namespace, rtol: float) -> int:
    from ..derive.crosscheck import crosscheck
    from ..derive.family import random_vehicles

    axles = args.axles
    rows: dict[tuple[str, str, int], list] = {}
    failures = []
    tty = sys.stderr.isatty()
    start = time.perf_counter()
    for k, vehicle in enumerate(random_vehicles(args.family, seed=args.seed, axles=axles), 1):
        report = crosscheck(vehicle, symbolic=args.symbolic, rtol=rtol)
        key = (vehicle.model, "unsprung" if vehicle.unsprung else "reduced", len(vehicle.axles))
        row = rows.setdefault(key, [0, 0, 0.0, 0])
        row[0] += 1
        row[1] += report.agree
        row[2] = max(row[2], report.max_deviation)
        row[3] = max(row[3], len(vehicle.dof))
        if not report.agree:
            failures.append((len(vehicle.dof), k, vehicle, report))
        _progress(k, args.family, start, tty)
    if tty:
        sys.stderr.write("\n")
    elapsed = time.perf_counter() - start
    if args.format == "json":
        print_json({
            "agree": not failures, "vehicles": args.family, "seed": args.seed,
            "failed": len(failures),
            "classes": [{"model": m, "wheels": u, "axles": a, "count": r[0], "agree": r[1],
                         "max_deviation": r[2], "max_dof": r[3]}
                        for (m, u, a), r in sorted(rows.items())],
            "smallest_failure": failures and min(failures, key=lambda f: f[:2])[2].to_toml()
            or None,
        })
        return 1 if failures else 0
    out = [f"cross-check of {args.family} random vehicles (seed {args.seed}, "
           f"{axles[0]}-{axles[1]} axles, {'symbolic' if args.symbolic else 'numeric'}) "
           f"in {elapsed:.1f} s", "",
           f"{'model':<8} {'wheels':<9} {'axles':>5} {'count':>6} {'agree':>6} "
           f"{'max DOF':>8} {'max dev':>9}"]
    for (m, u, a), r in sorted(rows.items()):
        out.append(f"{m:<8} {u:<9} {a:>5} {r[0]:>6} {r[1]:>6} {r[3]:>8} {r[2]:>9.1e}")
    out.append("")
    if failures:
        _, k, vehicle, report = min(failures, key=lambda f: f[:2])
        out.append(f"DISAGREE: {len(failures)} of {args.family} vehicles; the smallest failing "
                   f"one (vehicle {k}, {len(vehicle.dof)} DOF):")
        out.append("")
        out.append(vehicle.to_toml())
        out += [f"# {m}" for m in report.mismatches]
    else:
        out.append(f"AGREE: all {args.family} vehicles")
    sys.stdout.write("\n".join(out) + "\n")
    return 1 if failures else 0


def _progress(done: int, total: int, start: float, tty: bool) -> None:
    if not tty:
        return
    width = 30
    filled = int(width * done / total)
    rate = done / max(time.perf_counter() - start, 1e-9)
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} "
                     f"({rate:.1f} vehicles/s)")
    sys.stderr.flush()
