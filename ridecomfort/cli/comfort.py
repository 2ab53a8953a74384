"""``ridecomfort comfort``: ISO 2631-1 comfort figures at the seats and body points on a road."""

from __future__ import annotations

import argparse
import math
import sys

from .common import (
    add_format_argument,
    add_memory_argument,
    add_plot_argument,
    add_vehicle_arguments,
    check_finite,
    formatter,
    load_vehicle,
    nonempty,
    print_json,
    pyplot,
    require_matplotlib,
    save_figure,
    with_unit,
    write_csv,
)

_EPILOG = """\
Every point gets its weighted r.m.s. a_w (ISO 2631-1:1997, 6.1; vertical
acceleration weighted by Wk; with --rotational also the roll and pitch
accelerations at a seat, weighted by We, combined with the comfort factors
0.63 and 0.40 m/rad into a_v, 6.5), the VDV for --duration (6.3.2, not
divided by the duration), and the comfort reactions of Annex C that a_v
falls in (the bands overlap, so one or two).

--method frequency (default on an iso8608 road): exact for the random road,
  a_w^2 = integral over 0.5-80 Hz of |W(f)|^2 S_a(f) df, S_a from the
  frequency response with the wheelbase filter and the road's PSD and
  left/right coherence; VDV = 3^(1/4) a_w T^(1/4) (Gaussian signal).  No
  crest factor or MTVV (they need a time history).
--method time (default on any other road): simulated at the speed, weighted
  exactly (FFT), the start transient dropped on a stationary road (iso8608,
  sine; --settle), then a_w, MTVV (1 s), VDV and crest factor over
  --duration.  On a random road the statistical error of a_w for the record
  length is shown (1/(2 sqrt(B_e T)), B_e the weighted PSD's bandwidth).

points (--at, repeatable; default every one-point added mass, the seats, else
the body CG):
{points}

speeds (--speed): V, or START:STOP:STEP (a sweep, STOP included), or V1,V2,...

plausible ranges: {ranges}; the time method's
samples are refused up front when their memory estimate exceeds the budget
(--max-memory).  A wheel whose total tire force (static load + dynamic)
goes below zero in the time method is named in a warning (lift-off).

--output FILE.csv: one row per point, axis and speed, units in the header.

roads (--road SHAPE:name=value,...):
{roads}

examples:
  ridecomfort comfort --example car --road iso8608:class=C --speed 20
  ridecomfort comfort --example car --road iso8608:class=C --speed 20 --at a1 \\
      --at body@x=1.2,y=0.4 --rotational --format json
  ridecomfort comfort --example bus --road iso8608:class=B --speed 10:30:5 --plot sweep.png
  ridecomfort comfort --example car --road iso8608:class=C,seed=3 --speed 20 --method time \\
      --duration 120
  ridecomfort comfort --example car --road bump:height=0.08,length=0.6,start=2 --speed 8 \\
      --duration 5
"""

#: Most speeds of one sweep.
MAX_SPEEDS = 200


def register(subparsers) -> None:
    from ..comfort import DURATION, TIME_STEP
    from ..dynamics import limits
    from .points import AT_HELP
    from .roadspec import road_help

    ranges = (f"--speed {limits.SPEED.text()}, --duration {limits.DURATION.text()}, "
              f"--settle {limits.SETTLE.text()},\n--dt {limits.STEP.low:g} to 0.005 s (2.5 "
              "samples per period of 80 Hz) and fine enough for the road")
    parser = subparsers.add_parser(
        "comfort", help="ISO 2631-1 comfort (a_w, VDV, crest factor, Annex C) on a road",
        description="ISO 2631-1 ride comfort at the seats and chosen body points of a "
        "vehicle driving over a road: exactly in the frequency domain on an ISO 8608 "
        "random road, or from a simulated time history.",
        epilog=_EPILOG.format(roads=road_help(), points=AT_HELP, ranges=ranges),
        formatter_class=formatter())
    add_vehicle_arguments(parser)
    parser.add_argument("--road", action="append", required=True, metavar="SPEC",
                        help="road, e.g. iso8608:class=C or bump:height=0.05,length=0.5 "
                        "(repeatable: profiles add up; time method then)")
    parser.add_argument("--speed", required=True, metavar="V",
                        help=f"speed in m/s ({limits.SPEED.text()}), or a sweep "
                        "START:STOP:STEP or V1,V2,...")
    parser.add_argument("--at", action="append", metavar="POINT",
                        help="where: a1, 'driver seat', body, body@x=1.2,y=0.4 (repeatable)")
    parser.add_argument("--rotational", action="store_true",
                        help="also roll and pitch at the seats (We, k = 0.63, 0.40 m/rad)")
    parser.add_argument("--duration", default=DURATION, metavar="T",
                        help="exposure for the VDV, and the record length of the time method, "
                        f"s (default {DURATION:g}; {limits.DURATION.text()})")
    parser.add_argument("--method", choices=("frequency", "time"),
                        help="frequency (exact, random roads; default there) or time "
                        "(simulation; default on other roads)")
    parser.add_argument("--dt", metavar="DT",
                        help=f"time method: sample interval, s (default {TIME_STEP:g}, finer "
                        "when the road needs it; at most 0.005)")
    parser.add_argument("--settle", metavar="S",
                        help="time method: simulated time dropped before the record, s "
                        "(default: until the start transient has decayed 1000-fold on a "
                        "stationary road, 0 on a bump, pothole, ramp or measured road)")
    parser.add_argument("--integrator", choices=("exact", "rk45", "dop853"), default="exact",
                        help="time method: simulate's method (default exact)")
    add_format_argument(parser, ("text", "json"))
    parser.add_argument("--output", metavar="CSV", type=nonempty,
                        help="also write the figures as CSV, one row per point, axis and "
                        "speed, units in the header")
    add_plot_argument(parser, "a figure: weighted PSD (frequency), weighted acceleration "
                      "(time) or a_w against speed (sweep)")
    add_memory_argument(parser)
    parser.set_defaults(run=run)


