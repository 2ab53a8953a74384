"""``ridecomfort simulate``: time response to a road at constant speed."""

from __future__ import annotations

import argparse
import math
import sys

from .common import (
    add_vehicle_arguments,
    formatter,
    load_vehicle,
    pyplot,
    require_matplotlib,
    save_figure,
)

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

CSV columns: t, each coordinate (m or rad), <dof>:vel and <dof>:acc per
coordinate, then w<j><side>:travel and :tire_force per wheel (compression
positive; motions and forces about static equilibrium) and any --channel.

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

#: Above this many samples a progress note goes to stderr.
_NOTE_SAMPLES = 200_000


def register(subparsers) -> None:
    from ..dynamics.channels import channel_help
    from ..dynamics.simulate import METHODS, SAMPLE_INTERVAL
    from .roadspec import road_help

    parser = subparsers.add_parser(
        "simulate", help="time response to a bump, pothole, sine, ramp, ISO 8608 or measured road",
        description="Time response of a vehicle driving over a road at constant speed: "
        "motions, accelerations, suspension travel and tire forces.",
        epilog=_EPILOG.format(roads=road_help(), channels=channel_help()),
        formatter_class=formatter())
    add_vehicle_arguments(parser)
    parser.add_argument("--road", action="append", required=True, metavar="SPEC",
                        help="road profile, e.g. bump:height=0.05,length=0.5,start=1.0 "
                        "(repeatable: profiles add up)")
    parser.add_argument("--speed", type=float, required=True, metavar="V",
                        help="vehicle speed, m/s (> 0)")
    parser.add_argument("--duration", type=float, required=True, metavar="T",
                        help="simulated time, s (> 0)")
    parser.add_argument("--dt", type=float, default=SAMPLE_INTERVAL, metavar="DT",
                        help=f"sample interval, s (default {SAMPLE_INTERVAL:g})")
    parser.add_argument("--method", choices=METHODS, default="exact",
                        help="exact (matrix exponential, default), rk45 or dop853 "
                        "(Runge-Kutta, scipy solve_ivp)")
    parser.add_argument("--channel", action="append", metavar="NAME", dest="channels",
                        help="an extra or chosen output channel, e.g. body@x=1.2,y=0.4:acc, "
                        "a1.z:acc, w1L:travel (repeatable)")
    parser.add_argument("--output", metavar="CSV", help="write the whole response as CSV "
                        "(no summary then)")
    parser.add_argument("--plot", metavar="PNG", help="write a figure of the chosen channels "
                        "(needs matplotlib: pip install 'ridecomfort[plot]')")
    parser.set_defaults(run=run)


def _check(args: argparse.Namespace) -> None:
    from ..exceptions import InputError

    for name in ("speed", "duration", "dt"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v > 0):
            unit = "m/s" if name == "speed" else "s"
            raise InputError(f"--{name}: must be a finite number > 0 ({unit}), got {v}")
    if args.plot:
        require_matplotlib()


def run(args: argparse.Namespace) -> int:
    from ..derive.assembly import assemble
    from ..dynamics.channels import derived_channels, main_channels
    from ..dynamics.simulate import simulate, time_grid
    from .roadspec import parse_roads

    _check(args)
    vehicle = load_vehicle(args)
    road = parse_roads(args.road, vehicle)
    system = assemble(vehicle)
    chosen = list(dict.fromkeys(args.channels or ()))
    derived = list(derived_channels(system, vehicle))
    channels = derived + [c for c in chosen if c not in derived]
    n_t = time_grid(args.duration, args.dt).size
    if n_t > _NOTE_SAMPLES:
        print(f"ridecomfort: simulating {n_t} samples ({args.method}) ...", file=sys.stderr)
    resp = simulate(system, road, vehicle=vehicle, speed=args.speed, duration=args.duration,
                    dt=args.dt, method=args.method, channels=channels)
    shown = chosen or list(main_channels(system, vehicle))
    title = (f"{vehicle.name or 'vehicle'} at {args.speed:g} m/s on {road.description or 'road'}"
             f", {args.method}")
    if args.plot:
        plot(args.plot, resp, shown, title=title)
    if args.output:
        rows = write_csv(args.output, resp)
        print(f"ridecomfort: wrote {rows} samples x {len(resp.columns()[0])} columns to "
              f"{args.output}", file=sys.stderr)
    else:
        print(format_summary(resp, shown, title=title, dt=args.dt))
    return 0


def write_csv(path: str, resp) -> int:
    """Write the response (columns of :meth:`Response.columns`) as CSV; returns the row count."""
    import csv

    import numpy as np

    from ..exceptions import InputError

    names, data = resp.columns()
    try:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            csv.writer(fh).writerow(names)
            np.savetxt(fh, data.T, fmt="%.10g", delimiter=",")
    except OSError as exc:
        raise InputError(f"--output: cannot write {path!r}: {exc.strerror or exc}") from None
    return data.shape[1]


def _series(resp, name: str):
    """A series of the response and its unit."""
    from ..dynamics.channels import Channel, dof_unit

    if name in resp.channels:
        return resp.channel(name), resp.units[resp.channels.index(name)]
    series = resp.channel(name)         # a coordinate, or an error naming what there is
    ch = Channel.parse(name)
    return series, dof_unit(str(ch.target), ch.quantity)


def format_summary(resp, names, *, title: str = "", dt: float | None = None) -> str:
    """Peak (largest magnitude, with its time) and r.m.s. of each channel, for people."""
    import numpy as np

    width = max([len(n) for n in names] + [7])
    lines = []
    if title:
        lines.append(title)
    lines.append(f"t = 0 ... {resp.t[-1]:g} s, {resp.t.size} samples"
                 + (f" every {dt:g} s" if dt else "") + "; r.m.s. over the whole run")
    lines.append("")
    lines.append(f"  {'channel':<{width}}  {'unit':<7}  {'peak':>11}  {'at t [s]':>8}  "
                 f"{'r.m.s.':>11}")
    for name in names:
        y, unit = _series(resp, name)
        k = int(np.argmax(np.abs(y)))
        rms = float(np.sqrt(np.mean(y**2)))
        lines.append(f"  {name:<{width}}  {unit:<7}  {y[k]:>11.4g}  {resp.t[k]:>8.3f}  "
                     f"{rms:>11.4g}")
    return "\n".join(lines)


def plot(path: str, resp, names, *, title: str) -> None:
    """A figure of the channels, one panel per unit."""
    plt = pyplot()
    groups: dict[str, list[str]] = {}
    for name in names:
        groups.setdefault(_series(resp, name)[1], []).append(name)
    fig, axes = plt.subplots(len(groups), 1, sharex=True, squeeze=False,
                             figsize=(8.0, 2.2 + 1.8 * len(groups)))
    for ax, (unit, members) in zip(axes[:, 0], groups.items(), strict=True):
        for name in members:
            ax.plot(resp.t, _series(resp, name)[0], label=name, linewidth=0.9)
        ax.set_ylabel(f"[{unit}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", ncol=2 if len(members) > 4 else 1, loc="upper right")
    axes[0, 0].set_title(title, fontsize="medium")
    axes[-1, 0].set_xlabel("t [s]")
    save_figure(fig, path)
