"""The paper's printed matrices as transcribed: the data file, read and checked for shape.

The transcription (``ridecomfort/data/paper-printed.json``, shipped with the
package) lists the vehicles the paper's matrices belong to, each a built-in
example with some keys replaced, every printed matrix as a grid of strings,
the table of submatrix sizes, and the paper's own misprints with their
readings.  :func:`ridecomfort.teaching.paper.check_paper` compares it with
the derivation.
"""

from __future__ import annotations

import json
import re
from importlib import resources
from typing import Any

from ..exceptions import InputError
from ..model.vehicle import Vehicle

__all__ = ["DATA_FILE", "MAX_DATA_BYTES", "load_printed", "validate_printed", "paper_vehicle"]

#: The transcription, inside the package.
DATA_FILE = "data/paper-printed.json"
#: Largest transcription file read, bytes (the shipped one is about 7 kB).
MAX_DATA_BYTES = 1_000_000


def load_printed(path: str | None = None) -> dict[str, Any]:
    """The transcription: the shipped data file, or the JSON file at `path`.

    At most :data:`MAX_DATA_BYTES` are read, whatever the file is (a device
    or a pipe reports no size); the text must be UTF-8 JSON.

    Raises
    ------
    InputError
        Unreadable, too large, not UTF-8, not valid JSON (nested too deep,
        an integer of more digits than Python converts), or not of the
        transcription's shape.
    """
    if path is None:
        text = resources.files("ridecomfort").joinpath(DATA_FILE).read_text(encoding="utf-8")
        where = DATA_FILE
    else:
        from ..model.vehicle import read_text_capped

        text = read_text_capped(path, MAX_DATA_BYTES, "transcription")
        where = path
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{where}: not valid JSON: {exc}") from None
    except RecursionError:
        raise InputError(f"{where}: not valid JSON for a transcription: nested too deeply") \
            from None
    except ValueError as exc:       # an integer of more than 4300 digits
        raise InputError(f"{where}: not valid JSON for a transcription: "
                         f"{str(exc).splitlines()[0][:120]}") from None
    problems = validate_printed(data)
    if problems:
        raise InputError("\n".join(f"{where}: {p}" for p in problems))
    return data


def validate_printed(data: Any) -> list[str]:
    """Problems with the shape of a transcription, one line each, with the key's path."""
    out: list[str] = []

    def need(obj: Any, key: str, kind: type | tuple, path: str) -> Any:
        if not isinstance(obj, dict) or key not in obj:
            out.append(f"{path}.{key}: required")
            return None
        if not isinstance(obj[key], kind):
            out.append(f"{path}.{key}: expected {getattr(kind, '__name__', kind)}, got "
                       f"{type(obj[key]).__name__}")
            return None
        return obj[key]

    if not isinstance(data, dict):
        return [f"expected a JSON object, got {type(data).__name__}"]
    vehicles = need(data, "vehicles", dict, "") or {}
    for key, spec in vehicles.items():
        need(spec, "about", str, f"vehicles.{key}")
        need(spec, "example", str, f"vehicles.{key}")
        if isinstance(spec, dict) and not isinstance(spec.get("replace", {}), dict):
            out.append(f"vehicles.{key}.replace: expected an object")

    def grid(spec: dict, path: str) -> None:
        rows = need(spec, "printed", list, path)
        for r, row in enumerate(rows or [], start=1):
            if not isinstance(row, list) or not all(isinstance(x, str) for x in row):
                out.append(f"{path}.printed[{r}]: expected a list of strings")

    for k, spec in enumerate(need(data, "matrices", list, "") or [], start=1):
        path = f"matrices[{k}]"
        for key in ("id", "equation", "title", "vehicle"):
            need(spec, key, str, path)
        if isinstance(spec, dict):
            if spec.get("vehicle") not in vehicles:
                out.append(f"{path}.vehicle: not among vehicles, got {spec.get('vehicle')!r}")
            block = spec.get("block")
            if block is not None and not (isinstance(block, str) and
                                          re.fullmatch(r"c[123][123]", block)):
                out.append(f"{path}.block: expected null or c11 .. c33, got {block!r}")
            grid(spec, path)
            for m, mp in enumerate(spec.get("misprints", []), start=1):
                for key in ("row", "col"):
                    need(mp, key, int, f"{path}.misprints[{m}]")
                need(mp, "reading", str, f"{path}.misprints[{m}]")
    sizes = need(data, "sizes", dict, "")
    if sizes is not None:
        need(sizes, "vehicle", str, "sizes")
        values = need(sizes, "values", dict, "sizes") or {}
        if not all(isinstance(v, int) for v in values.values()):
            out.append("sizes.values: expected whole numbers")
        for k, line in enumerate(need(sizes, "printed", list, "sizes") or [], start=1):
            if not (isinstance(line, list) and len(line) == 3 and all(isinstance(x, str)
                                                                       for x in line)
                    and re.fullmatch(r"c[123][123]", line[0])
                    and all(x.isdigit() or x in values or x == "p" for x in line[1:])):
                out.append(f"sizes.printed[{k}]: expected [block, rows, cols] like "
                           f"['c12', 'n', '3'], got {line!r}")
        for m, mp in enumerate(sizes.get("misprints", []), start=1):
            need(mp, "item", int, f"sizes.misprints[{m}]")
            need(mp, "reading", str, f"sizes.misprints[{m}]")
    return out


def paper_vehicle(key: str, data: dict[str, Any]) -> Vehicle:
    """The vehicle the data file calls `key`: a built-in example, with keys replaced."""
    from ..examples import example_names, load_example

    spec = data["vehicles"].get(key)
    if spec is None:
        raise InputError(f"vehicle: unknown {key!r}; the data file defines "
                         f"{', '.join(data['vehicles'])}")
    if spec.get("example") not in example_names():
        raise InputError(f"vehicles.{key}.example: expected a built-in example, got "
                         f"{spec.get('example')!r}")
    description = load_example(spec["example"]).to_dict()
    description.update(spec.get("replace", {}))
    return Vehicle.from_dict(description)