def parse_speeds(text: str) -> list[float]:
    """``V``, ``START:STOP:STEP`` (STOP included when on the grid) or ``V1,V2,...``, m/s."""
    from ..dynamics.limits import SPEED
    from ..exceptions import InputError
    from ..model.validate import finite

    raw = str(text).strip()

    def number(part: str, what: str) -> float:
        return finite(f"--speed: {what}", part.strip(), unit="m/s")

    def speed(v: float) -> float:
        return SPEED.check("--speed", v)

    if ":" in raw:
        parts = raw.split(":")
        if len(parts) != 3:
            raise InputError(f"--speed: a sweep is START:STOP:STEP, got {raw!r}")
        start, stop, step = (number(p, w) for p, w in zip(parts, ("START", "STOP", "STEP"),
                                                         strict=True))
        if start <= 0:
            raise InputError(f"--speed: START must be > 0 (m/s), got {start:g}")
        if step <= 0:
            raise InputError(f"--speed: STEP must be > 0 (m/s), got {step:g}")
        if stop < start:
            raise InputError(f"--speed: STOP must be >= START = {start:g}, got {stop:g}")
        speed(start)
        speed(stop)
        count = math.floor((stop - start) / step + 1e-9) + 1
        if count > MAX_SPEEDS:
            raise InputError(f"--speed: the sweep has {count:.3g} speeds, more than "
                             f"{MAX_SPEEDS}")
        return [start + k * step for k in range(count)]
    speeds = [number(p, "a speed") for p in raw.split(",")]
    for v in speeds:
        if v <= 0:
            raise InputError(f"--speed: must be > 0 (m/s), got {v:g}")
        speed(v)
    if len(speeds) > MAX_SPEEDS:
        raise InputError(f"--speed: {len(speeds)} speeds, more than {MAX_SPEEDS}")
    return speeds


def _check(args: argparse.Namespace) -> None:
    """The options' plausible ranges, before anything is computed."""
    from ..comfort.time_domain import check_time_step
    from ..dynamics.limits import DURATION, SETTLE

    args.duration = DURATION.check("--duration", args.duration)
    if args.dt is not None:
        args.dt = check_time_step(args.dt, where="--dt")
    if args.settle is not None:
        args.settle = SETTLE.check("--settle", args.settle)
    if args.plot is not None:
        require_matplotlib(args.plot)


def _check_time_method(args, system, road, speeds, points) -> float | None:
    """The time method's dt per speed checked for the road, the samples for the budget."""
    from ..comfort.points import report_channels
    from ..comfort.time_domain import record_step
    from ..dynamics.simulate import check_memory
    from ..exceptions import InputError

    steps = [record_step(road, v, args.dt, where="--dt") for v in speeds]
    step = min(steps)
    if step > args.duration:
        raise InputError(f"--dt: must be <= --duration = {args.duration:g} s, got {step:g}")
    settle = args.settle or 0.0
    samples = (args.duration + settle) / step + 1
    channels = len(report_channels(points)[0])
    check_memory(samples, system=system, n_channels=channels + len(system.inputs),
                 method=args.integrator, names=("--duration", "--dt"),
                 extra=64.0 * channels * samples * len(speeds))
    return args.dt


