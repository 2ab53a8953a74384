"""``ridecomfort frf``: frequency response from the road to an output channel at a speed."""

from __future__ import annotations

import argparse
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
H(f) = (C - w^2 M + i w B)^-1 (Kh + i w Bh), combined over the wheels with the
wheelbase filter: every axle sees the same profile (x_front - x_j)/v later.
|H| is the channel's amplitude per metre of road height ((m/s²)/m for an
acceleration); --track picks the profile under both tracks (default), or one
track with the other flat.  With --road-class the r.m.s. of each channel to
an ISO 8608 road over [fmin, fmax] is added (left/right coherence per
--tracks; Simpson's rule in ln f, doubled until it changes by less than
1e-6).  The peak is the true peak of |H|, refined between the grid points
(a parabola in ln f, then |H| itself maximised); a peak at an end of the band
is marked as such.  The plot's phase is unwrapped.

--output FILE.csv: f, then |H| and the phase of each channel, units in the
header.  Plausible ranges: {ranges}; the points are refused up front
when their memory estimate exceeds the budget (--max-memory).

channels:
{channels}

examples:
  ridecomfort frf --example car --output-channel body.z --speed 20
  ridecomfort frf --example car --output-channel a1.z:acc --speed 25 --fmin 0.5 --fmax 30
  ridecomfort frf --example bus --output-channel body.roll --speed 15 --track left
  ridecomfort frf --example car --output-channel body@x=0.25,y=0.38:acc --speed 20 \\
      --road-class C --format json
  ridecomfort frf my-car.toml --output-channel w1L:tire_force --speed 30 --plot frf.png
"""

_WHERE = {"both": "both tracks", "left": "the left track", "right": "the right track"}

#: Convergence of the --road-class r.m.s. (largest relative change of a mean square).
RMS_RTOL = 1e-6


def register(subparsers) -> None:
    from ..dynamics.channels import channel_help
    from ..dynamics.limits import FREQUENCY, POINTS, SPEED

    ranges = (f"--speed {SPEED.text()}, --fmin and --fmax {FREQUENCY.text()},\n--points "
              f"{POINTS.text()}")
    parser = subparsers.add_parser(
        "frf", help="frequency response from the road to a channel at a speed",
        description="Frequency response (magnitude and phase) from the road profile to an "
        "output channel of a vehicle at speed V, wheelbase filter included.",
        epilog=_EPILOG.format(channels=channel_help(), ranges=ranges),
        formatter_class=formatter())
    add_vehicle_arguments(parser)
    parser.add_argument("--output-channel", action="append", metavar="NAME", dest="channels",
                        help="output channel (repeatable; default body.z), e.g. body.z, "
                        "body.pitch:acc, a1.z:acc, w1L:travel")
    parser.add_argument("--speed", required=True, metavar="V",
                        help=f"vehicle speed, m/s ({SPEED.text()})")
    parser.add_argument("--fmin", default=0.5, metavar="HZ",
                        help=f"lowest frequency, Hz (default 0.5; {FREQUENCY.text()})")
    parser.add_argument("--fmax", default=50.0, metavar="HZ",
                        help="highest frequency, Hz (default 50)")
    parser.add_argument("--points", default=200, metavar="N",
                        help=f"number of log-spaced frequencies (default 200; {POINTS.text()})")
    parser.add_argument("--track", choices=("both", "left", "right"), default="both",
                        help="where the profile is: under both tracks (default) or one")
    parser.add_argument("--road-class", metavar="CLASS",
                        help="add the r.m.s. to an ISO 8608 road of class A-H")
    parser.add_argument("--tracks", choices=("isotropic", "identical", "independent"),
                        default="isotropic",
                        help="left/right relation of the ISO 8608 road (default isotropic)")
    add_format_argument(parser, ("text", "json"))
    parser.add_argument("--output", metavar="CSV", type=nonempty,
                        help="also write the response as CSV, units in the header")
    add_plot_argument(parser, "a magnitude/phase figure")
    add_memory_argument(parser)
    parser.set_defaults(run=run)


def _check(args: argparse.Namespace) -> None:
    """The options' plausible ranges, before anything is computed."""
    from ..dynamics.limits import FREQUENCY, POINTS, SPEED
    from ..exceptions import InputError

    args.speed = SPEED.check("--speed", args.speed)
    args.fmax = FREQUENCY.check("--fmax", args.fmax)
    args.fmin = FREQUENCY.check("--fmin", args.fmin)
    if args.fmin >= args.fmax:
        raise InputError(f"--fmin: must be < --fmax, got --fmin {args.fmin:g} --fmax "
                         f"{args.fmax:g}")
    args.points = POINTS.check("--points", args.points)
    if args.road_class is not None:
        from ..road import ISO8608_CLASSES

        if args.road_class.strip().upper() not in ISO8608_CLASSES:
            raise InputError(f"--road-class: expected one of {', '.join(ISO8608_CLASSES)}, "
                             f"got {args.road_class!r}")
    if args.plot is not None:
        require_matplotlib(args.plot)


