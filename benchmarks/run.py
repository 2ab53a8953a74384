"""Entry point: ``python -m benchmarks`` or ``python benchmarks/run.py``.

Usage::

    python -m benchmarks [--quick] [--only NAME ...] [--format text|json] [--output FILE]
                         [--save-json FILE]

``--quick`` runs every benchmark small (a few minutes in all, to check that
they still run); the full mode takes about half an hour on two cores.
Sections: symbolic, assembly, engine (the energy engine's numeric path),
response, expm (simulate's own matrix exponential), road (FFT roads,
simulate beside scipy.signal.lsim, a long road), comfort, campaign
(check --family and sweeps here and on Dask, batch damped modes).
``--format json`` writes the results with the environment (versions, CPU
count, load).  Exit status 0, or 1 when a correctness check
fails (matrices not identical, frequencies not equal, the two comfort
routes disagreeing): a missed speed target is reported, not an error.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

if __package__ in (None, ""):                      # python benchmarks/run.py
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks import (  # noqa: E402
    assembly,
    campaign,
    comfort,
    engine,
    expm,
    response,
    road,
    symbolic,
)
from benchmarks.common import Table, environment, format_table  # noqa: E402

BENCHMARKS = {m.NAME: m for m in (symbolic, assembly, engine, response, expm, road, comfort,
                                  campaign)}


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m benchmarks",
                                description="ridecomfort benchmarks (issue 7): ratios measured "
                                            "side by side, medians of repeated runs")
    p.add_argument("--quick", action="store_true",
                   help="small sizes and few repeats (under a minute), to check they run")
    p.add_argument("--only", action="append", default=None, metavar="NAME",
                   help=f"run only these (repeatable or comma-separated): "
                        f"{', '.join(BENCHMARKS)}")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--output", metavar="FILE", help="write the results here (default stdout)")
    p.add_argument("--save-json", metavar="FILE",
                   help="also write the JSON results here (with --format text)")
    return p


def _selected(only: list[str] | None, parser: argparse.ArgumentParser) -> list[str]:
    if not only:
        return list(BENCHMARKS)
    names = [n.strip() for item in only for n in item.split(",") if n.strip()]
    bad = [n for n in names if n not in BENCHMARKS]
    if bad:
        parser.error(f"--only: unknown benchmark {bad[0]!r}; expected one of "
                     f"{', '.join(BENCHMARKS)}")
    return [n for n in BENCHMARKS if n in names]


def _summary(sections) -> tuple[Table, Table]:
    targets = Table("Targets", ["benchmark", "target", "wanted", "measured", "met", "note"])
    for sec in sections:
        for t in sec.targets:
            targets.rows.append([sec.name, t.name, t.target, t.measured,
                                 "yes" if t.met else "NO", t.note])
    failed = [(sec.name, k) for sec in sections for k, ok in sec.checks.items() if not ok]
    checks = Table("Correctness checks", ["benchmark", "checks", "failed"])
    for sec in sections:
        bad = [k for k, ok in sec.checks.items() if not ok]
        checks.rows.append([sec.name, len(sec.checks), "; ".join(bad) if bad else "none"])
    if failed:
        checks.notes.append("FAILED: " + "; ".join(f"{a}: {b}" for a, b in failed))
    return targets, checks


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    names = _selected(args.only, parser)
    started = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    mode = "quick" if args.quick else "full"

    def progress(msg: str) -> None:
        print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)

    sections = []
    for name in names:
        t0 = time.perf_counter()
        sec = BENCHMARKS[name].run(quick=args.quick, progress=progress)
        sec.seconds = time.perf_counter() - t0
        progress(f"{name}: {sec.seconds:.1f} s")
        sections.append(sec)
    targets, checks = _summary(sections)
    ok = all(all(sec.checks.values()) for sec in sections)
    env = {"started": started, **environment()}      # load average as the run ends
    data = json.dumps({"mode": mode, "environment": env, "checks_passed": ok,
                       "sections": [s.to_dict() for s in sections]},
                      indent=2, default=_json_default) + "\n"
    if args.save_json:
        Path(args.save_json).write_text(data, encoding="utf-8")
    if args.format == "json":
        text = data
    else:
        head = [f"# ridecomfort benchmarks ({mode} mode), {env['started']}", "",
                f"python {env['python']}, numpy {env['numpy']}, scipy {env['scipy']}, "
                f"sympy {env['sympy']}; "
                f"{env['cpu']}, {env['usable_cpus']} usable CPUs; load average at the end "
                f"{env['load_average']}", ""]
        body = []
        for sec in sections:
            body.append(f"## {sec.title} ({sec.seconds:.0f} s)\n")
            body += [format_table(t) for t in sec.tables]
        text = "\n".join(head + body + [format_table(targets), format_table(checks)])
    if args.output:
        Path(args.output).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0 if ok else 1


def _json_default(obj):
    import numpy as np

    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


if __name__ == "__main__":
    sys.exit(main())