def run(args: argparse.Namespace) -> int:
    from ..comfort.report import comfort_report, speed_sweep
    from ..derive.assembly import assemble
    from ..exceptions import InputError
    from .points import parse_points
    from .roadspec import parse_roads

    _check(args)
    speeds = parse_speeds(args.speed)
    vehicle = load_vehicle(args)
    road = parse_roads(args.road, vehicle)
    method = args.method or ("frequency" if road.spectrum is not None else "time")
    if method == "frequency" and road.spectrum is None:
        raise InputError("--method frequency: needs one random road (--road iso8608:...); a "
                         "deterministic or combined road has no PSD, use --method time")
    points = parse_points(args.at, vehicle, rotational=args.rotational)
    system = assemble(vehicle)
    options = {}
    if method == "time":
        dt = _check_time_method(args, system, road, speeds, points)
        options = {"dt": dt, "settle": args.settle, "integrator": args.integrator}
    if len(speeds) == 1 and ":" not in args.speed:
        report = comfort_report(system, road, vehicle=vehicle, speed=speeds[0], method=method,
                                duration=args.duration, points=points, **options)
        out = check_finite(report_json(report))
        if args.plot is not None:
            _plot_report(args.plot, report)
        text = format_report(out)
    else:
        sweep = speed_sweep(system, road, vehicle=vehicle, speeds=speeds, method=method,
                            duration=args.duration, points=points, **options)
        out = check_finite(sweep_json(sweep))
        if args.plot is not None:
            _plot_sweep(args.plot, out)
        text = format_sweep(out)
    if args.output is not None:
        header, rows = csv_rows(out)
        write_csv(args.output, header, rows)
        print(f"ridecomfort: wrote {len(rows)} rows to {args.output}", file=sys.stderr)
    if args.format == "json":
        print_json(out)
    else:
        print(text)
    return 0


def csv_rows(out: dict) -> tuple[list[str], list[list]]:
    """The figures of a report or sweep (their JSON form) as CSV: header with units, rows."""
    sweep = out["kind"] == "sweep"
    speeds = out["speeds_m_s"] if sweep else [out["speed_m_s"]]
    header = [with_unit("speed", "m/s"), "point", "axis", "weighting", "unit",
              with_unit("a_w", "unit"), with_unit("vdv", "unit s^0.25"),
              with_unit("mtvv", "unit"), "crest_factor", with_unit("factor", "1 or m/rad"),
              with_unit("a_v", "m/s²"), "comfort"]
    rows = []
    for i, v in enumerate(speeds):
        for p in out["points"]:
            for a in p["axes"]:
                def pick(x, i=i):
                    return x[i] if sweep else x

                rows.append([v, p["name"], a["axis"], a["weighting"], a["unit"],
                             _cell(pick(a["a_w"])),
                             _cell(pick(a["vdv"])), _cell(pick(a["mtvv"])),
                             _cell(pick(a["crest_factor"])), a["factor"],
                             _cell(pick(p["a_v"])), "; ".join(pick(p["reactions"]))])
    return header, rows


def _cell(x) -> str:
    return "" if x is None else f"{x:.10g}"


# --------------------------------------------------------------------------- JSON

def _f(x: float) -> float | None:
    """A float for JSON: nan and inf become null."""
    x = float(x)
    return x if math.isfinite(x) else None


_AXIS_FIELDS = ("a_w", "vdv", "mtvv", "peak", "crest_factor", "bandwidth_hz", "a_w_rel_std",
                "vdv_rel_std")


def report_json(report) -> dict:
    """The report as plain data (``nan`` as ``None``)."""
    points = []
    for p in report.points:
        axes = []
        for a in p.axes:
            entry = {"axis": a.axis, "channel": a.channel, "unit": a.unit,
                     "weighting": a.weighting, "factor": a.factor}
            entry.update({k: _f(getattr(a, k)) for k in _AXIS_FIELDS})
            entry["additional_methods"] = list(a.additional_methods)
            axes.append(entry)
        points.append({"name": p.point.name, "description": p.point.description,
                       "position": p.point.position, "a_v": _f(p.a_v),
                       "reactions": list(p.reactions), "axes": axes})
    grid = record = None
    if report.grid is not None:
        g = report.grid
        grid = {"band_hz": list(g.band_hz), "breakpoints_hz": list(g.breakpoints_hz),
                "rule": "composite Simpson in ln f", "points_per_decade": g.points_per_decade,
                "points": g.points, "rel_change": _f(g.rel_change),
                "out_of_band": dict(zip(report.channels, map(_f, g.out_of_band), strict=True))}
    if report.record is not None:
        r = report.record
        record = {"dt_s": r.dt, "fs_hz": r.fs, "settle_s": r.settle, "samples": r.samples,
                  "integrator": r.integrator}
    return {"kind": "report", "vehicle": report.vehicle, "road": report.road,
            "method": report.method, "speed_m_s": report.speed, "duration_s": report.duration,
            "grid": grid, "record": record, "points": points,
            "lift_off": None if report.lift_off is None else dict(report.lift_off)}


