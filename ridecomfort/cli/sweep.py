"""``ridecomfort sweep``: a metric over a grid or random design of the file's own keys."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .cluster import CLUSTER_HELP, add_cluster_arguments, client_for, positive_int, progress_bar
from .common import (
    add_vehicle_arguments,
    formatter,
    print_json,
    pyplot,
    require_matplotlib,
    save_figure,
)

_EPILOG = """\
Each point is the vehicle file with the --set keys changed, checked like the
file itself (a bad value names its key and the point), assembled by the
paper's block pattern, and evaluated:

metrics (--metric):
  modes          undamped natural frequencies f:<mode> [Hz], each mode named by its
                 dominant coordinate at the file's values and tracked from point to
                 point by the MAC of its shape (mac_min: the weakest match of a point)
  damping        damped modes: fd:<mode>, fn:<mode> [Hz], zeta:<mode>
  a_w            ISO 2631-1 a_w at the seats (or --at) on --road at --speed [m/s²]
  static         wheel loads load:<wheel> [N], the body's static sag and attitude
  peak:CHANNEL   largest magnitude and r.m.s. of a channel over --duration on --road
                 at --speed, e.g. peak:body.z:acc, peak:w1L:travel, peak:w2R:tire_force;
                 lift_off: 1 where a wheel's tire force went below zero

values (--set KEY=VALUES, repeatable; without --samples a grid of every combination):
{sets}

output: CSV (default; units in the header) or JSON (--format, or the ending of
--output), one row per point; --plot draws a line per column for one varied key,
a heat map of --plot-column for two.

{cluster}

examples:
  ridecomfort sweep --example car --set 'axle[1].damper=1000:4000:7' --metric damping
  ridecomfort sweep car.toml --set 'axle[1].spring=2e4:6e4:9' \\
      --set 'axle[2].spring=2e4:6e4:9' --metric modes --plot modes.png --plot-column f:body.z
  ridecomfort sweep --example car --set 'added_mass[1].spring=3e4:9e4:5' --metric a_w \\
      --road iso8608:class=C --speed 20 -o seat.csv
  ridecomfort sweep --example truck-8-wheel --set 'body.mass=normal(9000,800)' \\
      --set 'axle[1].damper=loguniform(5e3,3e4)' --samples 2000 --seed 1 --workers 2 -o t.json
  ridecomfort sweep --example car --set 'axle[1].damper=1000:4000:4' \\
      --metric peak:body.z:acc --road bump:height=0.05,length=0.5,start=1 --speed 10 \\
      --duration 3
