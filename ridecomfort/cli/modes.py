"""``ridecomfort modes``: natural frequencies, damping ratios, mode shapes."""

from __future__ import annotations

import argparse

from .common import add_format_argument, add_vehicle_arguments, formatter, load_vehicle, print_json

_EPILOG = """\
Undamped modes solve C v = w^2 M v; damped modes are the eigenvalues of -L
of the paper's eq. (3), one per complex-conjugate pair (an overdamped mode,
two real poles, is shown with damped frequency 0).  Each mode is named by the
coordinate with the largest kinetic-energy share.

examples:
  ridecomfort modes                         # the built-in 8-wheel truck
  ridecomfort modes --example car
  ridecomfort modes my-car.toml --format json
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "modes", help="natural frequencies, damping ratios and mode shapes",
        description="Natural frequencies (Hz), damping ratios and mode shapes of a vehicle.",
        epilog=_EPILOG, formatter_class=formatter())
    add_vehicle_arguments(parser)
    add_format_argument(parser, ("text", "json"))
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..derive.assembly import assemble
    from ..dynamics.modes import modes

    vehicle = load_vehicle(args)
    result = modes(assemble(vehicle))
    if args.format == "json":
        print_json(result.to_dict())
    else:
        print(format_text(result, title=f"{vehicle.name or 'vehicle'} ({vehicle.model}, "
                          f"{len(result.dof)} DOF)"))
    return 0


def format_text(result, *, title: str = "") -> str:
    """The modal result as two tables for people."""
    width = max([len(d) for d in result.dof] + [8])
    lines = []
    if title:
        lines += [title, ""]
    lines.append("Undamped natural frequencies (C v = w^2 M v)")
    lines.append(f"  {'#':>3}  {'f [Hz]':>9}  {'dominant':<{width}}  {'share':>6}")
    for k, (f, d, s) in enumerate(zip(result.undamped_hz, result.undamped_dominant,
                                      result.undamped_share, strict=True), start=1):
        lines.append(f"  {k:>3}  {f:>9.3f}  {d:<{width}}  {s:>6.3f}")
    lines.append("")
    lines.append("Damped modes (eigenvalues of -L, paper eq. 3)")
    lines.append(f"  {'#':>3}  {'fd [Hz]':>10}  {'fn [Hz]':>9}  {'zeta':>7}  "
                 f"{'dominant':<{width}}  {'share':>6}")
    for k, (fd, fn, z, d, s) in enumerate(zip(result.damped_hz, result.natural_hz,
                                              result.damping_ratio, result.damped_dominant,
                                              result.damped_share, strict=True), start=1):
        fd_text = f"{fd:>10.3f}" if fd > 0 else f"{'overdamped':>10}"
        lines.append(f"  {k:>3}  {fd_text}  {fn:>9.3f}  {z:>7.3f}  {d:<{width}}  {s:>6.3f}")
    return "\n".join(lines)