def sweep_json(sweep) -> dict:
    """A speed sweep as plain data: per point and axis, each figure against speed."""
    first = sweep.reports[0]
    points = []
    for k, p in enumerate(first.points):
        per = [r.points[k] for r in sweep.reports]
        axes = []
        for j, a in enumerate(p.axes):
            entry = {"axis": a.axis, "channel": a.channel, "unit": a.unit,
                     "weighting": a.weighting, "factor": a.factor}
            for name in ("a_w", "vdv", "mtvv", "crest_factor", "a_w_rel_std"):
                entry[name] = [_f(getattr(q.axes[j], name)) for q in per]
            axes.append(entry)
        points.append({"name": p.point.name, "description": p.point.description,
                       "position": p.point.position, "a_v": [_f(q.a_v) for q in per],
                       "reactions": [list(q.reactions) for q in per], "axes": axes})
    return {"kind": "sweep", "vehicle": first.vehicle, "road": first.road,
            "method": first.method, "duration_s": first.duration,
            "speeds_m_s": [float(v) for v in sweep.speeds], "points": points,
            "lift_off": [None if r.lift_off is None else dict(r.lift_off)
                         for r in sweep.reports]}


# --------------------------------------------------------------------------- text

def _g(x, digits: int = 4) -> str:
    return "-" if x is None else f"{x:.{digits}g}"


def _label(p: dict) -> str:
    return p["name"] if p["description"] == p["name"] or p["name"].startswith("body") \
        else f"{p['name']} {p['description']}"


def _table(header: list[str], rows: list[list[str]], right: set[int]) -> list[str]:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h)
              for i, h in enumerate(header)]

    def line(cells):
        parts = [c.rjust(w) if i in right else c.ljust(w)
                 for i, (c, w) in enumerate(zip(cells, widths, strict=True))]
        return "  " + "  ".join(parts).rstrip()

    return [line(header)] + [line(r) for r in rows]


def format_report(out: dict) -> str:
    """The report as a table per point for people."""
    from ..comfort import ISO2631_BAND_HZ

    v = out["speed_m_s"]
    how = "frequency domain (exact for the random road)" if out["method"] == "frequency" \
        else "time domain (simulated)"
    lines = [f"Ride comfort (ISO 2631-1): {out['vehicle'] or 'vehicle'} at {v:g} m/s "
             f"({v * 3.6:.4g} km/h) on {out['road'] or 'the road'}, {how}", ""]
    T = out["duration_s"]
    header = ["point", "axis", "weighting", "a_w", "VDV", "MTVV", "crest", "comfort (Annex C)"]
    rows = []
    for p in out["points"]:
        label = _label(p)
        for k, a in enumerate(p["axes"]):
            unit = a["unit"]
            reactions = ", ".join(p["reactions"]) if len(p["axes"]) == 1 else ""
            rows.append([label if k == 0 else "", a["axis"], a["weighting"],
                         f"{_g(a['a_w'])} {unit}", f"{_g(a['vdv'])}", _g(a["mtvv"]),
                         _g(a["crest_factor"], 3), reactions])
        if len(p["axes"]) > 1:
            rows.append(["", "a_v", "k: " + ", ".join(f"{a['factor']:g}" for a in p["axes"]),
                         f"{_g(p['a_v'])} m/s²", "", "", "", ", ".join(p["reactions"])])
    lines += _table(header, rows, right={3, 4, 5, 6})
    lines.append("")
    lines.append(f"VDV in m/s^1.75 (rad/s^1.75 for rotation) over T = {T:g} s"
                 + (", Gaussian estimate 3^(1/4) a_w T^(1/4)" if out["method"] == "frequency"
                    else ""))
    if out["grid"] is not None:
        g = out["grid"]
        oob = max((x for x in g["out_of_band"].values() if x is not None), default=0.0)
        lo, hi = ISO2631_BAND_HZ
        lines.append(f"band {g['band_hz'][0]:g}-{g['band_hz'][1]:.4g} Hz (ISO 2631-1's "
                     f"{lo:g}-{hi:g} Hz within the road's band); {g['rule']}, "
                     f"{g['points_per_decade']}"
                     f" points per decade ({g['points']} points), a_w² changed by "
                     f"{g['rel_change']:.1e} on the last doubling; the road band outside it "
                     f"adds at most {100 * oob:.2g} % to a_w²")
    if out["record"] is not None:
        r = out["record"]
        lines.append(f"simulated ({r['integrator']}) at {r['fs_hz']:g} Hz; {r['settle_s']:.4g} s "
                     f"of start transient dropped, then {r['samples']} samples")
        errs = [(p, a) for p in out["points"] for a in p["axes"] if a["a_w_rel_std"] is not None]
        if errs:
            text = ", ".join(f"{p['name']} {a['axis']} {100 * a['a_w_rel_std']:.2g} %"
                             for p, a in errs)
            lines.append(f"statistical error of a_w over {T:g} s (1 sigma, Gaussian "
                         f"1/(2 sqrt(B_e T))): {text}")
        for p in out["points"]:
            for a in p["axes"]:
                if a["additional_methods"]:
                    lines.append(f"{p['name']} {a['axis']}: additional methods advised (ISO "
                                 f"2631-1 6.3.3): {'; '.join(a['additional_methods'])}")
    if out.get("lift_off"):
        lines.append("lift-off (total tire force below zero): " + ", ".join(
            f"{w} at t = {t:.4g} s" for w, t in out["lift_off"].items()))
    return "\n".join(lines)


