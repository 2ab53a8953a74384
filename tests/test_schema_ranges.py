"""The tables of plausible ranges in CONTRACT.md and the README are the schema's."""

import re

import pytest
from repository import ROOT

from ridecomfort import Vehicle, VehicleSpecError
from ridecomfort.model.schema import QUANTITIES, TABLES


def _table(text: str) -> dict[str, str]:
    rows = re.findall(r"^\| ([a-z ,-]+) \| [^|]+ \| ([^|]+) \|$", text, flags=re.M)
    return {name.strip(): rng.strip() for name, rng in rows}


@pytest.mark.parametrize("doc", ["docs/CONTRACT.md", "README.md"])
def test_the_range_tables_are_the_schemas(doc):
    table = _table((ROOT / doc).read_text(encoding="utf-8"))
    for q in QUANTITIES:
        assert q.name in table, (doc, q.name)
        assert table[q.name].startswith(q.range_text()), (doc, q.name, table[q.name])


def test_every_numeric_key_has_a_quantity_and_every_quantity_is_used():
    used = {k.quantity for keys in TABLES.values() for k in keys if k.quantity is not None}
    assert used == set(QUANTITIES)


@pytest.mark.parametrize(("key", "value", "message"), [
    ("mass", 5e9, "body.mass: must be at most 1e+06 kg in magnitude (plausible range"),
    ("mass", 1e-9, "body.mass: must be at least 0.001 kg"),
    ("pitch_inertia", 1e300, "body.pitch_inertia: must be at most 1e+08 kg m²"),
])
def test_a_number_outside_its_range_names_key_range_and_value(key, value, message):
    d = {"body": {"mass": 1000.0, "roll_inertia": 400.0, "pitch_inertia": 1500.0},
         "axle": [{"x": 1.0, "half_track": 0.7, "spring": 2e4, "tire": 2e5,
                   "unsprung_mass": 40.0},
                  {"x": -1.2, "half_track": 0.7, "spring": 2e4, "tire": 2e5,
                   "unsprung_mass": 40.0}]}
    d["body"][key] = value
    with pytest.raises(VehicleSpecError) as info:
        Vehicle.from_dict(d)
    assert info.value.problems[0].startswith(message)
    assert info.value.problems[0].endswith(f"got {value!r}")
