"""Helpers shared by the subcommands: the vehicle arguments, formats, output."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..exceptions import InputError

DEFAULT_EXAMPLE = "truck-8-wheel"


def add_vehicle_arguments(parser: argparse.ArgumentParser) -> None:
    """FILE (optional) and --example NAME; neither means the 8-wheel truck."""
    parser.add_argument("file", nargs="?", metavar="FILE",
                        help="vehicle description (TOML); default: the built-in "
                        f"'{DEFAULT_EXAMPLE}' example")
    parser.add_argument("--example", metavar="NAME",
                        help="a built-in example instead of FILE "
                        "(see 'ridecomfort example --list')")


def load_vehicle(args: argparse.Namespace):
    """The vehicle named by FILE or --example (default: the 8-wheel truck)."""
    from ..examples import load_example
    from ..model.vehicle import load

    if args.file and args.example:
        raise InputError("give either FILE or --example, not both")
    if args.file:
        return load(args.file)
    return load_example(args.example or DEFAULT_EXAMPLE)


def add_kinematics_argument(parser: argparse.ArgumentParser) -> None:
    """--kinematics small|exact: how the energy side moves the body's points."""
    parser.add_argument("--kinematics", choices=("small", "exact"), default="small",
                        help="the energy side's body kinematics: 'small' angles (C-2, the "
                        "default) or 'exact' rotations, linearised about rest (the same "
                        "matrices, derived another way)")


def add_format_argument(parser: argparse.ArgumentParser, choices: tuple[str, ...]) -> None:
    parser.add_argument("--format", choices=choices, default=choices[0],
                        help=f"output format (default: {choices[0]})")


def require_matplotlib() -> None:
    """``--plot`` needs the ``plot`` extra: a clear exit-2 error when matplotlib is missing."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError("--plot: needs matplotlib, which is not installed "
                         "(pip install 'ridecomfort[plot]')") from None


def pyplot() -> Any:
    """matplotlib.pyplot on the file-only Agg backend (``--plot`` writes files, shows nothing)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, path: str) -> None:
    """Lay out, write and close a ``--plot`` figure; an unwritable path is an exit-2 error."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    try:
        fig.savefig(path, dpi=120)
    except OSError as exc:
        raise InputError(f"--plot: cannot write {path!r}: {exc.strerror or exc}") from None
    finally:
        plt.close(fig)


def print_json(obj: Any) -> None:
    json.dump(obj, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def formatter() -> type[argparse.HelpFormatter]:
    return argparse.RawDescriptionHelpFormatter
