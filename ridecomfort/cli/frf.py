"""``ridecomfort frf``: frequency response from the road to an output channel at a speed."""

from __future__ import annotations

import argparse
import math

from .common import (
    add_format_argument,
    add_vehicle_arguments,
    formatter,
    load_vehicle,
    print_json,
    pyplot,
    require_matplotlib,
    save_figure,
)

_EPILOG = """\
H(f) = (C - w^2 M + i w B)^-1 (Kh + i w Bh), combined over the wheels with the
wheelbase filter: every axle sees the same profile (x_front - x_j)/v later.
|H| is the channel's amplitude per metre of road height ((m/s²)/m for an
acceleration); --track picks the profile under both tracks (default), or one
track with the other flat.  With --road-class the r.m.s. of each channel to
an ISO 8608 road over [fmin, fmax] is added (left/right coherence per
--tracks, integrated on a fine linear grid).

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

#: Points of the linear grid the r.m.s. is integrated on.
RMS_POINTS = 8001


def register(subparsers) -> None:
    from ..dynamics.channels import channel_help

    parser = subparsers.add_parser(
        "frf", help="frequency response from the road to a channel at a speed",
        description="Frequency response (magnitude and phase) from the road profile to an "
        "output channel of a vehicle at speed V, wheelbase filter included.",
        epilog=_EPILOG.format(channels=channel_help()), formatter_class=formatter())
    add_vehicle_arguments(parser)
    parser.add_argument("--output-channel", action="append", metavar="NAME", dest="channels",
                        help="output channel (repeatable; default body.z), e.g. body.z, "
                        "body.pitch:acc, a1.z:acc, w1L:travel")
    parser.add_argument("--speed", type=float, required=True, metavar="V",
                        help="vehicle speed, m/s (> 0)")
    parser.add_argument("--fmin", type=float, default=0.5, metavar="HZ",
                        help="lowest frequency, Hz (default 0.5)")
    parser.add_argument("--fmax", type=float, default=50.0, metavar="HZ",
                        help="highest frequency, Hz (default 50)")
    parser.add_argument("--points", type=int, default=200, metavar="N",
                        help="number of log-spaced frequencies (default 200)")
    parser.add_argument("--track", choices=("both", "left", "right"), default="both",
                        help="where the profile is: under both tracks (default) or one")
    parser.add_argument("--road-class", metavar="CLASS",
                        help="add the r.m.s. to an ISO 8608 road of class A-H")
    parser.add_argument("--tracks", choices=("isotropic", "identical", "independent"),
                        default="isotropic",
                        help="left/right relation of the ISO 8608 road (default isotropic)")
    add_format_argument(parser, ("text", "json"))
    parser.add_argument("--plot", metavar="PNG", help="write a magnitude/phase figure "
                        "(needs matplotlib: pip install 'ridecomfort[plot]')")
    parser.set_defaults(run=run)


def _check(args: argparse.Namespace) -> None:
    from ..exceptions import InputError

    if not (math.isfinite(args.speed) and args.speed > 0):
        raise InputError(f"--speed: must be a finite number > 0 (m/s), got {args.speed}")
    if not (math.isfinite(args.fmin) and args.fmin > 0):
        raise InputError(f"--fmin: must be a finite number > 0 (Hz), got {args.fmin}")
    if not math.isfinite(args.fmax):
        raise InputError(f"--fmax: must be a finite number (Hz), got {args.fmax}")
    if args.fmin >= args.fmax:
        raise InputError(f"--fmin: must be < --fmax, got --fmin {args.fmin} --fmax {args.fmax}")
    if args.points < 2:
        raise InputError(f"--points: must be >= 2, got {args.points}")
    if args.road_class is not None:
        from ..road import ISO8608_CLASSES

        if args.road_class.strip().upper() not in ISO8608_CLASSES:
            raise InputError(f"--road-class: expected one of {', '.join(ISO8608_CLASSES)}, "
                             f"got {args.road_class!r}")
    if args.plot:
        require_matplotlib()


def _per_metre(unit: str) -> str:
    if not unit:
        return "1/m"
    return f"({unit})/m" if "/" in unit else f"{unit}/m"


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from ..derive.assembly import assemble
    from ..dynamics.frequency import frequency_grid, iso8608_response, road_frequency_response

    _check(args)
    vehicle = load_vehicle(args)
    if not vehicle.spatial and args.track != "both":
        from ..exceptions import InputError

        raise InputError(f"--track: the plane model has one track (its wheels see the mean "
                         f"of both); expected 'both', got {args.track!r}")
    system = assemble(vehicle)
    channels = args.channels or ["body.z"]
    freqs = frequency_grid(args.fmin, args.fmax, args.points)
    fr = road_frequency_response(system, freqs, speed=args.speed, outputs=channels,
                                 tracks=args.track)
    H = fr.H[:, :, 0]
    mag, phase = np.abs(H), np.degrees(np.angle(H))
    rms = None
    if args.road_class is not None:
        fine = frequency_grid(args.fmin, args.fmax, RMS_POINTS, spacing="linear")
        rms = iso8608_response(system, fine, speed=args.speed, road_class=args.road_class,
                               tracks=args.tracks, outputs=channels)

    out = {
        "vehicle": vehicle.name,
        "speed_m_s": args.speed,
        "track": args.track,
        "frequency_hz": freqs.tolist(),
        "channels": [],
    }
    for k, name in enumerate(fr.outputs):
        peak = int(np.argmax(mag[:, k]))
        entry = {"name": name, "unit": _per_metre(fr.units[k]),
                 "magnitude": mag[:, k].tolist(), "phase_deg": phase[:, k].tolist(),
                 "peak": {"frequency_hz": float(freqs[peak]), "magnitude": float(mag[peak, k])}}
        if rms is not None:
            entry["rms"] = float(rms.rms[k])
            entry["rms_unit"] = fr.units[k]
        out["channels"].append(entry)
    if rms is not None:
        out["road"] = {"iso8608_class": args.road_class.strip().upper(), "tracks": args.tracks,
                       "rms_band_hz": [args.fmin, args.fmax]}
    if args.plot:
        _plot(args.plot, freqs, out["channels"], title=f"{vehicle.name or 'vehicle'} at "
              f"{args.speed:g} m/s, road under {_WHERE[args.track]}")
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
        text = (f"{c['name']}: peak |H| {p['magnitude']:.5g} {c['unit']} at "
                f"{p['frequency_hz']:.4g} Hz")
        if "rms" in c:
            road = out["road"]
            text += (f"; r.m.s. {c['rms']:.4g} {c['rms_unit']} on an ISO 8608 class "
                     f"{road['iso8608_class']} road ({road['tracks']} tracks, "
                     f"{road['rms_band_hz'][0]:g}-{road['rms_band_hz'][1]:g} Hz)")
        lines.append(text)
    return "\n".join(lines)


def _plot(path: str, freqs, chans, *, title: str) -> None:
    plt = pyplot()
    fig, (ax_m, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0))
    for c in chans:
        ax_m.loglog(freqs, c["magnitude"], label=f"{c['name']} [{c['unit']}]")
        ax_p.semilogx(freqs, c["phase_deg"], label=c["name"])
    ax_m.set_ylabel("|H|")
    ax_m.set_title(title)
    ax_m.grid(True, which="both", alpha=0.3)
    ax_m.legend()
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("frequency [Hz]")
    ax_p.set_ylim(-180, 180)
    ax_p.grid(True, which="both", alpha=0.3)
    save_figure(fig, path)
