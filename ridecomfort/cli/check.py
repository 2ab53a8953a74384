"""``ridecomfort check``: the formal assembly against the energy derivation."""

from __future__ import annotations

import argparse
import sys

from .cluster import CLUSTER_HELP, add_cluster_arguments, client_for, positive_int, progress_bar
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
  ridecomfort check --family 100000 --workers 2      # on a local Dask cluster

--family N: vehicle k of the family of seed S is drawn from its own numpy
generator, SeedSequence(S).spawn(k)[k - 1], so the family is the same in one
process, in chunks or on a cluster, and so is the report.

{cluster}

exit status: 0 everything agrees, 1 a disagreement, 2 bad input.
"""


def register(sub) -> None:
    p = sub.add_parser(
        "check", help="cross-check the block assembly against Lagrange's equation",
        description="Compare M, B, C, Kh, Bh from the paper's block pattern with those derived "
        "from the energies by Lagrange's equation, entry by entry; or check matrices from a "
        "paper or another program (--against); or a family of random vehicles (--family).",
        epilog=EPILOG.format(cluster=CLUSTER_HELP), formatter_class=formatter())
    add_vehicle_arguments(p)
    p.add_argument("--symbolic", action="store_true",
                   help="compare exactly in the symbols of CONTRACT.md section 6")
    p.add_argument("--against", metavar="MATRICES",
                   help="M, B, C, Kh, Bh to check against the energy derivation of the vehicle: "
                   "a JSON, TOML or LaTeX file (numbers or formulas), an .npz or .mat file, a "
                   "CSV file of one matrix or a directory of them; or paper:NAME, a matrix the "
                   "paper prints, shipped with the package (see 'ridecomfort example --list'; "
                   "without FILE or --example, on the vehicle it is for)")
    p.add_argument("--family", type=positive_int, metavar="N",
                   help="cross-check N random vehicles (2-4 axles, both models, both added-mass "
                   "kinds, with and without unsprung masses)")
    p.add_argument("--seed", type=int, default=0, help="seed of --family, >= 0 (default 0)")
    p.add_argument("--axles", type=range_type(low=2, high=12, what="--axles"), default=(2, 4),
                   metavar="LO..HI", help="axle counts of --family, 2 to 12: N or LO..HI (LO:HI "
                   "also accepted; default 2..4, i.e. 4 to 8 wheels)")
    p.add_argument("--rtol", type=float, default=None,
                   help="numeric tolerance, scaled per entry by sqrt(d_i d_j) (default 1e-9)")
    add_cluster_arguments(p)
    add_kinematics_argument(p)
    add_format_argument(p, ("text", "json"))
    p.set_defaults(run=run)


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
    if args.workers is not None or args.scheduler is not None:
        raise InputError("--workers and --scheduler: only with --family (one vehicle is "
                         "checked in this process)")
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
    from ..derive.campaign import check_family
    from ..derive.family import check_seed

    axles = args.axles
    seed = check_seed(args.seed, "--seed")
    with client_for(args) as client:
        result = check_family(args.family, seed=seed, axles=axles, symbolic=args.symbolic,
                              rtol=rtol, client=client, progress=progress_bar("vehicles"))
    if args.format == "json":
        print_json(result.to_dict())
        return 0 if result.agree else 1
    sys.stdout.write(family_text(result))
    return 0 if result.agree else 1


def family_text(result) -> str:
    """The text report of a campaign: a table per class, then the smallest failing vehicle."""
    where = f" on {result.workers} workers" if result.workers > 1 else ""
    lo, hi = result.axles
    out = [f"cross-check of {result.count} random vehicles (seed {result.seed}, {lo}-{hi} "
           f"axles, {'symbolic' if result.symbolic else 'numeric'}) in "
           f"{result.seconds:.1f} s{where}", "",
           f"{'model':<8} {'wheels':<9} {'axles':>5} {'count':>6} {'agree':>6} "
           f"{'max DOF':>8} {'max dev':>9}"]
    for c in result.classes:
        out.append(f"{c.model:<8} {c.wheels:<9} {c.axles:>5} {c.count:>6} {c.agree:>6} "
                   f"{c.max_dof:>8} {c.max_deviation:>9.1e}")
    out.append("")
    failure = result.smallest_failure
    if failure is not None:
        out.append(f"DISAGREE: {result.failed} of {result.count} vehicles; the smallest "
                   f"failing one (vehicle {failure.index + 1}, {failure.n_dof} DOF):")
        out.append("")
        out.append(failure.toml)
        out += [f"# {m}" for m in failure.problems]
        if result.failed > 1:
            shown = ", ".join(str(k + 1) for k in result.failing_indices)
            more = "" if result.failed <= len(result.failing_indices) else ", ..."
            out.append(f"# failing vehicles: {shown}{more}")
    else:
        out.append(f"AGREE: all {result.count} vehicles")
    return "\n".join(out) + "\n"
