"""TOML text of a description, the inverse of the reader (``Vehicle.to_toml``)."""

from __future__ import annotations

import json
import math
from typing import Any

from ..exceptions import InputError

__all__ = ["dump_toml"]


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    raise InputError(f"to_toml: a description holds numbers, strings and booleans; cannot "
                     f"write {v!r}")


def dump_toml(data: dict[str, Any]) -> str:
    """TOML text of a description mapping (what :meth:`Vehicle.to_dict` returns)."""
    lines: list[str] = []
    scalars = {k: v for k, v in data.items() if not isinstance(v, dict | list)}
    for k, v in scalars.items():
        lines.append(f"{k} = {_toml_value(v)}")

    def table(prefix: str, d: dict[str, Any], header: str) -> None:
        lines.append("")
        lines.append(header)
        for k, v in d.items():
            if not isinstance(v, dict | list):
                lines.append(f"{k} = {_toml_value(v)}")
        for k, v in d.items():
            if isinstance(v, list):
                for item in v:
                    table(f"{prefix}.{k}", item, f"[[{prefix}.{k}]]")

    for k, v in data.items():
        if isinstance(v, dict):
            table(k, v, f"[{k}]")
        elif isinstance(v, list):
            for item in v:
                table(k, item, f"[[{k}]]")
    return "\n".join(lines) + "\n"
