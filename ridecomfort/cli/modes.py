"""``ridecomfort modes``: natural frequencies, damping ratios, mode shapes."""

from __future__ import annotations

import argparse
import sys

from .common import (
    add_format_argument,
    add_vehicle_arguments,
    check_finite,
    formatter,
    load_vehicle,
    nonempty,
    print_json,
    with_unit,
    write_csv,
)

_EPILOG = """\
Undamped modes solve C v = w^2 M v; damped modes are the eigenvalues of -L
of the paper's eq. (3), one per complex-conjugate pair (an overdamped mode,
two real poles, is shown with damped frequency 0).  Each mode is named by the
part with the largest kinetic-energy share and how it moves: body bounce,
pitch, roll; an added mass's bounce; an axle's hop (its wheels in phase) or
tramp (against each other); "with X" when a second motion or part has at
least a quarter of that energy.  The shape lists its largest components by
energy share, scaled so that the first is +1 (m and rad).

--output FILE.csv: one row per mode (undamped, then damped) with its
frequencies, name and, for the undamped ones, the shape; units in the header.

examples:
  ridecomfort modes                         # the built-in 8-wheel truck
  ridecomfort modes --example car
  ridecomfort modes my-car.toml --format json
  ridecomfort modes --example bus --output bus-modes.csv
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "modes", help="natural frequencies, damping ratios and mode shapes",
        description="Natural frequencies (Hz), damping ratios and mode shapes of a vehicle.",
        epilog=_EPILOG, formatter_class=formatter())
    add_vehicle_arguments(parser)
    add_format_argument(parser, ("text", "json"))
    parser.add_argument("--output", metavar="CSV", type=nonempty,
                        help="also write the modes as CSV, units in the header")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..derive.assembly import assemble
    from ..dynamics.modes import modes

    vehicle = load_vehicle(args)
    result = modes(assemble(vehicle))
    data = check_finite(result.to_dict(), "modes")
    if args.output is not None:
        header, rows = csv_table(result)
        write_csv(args.output, header, rows)
        print(f"ridecomfort: wrote {len(rows)} modes to {args.output}", file=sys.stderr)
    if args.format == "json":
        print_json(data)
    else:
        print(format_text(result, title=f"{vehicle.name or 'vehicle'} ({vehicle.model}, "
                          f"{len(result.dof)} DOF)"))
    return 0


def format_text(result, *, title: str = "") -> str:
    """The modal result as two tables for people: names, and the undamped shapes compactly."""
    width = max([len(n) for n in result.undamped_names + result.damped_names] + [4])
    lines = []
    if title:
        lines += [title, ""]
    lines.append("Undamped natural frequencies (C v = w^2 M v)")
    lines.append(f"  {'#':>3}  {'f [Hz]':>9}  {'mode':<{width}}  shape (largest components)")
    for k, (f, name) in enumerate(zip(result.undamped_hz, result.undamped_names, strict=True)):
        lines.append(f"  {k + 1:>3}  {f:>9.3f}  {name:<{width}}  {result.shape_text(k)}")
    lines.append("")
    lines.append("Damped modes (eigenvalues of -L, paper eq. 3)")
    lines.append(f"  {'#':>3}  {'fd [Hz]':>10}  {'fn [Hz]':>9}  {'zeta':>7}  mode")
    for k, (fd, fn, z, name) in enumerate(zip(result.damped_hz, result.natural_hz,
                                              result.damping_ratio, result.damped_names,
                                              strict=True), start=1):
        fd_text = f"{fd:>10.3f}" if fd > 0 else f"{'overdamped':>10}"
        lines.append(f"  {k:>3}  {fd_text}  {fn:>9.3f}  {z:>7.3f}  {name}")
    return "\n".join(lines)


def csv_table(result) -> tuple[list[str], list[list]]:
    """One row per mode, undamped then damped; the undamped shapes per DOF (largest +1)."""
    from ..dynamics.channels import dof_unit

    header = ["kind", "number", with_unit("frequency", "Hz"), with_unit("natural", "Hz"),
              "damping_ratio", "name", "dominant", "share"]
    header += [with_unit(d, dof_unit(d)) for d in result.dof]
    rows = []
    for k, f in enumerate(result.undamped_hz):
        rows.append(["undamped", k + 1, f"{f:.10g}", f"{f:.10g}", 0, result.undamped_names[k],
                     result.undamped_dominant[k], f"{result.undamped_share[k]:.6g}"]
                    + [f"{v:.6g}" for v in result.shapes[:, k]])
    for k, (fd, fn, z) in enumerate(zip(result.damped_hz, result.natural_hz,
                                        result.damping_ratio, strict=True)):
        rows.append(["damped", k + 1, f"{fd:.10g}", f"{fn:.10g}", f"{z:.6g}",
                     result.damped_names[k], result.damped_dominant[k],
                     f"{result.damped_share[k]:.6g}"] + [""] * len(result.dof))
    return header, rows
