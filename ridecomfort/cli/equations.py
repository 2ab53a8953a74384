"""``ridecomfort equations``: the differential equations of motion, one per DOF."""

from __future__ import annotations

import argparse
import sys

from .common import (
    add_format_argument,
    add_kinematics_argument,
    add_vehicle_arguments,
    formatter,
)

EPILOG = """\
examples:
  ridecomfort equations --example half-car
  ridecomfort equations --example paper-4-wheel --format latex > eqs.tex
  ridecomfort equations car.toml --numeric
"""

_LATEX_DOF = {"z": "z", "roll": r"\varphi", "pitch": r"\theta"}


def register(sub) -> None:
    p = sub.add_parser(
        "equations", help="print the differential equations of motion from the energies",
        description="Derive the equations of motion of a vehicle from its energies T, Pi and "
        "Rayleigh function R with Lagrange's equation and print them, one per DOF: "
        "sum_j (M_ij q_j'' + B_ij q_j' + C_ij q_j) = F_i + sum_k (Kh_ik h_k + Bh_ik h_k'), "
        "F the weights.  The energy side writes the file's numbers (or, symbolic, their "
        "symbols cr1, i1, x2, ... of CONTRACT.md section 6): the rate at the wheel and the "
        "spring in series with the tire come out of the equations.",
        epilog=EPILOG, formatter_class=formatter())
    add_vehicle_arguments(p)
    add_kinematics_argument(p)
    p.add_argument("--numeric", action="store_true",
                   help="numbers instead of the symbols of CONTRACT.md section 6")
    add_format_argument(p, ("text", "latex"))
    p.set_defaults(run=run)


def _terms(row, names: list[str]) -> list[tuple[object, str]]:
    return [(c, n) for c, n in zip(row, names, strict=True) if c != 0]


def _text_sum(terms: list[tuple[object, str]]) -> str:
    from ..io.formats import entry_text

    out = ""
    for coef, name in terms:
        text = entry_text(coef)
        neg = text.startswith("-") and ("+" not in text[1:] and " - " not in text[1:])
        if neg:
            text = text[1:]
        if " + " in text or " - " in text:
            text = f"({text})"
        piece = text if not name else name if text == "1" else f"{text}*{name}"
        out += (" - " if neg else " + ") + piece if out else ("-" if neg else "") + piece
    return out or "0"


def _latex_name(dof: str, dots: int = 0) -> str:
    owner, _, kind = dof.partition(".")
    base = _LATEX_DOF.get(kind, kind) if kind else dof
    if dots:
        base = (r"\ddot{" if dots == 2 else r"\dot{") + base + "}"
    sub = r"\mathrm{body}" if owner == "body" else owner
    return f"{base}_{{{sub}}}"


def _latex_sum(terms: list[tuple[object, str]]) -> str:
    import sympy

    out = ""
    for coef, name in terms:
        c = sympy.sympify(coef)
        neg = c.could_extract_minus_sign()
        if neg:
            c = -c
        tex = sympy.latex(c)
        if isinstance(c, sympy.Add):
            tex = rf"\left({tex}\right)"
        piece = tex if not name else name if c == 1 else f"{tex} {name}"
        out += (" - " if neg else " + ") + piece if out else ("-" if neg else "") + piece
    return out or "0"


def run(args: argparse.Namespace) -> int:
    from ..derive.energy import derive_system
    from .common import load_vehicle

    vehicle = load_vehicle(args)
    s = derive_system(vehicle, symbolic=not args.numeric, kinematics=args.kinematics)
    dof, inputs = list(s.dof), list(s.inputs)
    lines = []
    latex = args.format == "latex"
    for i in range(s.n_dof):
        if latex:
            lhs = (_terms(s.M[i, :], [_latex_name(d, 2) for d in dof])
                   + _terms(s.B[i, :], [_latex_name(d, 1) for d in dof])
                   + _terms(s.C[i, :], [_latex_name(d) for d in dof]))
            rhs = (_terms([s.F[i]], [""]) + _terms(s.Kh[i, :], [f"h_{{{h[1:]}}}" for h in inputs])
                   + _terms(s.Bh[i, :], [f"\\dot{{h}}_{{{h[1:]}}}" for h in inputs]))
            lines.append(f"{_latex_sum(lhs)} &= {_latex_sum(rhs)}")
        else:
            lhs = (_terms(s.M[i, :], [f"{d}''" for d in dof])
                   + _terms(s.B[i, :], [f"{d}'" for d in dof])
                   + _terms(s.C[i, :], dof))
            rhs = (_terms([s.F[i]], [""]) + _terms(s.Kh[i, :], inputs)
                   + _terms(s.Bh[i, :], [f"{h}'" for h in inputs]))
            lines.append(f"[{dof[i]}]  {_text_sum(lhs)} = {_text_sum(rhs)}")
    if latex:
        sys.stdout.write(f"% {vehicle.name}: Lagrange's equation, q = [{', '.join(dof)}]\n"
                         "\\begin{align}\n" + " \\\\\n".join(lines) + "\n\\end{align}\n")
    else:
        sys.stdout.write(f"{vehicle.name}: equations of motion from T, Pi, R by Lagrange's "
                         f"equation ({s.n_dof} DOF)\n\n" + "\n".join(lines) + "\n")
    return 0