"""


def register(sub) -> None:
    from .designspec import SET_HELP

    p = sub.add_parser(
        "sweep", help="a metric (modes, damping, a_w, static, peak) over a design of the "
        "file's keys", description="Vary keys of the vehicle file over a grid or random "
        "samples and compute a metric at every point; modes keep their names.",
        epilog=_EPILOG.format(sets=SET_HELP, cluster=CLUSTER_HELP),
        formatter_class=formatter())
    add_vehicle_arguments(p)
    p.add_argument("--set", action="append", dest="sets", metavar="KEY=VALUES", required=True,
                   help="a key path and its values, e.g. 'axle[1].damper=1000:4000:7' "
                   "(repeatable)")
    p.add_argument("--metric", default="modes",
                   help="modes (default), damping, a_w, static or peak:CHANNEL")
    p.add_argument("--samples", type=positive_int, metavar="N",
                   help="a random design of N points instead of a grid")
    p.add_argument("--seed", type=int, default=0, help="seed of --samples, >= 0 (default 0)")
    p.add_argument("--road", action="append", metavar="SPEC",
                   help="road of a_w and peak, e.g. iso8608:class=C (repeatable: they add up)")
    p.add_argument("--speed", type=float, metavar="V", help="speed of a_w and peak, m/s")
    p.add_argument("--duration", type=float, metavar="T",
                   help="simulated time of peak, s")
    p.add_argument("--dt", type=float, default=1e-3, metavar="DT",
                   help="sample interval of peak, s (default 0.001)")
    p.add_argument("--at", action="append", metavar="POINT",
                   help="where a_w is taken (as in 'comfort --at'; default the seats)")
    p.add_argument("--format", choices=("csv", "json"),
                   help="output format (default: from the ending of --output, else csv)")
    p.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")
    p.add_argument("--plot", metavar="PNG", help="a figure (needs matplotlib)")
    p.add_argument("--plot-column", metavar="NAME",
                   help="the column of a heat map (default the first of the metric)")
    add_cluster_arguments(p)
    p.set_defaults(run=run)


def _format(args: argparse.Namespace) -> str:
    from ..exceptions import InputError

    ending = Path(args.output).suffix.lower().lstrip(".") if args.output else ""
    if args.format and ending in ("csv", "json") and ending != args.format:
        raise InputError(f"--output: the ending .{ending} names another format than "
                         f"--format {args.format}")
    return args.format or (ending if ending in ("csv", "json") else "csv")


def _source(args: argparse.Namespace):
    """The description as the file gives it (FILE, or the example's TOML)."""
    import tomllib

    from ..examples import example_text
    from ..exceptions import InputError
    from .common import DEFAULT_EXAMPLE

    if args.file and args.example:
        raise InputError("give either FILE or --example, not both")
    if args.file:
        return args.file
    return tomllib.loads(example_text(args.example or DEFAULT_EXAMPLE))


def run(args: argparse.Namespace) -> int:
    from ..derive.family import check_seed
    from ..design import KeyPath, description, sweep
    from ..exceptions import InputError
    from ..model.vehicle import Vehicle
    from .designspec import parse_design, parse_metric

    fmt = _format(args)
    if args.plot:
        require_matplotlib()
    seed = check_seed(args.seed, "--seed")
    data = description(_source(args))
    vehicle = Vehicle.from_dict(data)
    keys = [s.partition("=")[0].strip() for s in args.sets]
    nominal = {}
    for k in keys:
        try:
            nominal[k] = KeyPath.parse(k).value(data)
        except InputError as exc:
            raise InputError(f"--set {exc}") from None
    design = parse_design(args.sets, samples=args.samples, seed=seed, nominal=nominal)
    road = None
    if args.road:
        from .roadspec import parse_roads

        road = parse_roads(args.road, vehicle)
    for name in ("speed", "duration", "dt"):
        v = getattr(args, name)
        if v is not None and not v > 0:
            raise InputError(f"--{name}: must be > 0, got {v}")
    points = None
    if args.at:
        from .points import parse_points

        points = tuple(parse_points(args.at, vehicle))
    if args.plot:
        varied = sum(len(set(design.points[:, j])) > 1 for j in range(len(design.keys)))
        if varied not in (1, 2):
            raise InputError(f"--plot: draws one or two varied keys, got {varied}")
    metric = parse_metric(args.metric, road=road, speed=args.speed,
                          duration=args.duration, dt=args.dt, points=points)
    t0 = time.perf_counter()
    with client_for(args) as client:
        result = sweep(data, design, metric, client=client, progress=progress_bar("points"))
    seconds = time.perf_counter() - t0
    text = result.to_csv() if fmt == "csv" else None
    if args.plot:
        plot(args.plot, result, column=args.plot_column, title=f"{vehicle.name}: {metric}")
    if args.output:
        try:
            with open(args.output, "w", encoding="utf-8") as fh:
                if text is not None:
                    fh.write(text)
                else:
                    import json

                    json.dump(result.to_dict(), fh, indent=2, allow_nan=False)
                    fh.write("\n")
        except OSError as exc:
            raise InputError(f"--output: cannot write {args.output!r}: "
                             f"{exc.strerror or exc}") from None
        print(f"ridecomfort: {result.n_points} points ({design.kind}), metric {metric}, "
              f"{len(result.columns)} columns, in {seconds:.1f} s: written to {args.output}",
              file=sys.stderr)
    elif text is not None:
        sys.stdout.write(text)
    else:
        print_json(result.to_dict())
    return 0


def plot(path: str, result, *, column: str | None = None, title: str = "") -> None:
    """One varied key: a line (grid) or dots (random) per column; two: a heat map or dots."""
    import numpy as np

    from ..exceptions import InputError

    varied = [j for j in range(len(result.keys)) if len(set(result.points[:, j])) > 1]
    shown = [c for c in result.columns if c != "mac_min"]
    if column is not None and column not in result.columns:
        raise InputError(f"--plot-column: expected one of {', '.join(shown)}, got {column!r}")
    if len(varied) not in (1, 2):
        raise InputError(f"--plot: draws one or two varied keys, got {len(varied)}")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    label = result.header()
    if len(varied) == 1:
        j = varied[0]
        x = result.points[:, j]
        order = x.argsort(kind="stable")
        for name in [column] if column else shown:
            y = result.column(name)[order]
            if result.design.kind == "grid":
                ax.plot(x[order], y, marker=".", label=name)
            else:
                ax.plot(x[order], y, ".", markersize=3, label=name)
        ax.set_xlabel(label[j])
        unit = {result.units[result.columns.index(c)] for c in ([column] if column else shown)}
        ax.set_ylabel(f"[{unit.pop()}]" if len(unit) == 1 else "")
        ax.legend(fontsize="small", ncol=2 if len(shown) > 8 else 1)
        ax.grid(True, alpha=0.3)
    else:
        a, b = varied
        name = column or shown[0]
        z = result.column(name)
        k = len(result.keys) + result.columns.index(name)
        if result.design.kind == "grid":
            shape = (result.design.shape[a], result.design.shape[b])
            xs = result.points[:, b].reshape(shape)[0]
            ys = result.points[:, a].reshape(shape)[:, 0]
            ix, iy = np.argsort(xs, kind="stable"), np.argsort(ys, kind="stable")
            Z = z.reshape(shape)[iy][:, ix]
            mesh = ax.pcolormesh(xs[ix], ys[iy], Z, shading="nearest")
        else:
            mesh = ax.scatter(result.points[:, b], result.points[:, a], c=z, s=8)
        fig.colorbar(mesh, ax=ax, label=label[k])
        ax.set_xlabel(label[b])
        ax.set_ylabel(label[a])
    ax.set_title(title, fontsize="medium")
    save_figure(fig, path)
