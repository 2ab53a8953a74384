"""Helpers shared by the subcommands: the vehicle arguments, formats, output, plots."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

from ..exceptions import ComputationError, InputError

DEFAULT_EXAMPLE = "truck-8-wheel"


def nonempty(text: str) -> str:
    """An argparse ``type=`` for paths and names: an empty string is an error, not 'not given'."""
    if text == "":
        raise argparse.ArgumentTypeError("must not be empty")
    return text


def add_vehicle_arguments(parser: argparse.ArgumentParser) -> None:
    """FILE (optional) and --example NAME; neither means the 8-wheel truck."""
    parser.add_argument("file", nargs="?", metavar="FILE", type=nonempty,
                        help="vehicle description (TOML); default: the built-in "
                        f"'{DEFAULT_EXAMPLE}' example")
    parser.add_argument("--example", metavar="NAME", type=nonempty,
                        help="a built-in example instead of FILE "
                        "(see 'ridecomfort example --list')")


def load_vehicle(args: argparse.Namespace):
    """The vehicle named by FILE or --example (default: the 8-wheel truck)."""
    from ..examples import load_example
    from ..model.vehicle import load

    if args.file is not None and args.example is not None:
        raise InputError("give either FILE or --example, not both")
    if args.file is not None:
        return load(args.file)
    return load_example(DEFAULT_EXAMPLE if args.example is None else args.example)


def add_memory_argument(parser: argparse.ArgumentParser) -> None:
    """``--max-memory SIZE``: the run's memory budget (:mod:`ridecomfort.dynamics.resources`)."""
    from ..dynamics.resources import BUDGET_FRACTION

    parser.add_argument("--max-memory", metavar="SIZE",
                        help="memory the computation may plan to use, e.g. 800M, 2G (default "
                        f"{100 * BUDGET_FRACTION:.0f}%% of the available memory and address "
                        "space); larger sizes are refused up front with the estimate")


def add_plot_argument(parser: argparse.ArgumentParser, what: str) -> None:
    """``--plot FILE``: a figure, its format from the file's ending."""
    parser.add_argument("--plot", metavar="FILE", type=nonempty,
                        help=f"write {what} to FILE, format from its ending (.png, .pdf, .svg, "
                        "...); needs matplotlib: pip install 'ridecomfort[plot]'")


def add_kinematics_argument(parser: argparse.ArgumentParser) -> None:
    """--kinematics small|exact: how the energy side moves the body's points."""
    parser.add_argument("--kinematics", choices=("small", "exact"), default="small",
                        help="the energy side's body kinematics: 'small' angles (C-2, the "
                        "default) or 'exact' rotations, linearised about rest (the same "
                        "matrices, derived another way)")


def add_format_argument(parser: argparse.ArgumentParser, choices: tuple[str, ...]) -> None:
    parser.add_argument("--format", choices=choices, default=choices[0],
                        help=f"output format (default: {choices[0]})")


def require_matplotlib(path: str | None = None) -> None:
    """``--plot`` needs the ``plot`` extra and a file name matplotlib can write.

    Checked before the computation: matplotlib installed, `path` not a
    directory and ending in a format matplotlib writes (``.png``, ``.pdf``,
    ``.svg``, ...).  A name without an ending is refused rather than
    written as ``NAME.png``.

    Raises
    ------
    InputError
        One line naming ``--plot`` and the formats.
    """
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError("--plot: needs matplotlib, which is not installed "
                         "(pip install 'ridecomfort[plot]')") from None
    if path is None:
        return
    formats = _plot_formats()
    shown = ", ".join(f".{f}" for f in ("png", "pdf", "svg") if f in formats) + ", ..."
    if os.path.isdir(path):
        raise InputError(f"--plot: {path!r} is a directory; give a file name such as "
                         f"{os.path.join(path, 'figure.png')!r}")
    suffix = Path(path).suffix.lower().lstrip(".")
    if not suffix:
        raise InputError(f"--plot: {path!r} has no ending to tell the format ({shown})")
    if suffix not in formats:
        raise InputError(f"--plot: unknown format {suffix!r} of {path!r} (use {shown}; "
                         f"matplotlib writes {', '.join(sorted(formats))})")


def _plot_formats() -> set[str]:
    from matplotlib.backend_bases import FigureCanvasBase

    return set(FigureCanvasBase.get_supported_filetypes())


def pyplot() -> Any:
    """matplotlib.pyplot on the file-only Agg backend (``--plot`` writes files, shows nothing)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, path: str) -> None:
    """Lay out, write and close a ``--plot`` figure, and say where on stderr.

    The format is the file's ending, passed explicitly (matplotlib would
    otherwise add ``.png`` to a name without one).  An unwritable path is
    an exit-2 error.
    """
    import matplotlib.pyplot as plt

    fig.tight_layout()
    try:
        fig.savefig(path, dpi=120, format=Path(path).suffix.lower().lstrip(".") or None)
    except OSError as exc:
        raise InputError(f"--plot: cannot write {path!r}: {exc.strerror or exc}") from None
    except ValueError as exc:
        raise InputError(f"--plot: cannot write {path!r}: {exc}") from None
    finally:
        plt.close(fig)
    print(f"ridecomfort: wrote the figure to {path}", file=sys.stderr)


def check_finite(obj: Any, where: str = "result") -> Any:
    """`obj` (nested dicts, lists, numbers) unchanged if every number is finite.

    Run before anything is printed, so a non-finite number never reaches the
    output (JSON has none; a table would show ``nan``).  ``None`` (JSON null)
    is allowed: it stands for a figure that does not exist.

    Raises
    ------
    ComputationError
        ``"non-finite result in channels[0].magnitude[3] (on valid input; please report
        this)"``: valid input that gave a non-finite number is the program's fault.
    """
    stack: list[tuple[str, Any]] = [(where, obj)]
    while stack:
        path, x = stack.pop()
        if isinstance(x, float):
            if not math.isfinite(x):
                raise ComputationError(f"non-finite result ({x}) in {path} (on valid input; "
                                       f"please report this with the command line)")
        elif isinstance(x, dict):
            stack.extend((f"{path}.{k}", v) for k, v in x.items())
        elif isinstance(x, list | tuple):
            stack.extend((f"{path}[{i}]", v) for i, v in enumerate(x))
    return obj


def print_json(obj: Any) -> None:
    """`obj` as indented JSON on stdout, after :func:`check_finite` (nothing half-written)."""
    text = json.dumps(check_finite(obj), indent=2, allow_nan=False)
    sys.stdout.write(text + "\n")


def write_csv(path: str, header: list[str], rows: Any, *, option: str = "--output") -> None:
    """A CSV file: `header` (``name [unit]`` cells), then `rows` (lists or a 2-D array).

    Raises
    ------
    InputError
        The file cannot be written (``--output: cannot write 'x.csv': ...``).
    """
    import csv

    import numpy as np

    try:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            csv.writer(fh).writerow(header)
            if isinstance(rows, np.ndarray):
                np.savetxt(fh, rows, fmt="%.10g", delimiter=",")
            else:
                csv.writer(fh).writerows(rows)
    except OSError as exc:
        raise InputError(f"{option}: cannot write {path!r}: {exc.strerror or exc}") from None


def with_unit(name: str, unit: str) -> str:
    """A CSV header cell: ``body.z:acc [m/s²]`` (the name alone without a unit)."""
    return f"{name} [{unit}]" if unit else name


def formatter() -> type[argparse.HelpFormatter]:
    return argparse.RawDescriptionHelpFormatter