def format_sweep(out: dict) -> str:
    """a_w (and VDV, crest factor) against speed, one row per speed and point."""
    how = "frequency domain" if out["method"] == "frequency" else "time domain"
    lines = [f"Ride comfort (ISO 2631-1) against speed: {out['vehicle'] or 'vehicle'} on "
             f"{out['road'] or 'the road'}, {how}, VDV over {out['duration_s']:g} s", ""]
    header = ["speed [m/s]", "km/h", "point", "a_w [m/s²]", "VDV", "crest", "a_v", "comfort"]
    rows = []
    for i, v in enumerate(out["speeds_m_s"]):
        for j, p in enumerate(out["points"]):
            z = p["axes"][0]
            rows.append([f"{v:g}" if j == 0 else "", f"{3.6 * v:.4g}" if j == 0 else "",
                         _label(p), _g(z["a_w"][i]), _g(z["vdv"][i]),
                         _g(z["crest_factor"][i], 3), _g(p["a_v"][i]),
                         ", ".join(p["reactions"][i])])
    lines += _table(header, rows, right={0, 1, 3, 4, 5, 6})
    return "\n".join(lines)


# --------------------------------------------------------------------------- plots

def _plot_report(path: str, report) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    a_w = {a.channel: a.a_w for p in report.points for a in p.axes}
    title = f"{report.vehicle or 'vehicle'} at {report.speed:g} m/s on {report.road}"
    if report.method == "frequency":
        for k, ch in enumerate(report.channels):
            ax.loglog(report.freqs_hz, report.weighted_psd[:, k],
                      label=f"{ch} (a_w {a_w[ch]:.3g})")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("weighted PSD [(m/s²)²/Hz; rotation (rad/s²)²/Hz]")
    else:
        for k, ch in enumerate(report.channels):
            ax.plot(report.t, report.weighted[k], lw=0.6, label=f"{ch} (a_w {a_w[ch]:.3g})")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("weighted acceleration [m/s²; rotation rad/s²]")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, path)


def _plot_sweep(path: str, out: dict) -> None:
    from ..comfort.metrics import COMFORT_BANDS

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    v = out["speeds_m_s"]
    top = 0.0
    for p in out["points"]:
        y = [math.nan if x is None else x for x in p["axes"][0]["a_w"]]
        top = max([top] + [x for x in y if math.isfinite(x)])
        ax.plot(v, y, marker="o", label=_label(p))
    for band in COMFORT_BANDS:
        if 0 < band.lower <= 1.2 * top:
            ax.axhline(band.lower, color="grey", lw=0.6, ls="--")
            ax.text(v[0], band.lower, f" {band.label} >", fontsize=7, va="bottom",
                    color="grey")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("a_w [m/s²] (Wk)")
    ax.set_title(f"{out['vehicle'] or 'vehicle'} on {out['road']} ({out['method']} domain)",
                 fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, path)
