"""``ridecomfort induction``: the paper's induction argument, step by step, its claims checked."""

from __future__ import annotations

import argparse
import re
from collections.abc import Callable

from ..exceptions import InputError
from .common import add_format_argument, formatter
from .explain import emit
from .ranges import range_type

EPILOG = """\
examples:
  ridecomfort induction                              # 4 -> 6 -> 8 wheels, 0 -> 1 -> 2 seats
  ridecomfort induction --brief                      # what changes, and the claims not PASS
  ridecomfort induction --axles 2 --added 0..1       # the first step only
  ridecomfort induction --kind multi_point           # [c11] is no longer diagonal: COND
  ridecomfort induction --model plane                # p = 2: [c22] is 2 x 2
  ridecomfort induction --unsprung yes --format json
  ridecomfort induction --format html -o induction.html   # a page for the lecture
  ridecomfort induction --axles 2 --added 0 --bars 1      # an anti-roll bar: [c33] COND
  ridecomfort induction --axles 2 --added 0 --solid 2     # axle 2 becomes a beam
  ridecomfort induction --kind multi_point --added 1 --carried 1   # a seat on a cab

The route: added masses first (at the smallest axle count), then, with
--unsprung both, the unsprung masses, then one axle at a time; axles are
listed in the paper's order 1, 3, 2, 4. Beyond the paper, after its route,
one step each: --solid turns the axles with these numbers solid (a beam with
bounce and roll replaces the two wheels), --bars gives these axles an
anti-roll bar, --carried puts a one-point seat on the added mass of each
index (with --kind multi_point a seat on a cab; a later index may name an
earlier carried seat). Each is a comma list: --bars 1,2.

--format html writes one self-contained page (no network needed to view it):
a step selector, the block grids of C, M, B (and Kh, Bh) to scale with the
new and growing blocks highlighted, every member's formula and element, and
the claims with their verdicts. Without -o it goes to standard output.

exit status: 0 every claim that should hold holds (PASS, or COND where its
condition is not met), 1 a claim fails, 2 bad input.
"""


def register(sub) -> None:
    p = sub.add_parser(
        "induction", help="walk 4 -> 6 -> 8 wheels and 0 -> 1 -> 2 added masses, check the "
        "paper's claims",
        description="Walk the paper's sequence of vehicles (generic, all parameters symbolic): "
        "at each step show which submatrices of M, B, C, Kh, Bh change and the symbolic "
        "increment (new rows and columns, old members gaining terms), and check the paper's "
        "structural claims with PASS/FAIL and the evidence, on the matrices derived from the "
        "energies. A claim that holds only under a condition is marked COND with a "
        "counter-example where the condition is not met. The induction step itself: the "
        "increment from one more axle, added mass or element beyond the paper (--solid, --bars, "
        "--carried) equals a closed form in that element's own symbols alone, for the derived "
        "and for the assembled matrices.",
        epilog=EPILOG, formatter_class=formatter())
    p.add_argument("--axles", type=range_type(low=2, high=6, what="--axles"), default=(2, 4),
                   metavar="LO..HI", help="axle counts to walk, 2 to 6: N or LO..HI (LO:HI "
                   "also accepted; default 2..4: 4 to 8 wheels)")
    p.add_argument("--added", type=range_type(low=0, high=4, what="--added"), default=(0, 2),
                   metavar="LO..HI", help="numbers of added masses to walk, 0 to 4: N or LO..HI "
                   "(default 0..2)")
    p.add_argument("--kind", choices=("one_point", "multi_point"), default="one_point",
                   help="kind of every added mass (default one_point, as in the paper)")
    p.add_argument("--unsprung", choices=("yes", "no", "both"), default="both",
                   help="wheel DOF: both (default) starts reduced and adds the unsprung masses "
                   "before the axles, the paper's route through eqs. 5, 6, 7-9")
    p.add_argument("--model", choices=("spatial", "plane"), default="spatial",
                   help="spatial (bounce, roll, pitch; default) or plane (bounce, pitch)")
    p.add_argument("--solid", type=numbers_type("--solid"), default=(), metavar="J[,J...]",
                   help="beyond the paper: turn these axles (by number) solid, one step each "
                   "(spatial model with unsprung masses)")
    p.add_argument("--bars", type=numbers_type("--bars"), default=(), metavar="J[,J...]",
                   help="beyond the paper: an anti-roll bar on these axles (by number), one "
                   "step each, after --solid (spatial model)")
    p.add_argument("--carried", type=numbers_type("--carried"), default=(), metavar="I[,I...]",
                   help="beyond the paper: a one-point seat carried by the added mass of each "
                   "index, one step each, last (a seat on a cab with --kind multi_point)")
    p.add_argument("--brief", action="store_true",
                   help="text: per step only which blocks change and the claims that are not "
                   "PASS (COND, FAIL), with the counts")
    add_format_argument(p, ("text", "markdown", "latex", "json", "html"))
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the output to FILE instead of standard output")
    p.set_defaults(run=run)


_NUMBERS = re.compile(r"\s*\d{1,3}\s*(,\s*\d{1,3}\s*){0,9}")


def numbers_type(what: str) -> Callable[[str], tuple[int, ...]]:
    """An ``argparse`` ``type=`` for a comma list of whole numbers: ``"1,2"`` -> ``(1, 2)``.

    Which numbers are allowed (the walk's axles, its added masses) the library says:
    :func:`ridecomfort.teaching.induction.walk` refuses the others with their parameter's
    name, which :func:`run` turns into the option's.
    """
    def parse(text: str) -> tuple[int, ...]:
        if _NUMBERS.fullmatch(text) is None:
            raise argparse.ArgumentTypeError(f"expected whole numbers separated by commas, "
                                             f"e.g. 1,2, got {text!r}")
        return tuple(int(x) for x in text.split(","))

    parse.__name__ = "list of numbers"
    return parse


#: The library's parameter -> the option that gives it.
_OPTIONS = {"solid": "--solid", "bars": "--bars", "carried": "--carried"}


def run(args: argparse.Namespace) -> int:
    from ..teaching.induction import walk

    try:
        report = walk(axles=args.axles, added=args.added, kind=args.kind,
                      unsprung=args.unsprung, model=args.model, solid=args.solid,
                      bars=args.bars, carried=args.carried)
    except InputError as exc:     # the library names its parameter, the command line its option
        name, sep, rest = str(exc).partition(": ")
        option = _OPTIONS.get(name.split("[")[0])
        if option is None or not sep:
            raise
        raise InputError(f"{option}: {rest}") from None
    if args.format == "html":
        from ..teaching.html import induction_page

        text = induction_page(report)
    elif args.format == "json":
        text = report.to_json() + "\n"
    elif args.format == "markdown":
        text = report.to_markdown()
    elif args.format == "latex":
        text = report.to_latex()
    else:
        text = report.to_text(brief=args.brief)
    emit(text, args.output)
    return 0 if report.ok else 1