def _per_metre(unit: str) -> str:
    if not unit:
        return "1/m"
    return f"({unit})/m" if "/" in unit else f"{unit}/m"


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from ..derive.assembly import assemble
    from ..dynamics.figures import band_rms, refine_peak
    from ..dynamics.frequency import frequency_grid, road_frequency_response
    from ..dynamics.resources import frequency_bytes, require

    _check(args)
    vehicle = load_vehicle(args)
    if not vehicle.spatial and args.track != "both":
        from ..exceptions import InputError

        raise InputError(f"--track: the plane model has one track (its wheels see the mean "
                         f"of both); expected 'both', got {args.track!r}")
    system = assemble(vehicle)
    channels = args.channels or ["body.z"]
    require(frequency_bytes(args.points, n_dof=len(system.dof), n_inputs=len(system.inputs),
                            n_outputs=len(channels)),
            what=f"{args.points} frequencies of {len(channels)} channel(s)", option="--points",
            remedy="fewer --points or --output-channel")
    freqs = frequency_grid(args.fmin, args.fmax, args.points)

    def response(f):
        return road_frequency_response(system, f, speed=args.speed, outputs=channels,
                                       tracks=args.track)

    fr = response(freqs)
    H = fr.H[:, :, 0]
    mag, phase = np.abs(H), np.degrees(np.angle(H))
    rms = None
    if args.road_class is not None:
        rms = band_rms(system, args.fmin, args.fmax, speed=args.speed,
                       road_class=args.road_class, tracks=args.tracks, outputs=channels,
                       rtol=RMS_RTOL)

    out = {
        "vehicle": vehicle.name,
        "speed_m_s": args.speed,
        "track": args.track,
        "frequency_hz": freqs.tolist(),
        "channels": [],
    }
    for k, name in enumerate(fr.outputs):
        peak = refine_peak(lambda f, k=k: np.abs(response(f).H[:, k, 0]), freqs, mag[:, k])
        entry = {"name": name, "unit": _per_metre(fr.units[k]),
                 "magnitude": mag[:, k].tolist(), "phase_deg": phase[:, k].tolist(),
                 "peak": peak.to_dict()}
        if rms is not None:
            entry["rms"] = float(rms.rms[k])
            entry["rms_unit"] = fr.units[k]
        out["channels"].append(entry)
    if rms is not None:
        out["road"] = {"iso8608_class": args.road_class.strip().upper(), "tracks": args.tracks,
                       "rms_band_hz": [args.fmin, args.fmax],
                       "rms_rule": "composite Simpson in ln f",
                       "rms_points_per_decade": rms.points_per_decade,
                       "rms_rel_change": rms.rel_change}
    check_finite(out)
    if args.plot is not None:
        _plot(args.plot, freqs, out["channels"], title=f"{vehicle.name or 'vehicle'} at "
              f"{args.speed:g} m/s, road under {_WHERE[args.track]}")
    if args.output is not None:
        write_csv(args.output, *csv_table(out))
        print(f"ridecomfort: wrote {len(freqs)} frequencies to {args.output}", file=sys.stderr)
    if args.format == "json":
        print_json(out)
    else:
        print(format_text(out))
    return 0


def format_text(out: dict) -> str:
    """The frequency response as a table for people."""
    chans = out["channels"]
    lines = [f"Frequency response to the road under {_WHERE[out['track']]}: "
             f"{out['vehicle'] or 'vehicle'} at {out['speed_m_s']:g} m/s "
             "(wheelbase filter included)", ""]
    head = f"  {'f [Hz]':>9}"
    widths = []
    for c in chans:
        label = f"|{c['name']}| [{c['unit']}]"
        widths.append(max(len(label), 11))
        head += f"  {label:>{widths[-1]}}  {'phase [deg]':>11}"
    lines.append(head)
    for i, f in enumerate(out["frequency_hz"]):
        row = f"  {f:>9.4g}"
        for c, width in zip(chans, widths, strict=True):
            row += f"  {c['magnitude'][i]:>{width}.5g}  {c['phase_deg'][i]:>11.1f}"
        lines.append(row)
    lines.append("")
    for c in chans:
        p = c["peak"]
        where = (" (at the band's end: the peak may lie outside it)" if p["at_edge"] else "")
        text = (f"{c['name']}: peak |H| {p['magnitude']:.5g} {c['unit']} at "
                f"{p['frequency_hz']:.4g} Hz{where}")
        if "rms" in c:
            road = out["road"]
            text += (f"; r.m.s. {c['rms']:.4g} {c['rms_unit']} on an ISO 8608 class "
                     f"{road['iso8608_class']} road ({road['tracks']} tracks, "
                     f"{road['rms_band_hz'][0]:g}-{road['rms_band_hz'][1]:g} Hz)")
        lines.append(text)
    return "\n".join(lines)


def csv_table(out: dict) -> tuple[list[str], list[list[float]]]:
    """The response as CSV: ``f [Hz]``, then ``|name| [unit]`` and ``name:phase [deg]``."""
    header = [with_unit("f", "Hz")]
    for c in out["channels"]:
        header += [with_unit(f"|{c['name']}|", c["unit"]), with_unit(f"{c['name']}:phase", "deg")]
    rows = [[f] + [x for c in out["channels"] for x in (c["magnitude"][i], c["phase_deg"][i])]
            for i, f in enumerate(out["frequency_hz"])]
    return header, rows


def _plot(path: str, freqs, chans, *, title: str) -> None:
    """Magnitude (log-log) and phase, unwrapped (no jumps of 360 degrees), against frequency."""
    import numpy as np

    plt = pyplot()
    fig, (ax_m, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0))
    for c in chans:
        ax_m.loglog(freqs, c["magnitude"], label=f"{c['name']} [{c['unit']}]")
        ax_p.semilogx(freqs, np.degrees(np.unwrap(np.radians(c["phase_deg"]))), label=c["name"])
        ax_m.plot([c["peak"]["frequency_hz"]], [c["peak"]["magnitude"]], "v", color="grey")
    ax_m.set_ylabel("|H|")
    ax_m.set_title(title)
    ax_m.grid(True, which="both", alpha=0.3)
    ax_m.legend()
    ax_p.set_ylabel("phase, unwrapped [deg]")
    ax_p.set_xlabel("frequency [Hz]")
    ax_p.grid(True, which="both", alpha=0.3)
    save_figure(fig, path)
