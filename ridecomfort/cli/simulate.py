"""``ridecomfort simulate``: time response to a road at constant speed."""

from __future__ import annotations

import argparse
import sys

from .common import (
    add_memory_argument,
    add_plot_argument,
    add_vehicle_arguments,
    check_finite,
    formatter,
    load_vehicle,
    nonempty,
    pyplot,
    require_matplotlib,
    save_figure,
    with_unit,
)
from .common import write_csv as _write_rows

_EPILOG = """\
The vehicle starts at rest in static equilibrium and drives at constant speed
V; its front axle reaches road distance s = 0 at t = 0 and every other axle
(x_front - x_j)/V later.  Several --road options add up.  Left wheels run on
the left track, right wheels on the right; plane-model wheels see the mean of
the two.  Samples at t = 0, dt, 2 dt, ... <= T.

roads (--road SHAPE:name=value,...; track=left|right|both, default both):
{roads}

channels (--channel, repeatable; added to the CSV, shown in the summary and plot):
{channels}

CSV columns (the header gives each name with its unit, "t [s]"): t, each
coordinate (m or rad), <dof>:vel and <dof>:acc per coordinate, then
w<j><side>:travel and :tire_force per wheel (compression positive; motions
and forces about static equilibrium), any --channel, and the road under each
wheel, h<j><side> (m) and h<j><side>:rate (m/s).

Lift-off: a wheel whose total tire force (static load + dynamic tire force)
goes below zero is named with the first time it does, in a warning on stderr
(the linear model holds it on the road, so the response after that is not
physical).

Plausible ranges: {ranges}; the sample count is refused up front when its
memory estimate exceeds the budget (--max-memory).

examples:
  ridecomfort simulate --example car --road bump:height=0.05,length=0.5,start=1 \\
      --speed 10 --duration 2
  ridecomfort simulate --example truck-8-wheel --road iso8608:class=C,seed=1 \\
      --speed 20 --duration 10 --output truck.csv
  ridecomfort simulate my-car.toml --road pothole:depth=0.04,length=0.6,track=left \\
      --speed 15 --duration 3 --channel body.roll:acc --plot pothole.png
  ridecomfort simulate --example half-car --road csv:file=profile.csv,interp=cubic \\
      --speed 25 --duration 8 --method dop853
"""



def register(subparsers) -> None:
    from ..dynamics.channels import channel_help
    from ..dynamics.limits import DURATION, SPEED, STEP
    from ..dynamics.simulate import METHODS, SAMPLE_INTERVAL
    from .roadspec import road_help

    ranges = (f"--speed {SPEED.text()}, --duration {DURATION.text()}, --dt "
              f"{STEP.text()} and at most 1/6 of the road's shortest feature per sample")
    parser = subparsers.add_parser(
        "simulate", help="time response to a bump, pothole, sine, ramp, ISO 8608 or measured road",
        description="Time response of a vehicle driving over a road at constant speed: "
        "motions, accelerations, suspension travel and tire forces.",
        epilog=_EPILOG.format(roads=road_help(), channels=channel_help(), ranges=ranges),
        formatter_class=formatter())
    add_vehicle_arguments(parser)
    parser.add_argument("--road", action="append", required=True, metavar="SPEC",
                        help="road profile, e.g. bump:height=0.05,length=0.5,start=1.0 "
                        "(repeatable: profiles add up)")
    parser.add_argument("--speed", required=True, metavar="V",
                        help=f"vehicle speed, m/s ({SPEED.text()})")
    parser.add_argument("--duration", required=True, metavar="T",
                        help=f"simulated time, s ({DURATION.text()})")
    parser.add_argument("--dt", default=SAMPLE_INTERVAL, metavar="DT",
                        help=f"sample interval, s (default {SAMPLE_INTERVAL:g}; "
                        f"{STEP.text()}, fine enough for the road)")
    parser.add_argument("--method", choices=METHODS, default="exact",
                        help="exact (matrix exponential, default), rk45 or dop853 "
                        "(Runge-Kutta, scipy solve_ivp)")
    parser.add_argument("--channel", action="append", metavar="NAME", dest="channels",
                        help="an extra or chosen output channel, e.g. body@x=1.2,y=0.4:acc, "
                        "a1.z:acc, w1L:travel (repeatable)")
    parser.add_argument("--output", metavar="CSV", type=nonempty,
                        help="write the whole response as CSV, units in the header (no "
                        "summary then)")
    add_plot_argument(parser, "a figure of the chosen channels over the road input under "
                      "the wheels")
    add_memory_argument(parser)
    parser.set_defaults(run=run)


