"""``ridecomfort summary``: what an engineer looks at first, on one screen.

The cross-check of the equations of motion (``check``), the wheel loads at
rest (``static``) and the damped modes (``modes``) of one vehicle, each
shortened to what fits a screen; the commands named on its last lines give
the whole of each.
"""

from __future__ import annotations

import argparse
import math

from .common import (
    add_format_argument,
    add_kinematics_argument,
    add_vehicle_arguments,
    check_finite,
    formatter,
    load_vehicle,
    print_json,
)

_EPILOG = """\
Three results of one vehicle:

  equations  the paper's block pattern against Lagrange's equation, entry by
             entry (as 'ridecomfort check'; exit status 1 when they differ)
  at rest    the load under every wheel and the body's sag and pitch under the
             weight (as 'ridecomfort static')
  modes      damped natural frequencies, damping ratios and mode names, the
             eigenvalues of -L of the paper's eq. (3) (as 'ridecomfort modes')

--format json gives the three results whole: the objects of 'check', 'static'
and 'modes' with --format json, under the keys "crosscheck", "static", "modes".

examples:
  ridecomfort summary                       # the built-in 8-wheel truck
  ridecomfort summary --example car
  ridecomfort summary my-car.toml --format json
"""


#: Differing entries listed; 'check' lists them all.
MAX_MISMATCHES = 5


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "summary", help="cross-check, wheel loads and modes of a vehicle on one screen",
        description="A vehicle at a glance: its equations cross-checked, its wheel loads at "
        "rest and its modes.", epilog=_EPILOG, formatter_class=formatter())
    add_vehicle_arguments(parser)
    add_kinematics_argument(parser)
    add_format_argument(parser, ("text", "json"))
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..derive.assembly import assemble
    from ..derive.crosscheck import crosscheck
    from ..dynamics.modes import modes
    from ..dynamics.static import static_state

    vehicle = load_vehicle(args)
    report = crosscheck(vehicle, kinematics=args.kinematics)
    state = static_state(vehicle)
    result = modes(assemble(vehicle))
    if args.format == "json":
        print_json({"vehicle": vehicle.name, "model": vehicle.model,
                    "unsprung": vehicle.unsprung, "dof": list(vehicle.dof),
                    "sizes": {"n": vehicle.n, "p": vehicle.p, "m": vehicle.m},
                    "crosscheck": report.to_dict(), "static": state.to_dict(),
                    "modes": check_finite(result.to_dict(), "modes")})
    else:
        print(format_text(vehicle, report, state, result))
    return 0 if report.agree else 1


def format_text(vehicle, report, state, result) -> str:
    """The three results, shortened for people."""
    v = vehicle
    parts = [f"{len(v.axles)} axles", f"{len(v.added_masses)} added masses" if
             len(v.added_masses) != 1 else "1 added mass"]
    kind = "unsprung masses" if v.unsprung else "reduced (no wheel DOF)"
    lines = [f"{v.name or 'vehicle'}: {v.model}, {kind}, {', '.join(parts)}",
             f"  {len(v.dof)} DOF (n = {v.n}, p = {v.p}, m = {v.m}): {_dof_text(v)}", ""]
    lines += _equations(report) + [""] + _at_rest(v, state) + [""] + _modes(result)
    lines += ["", "the whole of each: ridecomfort check, static, modes (same FILE or --example);",
              "responses and comfort: ridecomfort frf, simulate, comfort (--help for each)"]
    return "\n".join(lines)


def _dof_text(vehicle) -> str:
    """The DOF in the paper's three groups (added masses | body | wheels), long ones elided."""
    dof, n, p = vehicle.dof, vehicle.n, vehicle.p
    groups = [g for g in (dof[:n], dof[n:n + p], dof[n + p:]) if g]
    return " | ".join(", ".join(g) if len(g) <= 3 else f"{g[0]} ... {g[-1]}" for g in groups)


def _equations(report) -> list[str]:
    verdict = "AGREE" if report.agree else f"DIFFER in {len(report.mismatches)} entries"
    head = [f"equations of motion, the paper's block pattern against Lagrange's: {verdict}",
            f"  {report.total} entries of {', '.join(report.compared)}; largest scaled "
            f"deviation {report.max_deviation:.2g} (tolerance {report.rtol:g})"]
    shown = [f"  {m}" for m in report.mismatches[:MAX_MISMATCHES]]
    if len(report.mismatches) > MAX_MISMATCHES:
        shown.append(f"  ... and {len(report.mismatches) - MAX_MISMATCHES} more "
                     "('ridecomfort check' lists them all)")
    if not report.agree:
        shown.append("  the loads and modes below come from the block pattern, not confirmed here")
    return head + shown


def _at_rest(vehicle, state) -> list[str]:
    v = vehicle
    W = state.total_weight
    d = state.deflection
    pitch = math.degrees(d["body.pitch"])
    lines = [f"at rest (gravity {v.gravity:g} m/s²): weight {W:.6g} N, body sag "
             f"{-1000 * d['body.z']:.1f} mm, pitch {pitch:+.3f} deg (nose up +)"]
    sides = ("L", "R") if v.spatial else ("",)
    head = "  axle   x [m]" + "".join(f"  {'load ' + s if s else 'load':>10} [N]" for s in
                                       sides) + "    share"
    lines.append(head)
    for j, axle in enumerate(v.axles, start=1):
        loads = [state.wheel_loads[f"w{j}{s}"] for s in sides]
        share = f"{sum(loads) / W:8.1%}" if W else "       -"
        lines.append(f"  {j:<4} {axle.x:>7.3f}" + "".join(f"  {n:>14.1f}" for n in loads)
                     + f" {share}")
    if state.negative_loads:
        lines.append(f"  NEGATIVE wheel load at {', '.join(state.negative_loads)}: the CG is "
                     "outside the support")
    return lines


def _modes(result) -> list[str]:
    lines = ["modes (damped, eigenvalues of -L, paper eq. 3)",
             f"  {'#':>3}  {'fd [Hz]':>10}  {'zeta':>6}  mode"]
    for k, (fd, z, name) in enumerate(zip(result.damped_hz, result.damping_ratio,
                                          result.damped_names, strict=True), start=1):
        fd_text = f"{fd:>10.3f}" if fd > 0 else f"{'overdamped':>10}"
        lines.append(f"  {k:>3}  {fd_text}  {z:>6.3f}  {name}")
    return lines
