"""``ridecomfort static``: the vehicle at rest under its weight, wheel loads and deflections."""

from __future__ import annotations

import argparse

from .common import add_format_argument, add_vehicle_arguments, formatter, load_vehicle, print_json

_EPILOG = """\
The static equilibrium C q_s = F under the weights (gravity from the file's
'gravity' key, default 9.80665 m/s²) on a level road: the load under every
wheel (N and its share of the weight), the body's sag and attitude, and the
compression and force of every spring, mount and tire.  The wheel loads
are checked to add up to the weight and to balance its moments about the
body CG.  A negative wheel load (the CG outside the support) is reported
on stderr as a warning.

examples:
  ridecomfort static                          # the built-in 8-wheel truck
  ridecomfort static --example car
  ridecomfort static my-car.toml --format json
"""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "static", help="wheel loads, sag and spring forces under the weight",
        description="The static state under the weights: wheel loads, deflections, forces.",
        epilog=_EPILOG, formatter_class=formatter())
    add_vehicle_arguments(parser)
    add_format_argument(parser, ("text", "json"))
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..dynamics.static import static_state

    vehicle = load_vehicle(args)
    state = static_state(vehicle)
    if args.format == "json":
        print_json(state.to_dict())
    else:
        print(format_text(state))
    return 0


def format_text(state) -> str:
    """Wheel loads, the body's sag and attitude, and the element forces, for people."""
    import math

    v = state.vehicle
    W = state.total_weight
    lines = [f"{v.name or 'vehicle'}: static state under gravity {v.gravity:g} m/s² "
             f"({v.model}, {'unsprung masses' if v.unsprung else 'reduced model'})", "",
             f"total weight {W:.6g} N ({W / v.gravity if v.gravity else 0:.6g} kg)", "",
             "  wheel      load [N]    share"]
    for w, n in state.wheel_loads.items():
        share = f"{n / W:8.1%}" if W else "       -"
        lines.append(f"  {w:<6} {n:>12.1f} {share}")
    d = state.deflection
    lines += ["", f"body sag {1000 * d['body.z']:.2f} mm"
              + (f", roll {math.degrees(d['body.roll']):.3f} deg" if 'body.roll' in d else "")
              + f", pitch {math.degrees(d['body.pitch']):.3f} deg (nose up +)", "",
              "  coordinate     deflection"]
    for name, value in d.items():
        unit = "deg" if name.endswith((".roll", ".pitch")) else "mm"
        shown = math.degrees(value) if unit == "deg" else 1000 * value
        lines.append(f"  {name:<14} {shown:>10.3f} {unit}")
    width = max([len(e.label) for e in state.element_forces] + [7])
    lines += ["", f"  {'element':<{width}}  compression [mm]   force [N]"]
    for e in state.element_forces:
        if e.role == "anti-roll":                    # a twist and a moment
            lines.append(f"  {e.label:<{width}}  {math.degrees(e.compression):>12.4f} deg"
                         f"  {e.force:>8.1f} N m")
            continue
        lines.append(f"  {e.label:<{width}}  {1000 * e.compression:>16.3f}  {e.force:>10.1f}")
    worst = max(state.balance.values(), default=0.0)
    lines += ["", f"balance: the wheel loads carry the weight and its moments to {worst:.1e} "
              "(relative)"]
    if state.negative_loads:
        lines.append(f"NEGATIVE wheel load at {', '.join(state.negative_loads)}: the CG is "
                     "outside the support")
    return "\n".join(lines)