def _check(args: argparse.Namespace) -> None:
    """The options' plausible ranges, before anything is computed."""
    from ..dynamics.limits import SPEED
    from ..dynamics.simulate import _samples

    args.speed = SPEED.check("--speed", args.speed)
    _samples(args.duration, args.dt, names=("--duration", "--dt"))
    args.duration, args.dt = float(args.duration), float(args.dt)
    if args.plot is not None:
        require_matplotlib(args.plot)


def run(args: argparse.Namespace) -> int:
    from ..derive.assembly import assemble
    from ..dynamics.channels import derived_channels, main_channels
    from ..dynamics.simulate import _samples, check_memory, check_sampling, simulate
    from .roadspec import parse_roads

    _check(args)
    vehicle = load_vehicle(args)
    road = parse_roads(args.road, vehicle)
    check_sampling(road, args.speed, args.dt, where="--dt")
    system = assemble(vehicle)
    chosen = list(dict.fromkeys(args.channels or ()))
    derived = list(derived_channels(system, vehicle))
    channels = derived + [c for c in chosen if c not in derived]
    n_t = _samples(args.duration, args.dt, names=("--duration", "--dt"))
    check_memory(n_t, system=system, n_channels=len(channels) + len(system.inputs),
                 method=args.method, names=("--duration", "--dt"))
    resp = simulate(system, road, vehicle=vehicle, speed=args.speed, duration=args.duration,
                    dt=args.dt, method=args.method, channels=channels)
    shown = chosen or list(main_channels(system, vehicle))
    title = (f"{vehicle.name or 'vehicle'} at {args.speed:g} m/s on {road.description or 'road'}"
             f", {args.method}")
    summary = check_finite(resp.summary(shown), "summary")
    if args.plot is not None:
        plot(args.plot, resp, shown, title=title)
    if args.output is not None:
        rows = write_csv(args.output, resp)
        print(f"ridecomfort: wrote {rows} samples x {len(resp.columns()[0])} columns to "
              f"{args.output}", file=sys.stderr)
    else:
        print(format_summary(resp, summary, title=title, dt=args.dt))
    return 0


def write_csv(path: str, resp) -> int:
    """Write the response (:meth:`Response.columns`, units in the header) as CSV; row count."""
    names, data = resp.columns()
    header = [with_unit(n, u) for n, u in zip(names, resp.column_units(), strict=True)]
    _write_rows(path, header, data.T)
    return data.shape[1]


def format_summary(resp, rows, *, title: str = "", dt: float | None = None) -> str:
    """The rows of :meth:`Response.summary` (peak with its time, r.m.s.) for people."""
    width = max([len(r["channel"]) for r in rows] + [7])
    lines = []
    if title:
        lines.append(title)
    lines.append(f"t = 0 ... {resp.t[-1]:g} s, {resp.t.size} samples"
                 + (f" every {dt:g} s" if dt else "") + "; r.m.s. over the whole run")
    lines.append("")
    lines.append(f"  {'channel':<{width}}  {'unit':<7}  {'peak':>11}  {'at t [s]':>8}  "
                 f"{'r.m.s.':>11}")
    for r in rows:
        lines.append(f"  {r['channel']:<{width}}  {r['unit']:<7}  {r['peak']:>11.4g}  "
                     f"{r['at_s']:>8.3f}  {r['rms']:>11.4g}")
    return "\n".join(lines)


def plot(path: str, resp, names, *, title: str, road: bool = True) -> None:
    """A figure of the channels, one panel per unit; below them the road under each wheel."""
    plt = pyplot()
    groups: dict[str, list[str]] = {}
    units = {r["channel"]: r["unit"] for r in resp.summary(names)}
    for name in names:
        groups.setdefault(units[str(name)], []).append(str(name))
    panels = len(groups) + (1 if road else 0)
    fig, axes = plt.subplots(panels, 1, sharex=True, squeeze=False,
                             figsize=(8.0, 2.2 + 1.8 * panels))
    for ax, (unit, members) in zip(axes[:, 0], groups.items(), strict=False):
        for name in members:
            ax.plot(resp.t, resp.channel(name), label=name, linewidth=0.9)
        ax.set_ylabel(f"[{unit}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", ncol=2 if len(members) > 4 else 1, loc="upper right")
    if road:
        ax = axes[-1, 0]
        for k, name in enumerate(resp.inputs):
            ax.plot(resp.t, 1e3 * resp.h[k], label=f"road under {name}", linewidth=0.9)
        ax.set_ylabel("road [mm]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", ncol=2 if len(resp.inputs) > 4 else 1, loc="upper right")
    axes[0, 0].set_title(title, fontsize="medium")
    axes[-1, 0].set_xlabel("t [s]")
    save_figure(fig, path)
