"""The vehicle description: every rule of CONTRACT.md section 3 names its key."""

from __future__ import annotations

import copy
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import vehicle_dicts

from ridecomfort import InputError, Vehicle, VehicleSpecError, load, loads
from ridecomfort.examples import example_names, example_text, load_example


def base(**top) -> dict:
    d = {
        "name": "test car",
        "model": "spatial",
        "unsprung": True,
        "body": {"mass": 1200.0, "roll_inertia": 400.0, "pitch_inertia": 1800.0},
        "axle": [
            {"x": 1.2, "half_track": 0.75, "spring": 3e4, "damper": 2e3, "tire": 2e5,
             "unsprung_mass": 40.0},
            {"x": -1.4, "half_track": 0.75, "spring": 3e4, "damper": 2e3, "tire": 2e5,
             "unsprung_mass": 40.0},
        ],
        "added_mass": [
            {"name": "seat", "kind": "one_point", "mass": 80.0, "x": 0.4, "y": 0.35,
             "spring": 4e4, "damper": 900.0},
            {"name": "power unit", "kind": "multi_point", "mass": 250.0, "roll_inertia": 12.0,
             "pitch_inertia": 20.0, "x": 1.1, "y": 0.0,
             "mount": [{"dx": 0.25, "dy": 0.3, "spring": 2e5, "damper": 500.0},
                       {"dx": 0.25, "dy": -0.3, "spring": 2e5},
                       {"dx": -0.25, "dy": 0.0, "spring": 2e5}]},
        ],
    }
    d.update(top)
    return d


def with_change(path: tuple, value, data=None) -> dict:
    d = copy.deepcopy(data or base())
    target = d
    for key in path[:-1]:
        target = target[key]
    if value is DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return d


DELETE = object()


def problems(data) -> list[str]:
    with pytest.raises(VehicleSpecError) as info:
        Vehicle.from_dict(data)
    assert isinstance(info.value, ValueError)
    return list(info.value.problems)


def test_base_is_valid_and_defaults_apply():
    v = Vehicle.from_dict(base())
    a = v.axles[0]
    assert (a.lever_ratio, a.damper_lever_ratio, a.tire_damping) == (1.0, 1.0, 0.0)
    assert v.dof == ("a1.z", "a2.z", "a2.roll", "a2.pitch", "body.z", "body.roll",
                     "body.pitch", "w1L.z", "w1R.z", "w2L.z", "w2R.z")
    assert v.inputs == ("h1L", "h1R", "h2L", "h2R")
    assert (v.n, v.p, v.m) == (4, 3, 4)


def test_defaults_of_damper_lever_ratio_and_reduced_tire():
    d = base(unsprung=False)
    d["axle"][0]["lever_ratio"] = 0.8
    for a in d["axle"]:
        del a["tire"], a["unsprung_mass"]
    v = Vehicle.from_dict(d)
    assert v.axles[0].damper_lever_ratio == 0.8
    assert math.isinf(v.axles[1].tire)
    assert v.m == 0 and v.dof[-1] == "body.pitch"


def test_the_description_holds_what_the_file_says_and_nothing_derived():
    d = base()
    d["axle"][0].update(lever_ratio=0.8, damper_lever_ratio=0.5, spring=1e4, damper=100.0,
                        tire=4e4)
    a = Vehicle.from_dict(d).axles[0]
    assert (a.spring, a.damper, a.lever_ratio, a.damper_lever_ratio, a.tire) == (
        1e4, 100.0, 0.8, 0.5, 4e4)
    # the rates at the wheel are the formal side's formulas, not the description's
    for derived in ("wheel_spring", "wheel_damper", "series_spring"):
        assert not hasattr(a, derived)


def test_gravity_defaults_to_standard_and_is_checked():
    assert Vehicle.from_dict(base()).gravity == 9.80665
    d = base()
    d["gravity"] = 0.0
    assert Vehicle.from_dict(d).gravity == 0.0
    d["gravity"] = -9.81
    assert problems(d) == ["gravity: must be >= 0, got -9.81"]


@pytest.mark.parametrize(("path", "value", "message"), [
    (("axle", 1, "tire"), -3.0, "axle[2].tire: must be > 0, got -3.0"),
    (("axle", 0, "spring"), 0.0, "axle[1].spring: must be > 0, got 0.0"),
    (("axle", 0, "half_track"), -0.1, "axle[1].half_track: must be > 0"),
    (("axle", 0, "lever_ratio"), 0, "axle[1].lever_ratio: must be > 0"),
    (("axle", 0, "damper_lever_ratio"), -1.0, "axle[1].damper_lever_ratio: must be > 0"),
    (("axle", 0, "damper"), -1.0, "axle[1].damper: must be >= 0, got -1.0"),
    (("axle", 0, "tire_damping"), -5, "axle[1].tire_damping: must be >= 0"),
    (("axle", 0, "unsprung_mass"), 0, "axle[1].unsprung_mass: must be > 0"),
    (("axle", 0, "x"), math.nan, "axle[1].x: must be a finite number"),
    (("axle", 0, "x"), math.inf, "axle[1].x: must be a finite number"),
    (("axle", 0, "tire"), math.inf, "axle[1].tire: must be a finite number"),
    (("axle", 0, "x"), "1.2", "axle[1].x: must be a number, got '1.2'"),
    (("axle", 0, "x"), True, "axle[1].x: must be a number, got True"),
    (("axle", 0, "spring"), DELETE, "axle[1].spring: required"),
    (("axle", 0, "tire"), DELETE, "axle[1].tire: required when unsprung = true"),
    (("axle", 0, "unsprung_mass"), DELETE, "axle[1].unsprung_mass: required"),
    (("axle", 0, "half_track"), DELETE, "axle[1].half_track: required in the spatial"),
    (("axle", 0, "x"), DELETE, "axle[1].x: required"),
    (("axle", 0, "color"), "red", "axle[1].color: unknown key"),
    (("axle", 0, "number"), 0, "axle[1].number: must be a whole number from 1 to 10000"),
    (("axle", 1, "number"), 1, "axle[2].number: must be unique"),
    (("body", "mass"), -1, "body.mass: must be > 0, got -1"),
    (("body", "roll_inertia"), 0.0, "body.roll_inertia: must be > 0"),
    (("body", "pitch_inertia"), DELETE, "body.pitch_inertia: required"),
    (("body", "mass"), [1], "body.mass: must be a number"),
    (("body",), DELETE, "body: required"),
    (("body",), 3, "body: must be a table, got 3"),
    (("model",), "3d", "model: must be one of 'spatial', 'plane', got '3d'"),
    (("unsprung",), "yes", "unsprung: must be true or false, got 'yes'"),
    (("name",), 5, "name: must be a string, got 5"),
    (("wheels",), 4, "wheels: unknown key"),
    (("axle",), {"x": 1}, "axle: must be an array of tables"),
    (("added_mass", 0, "kind"), "two_point", "added_mass[1].kind: must be one of"),
    (("added_mass", 0, "kind"), DELETE, "added_mass[1].kind: required"),
    (("added_mass", 0, "mass"), 0, "added_mass[1].mass: must be > 0"),
    (("added_mass", 0, "spring"), -2.0, "added_mass[1].spring: must be > 0"),
    (("added_mass", 0, "damper"), -2.0, "added_mass[1].damper: must be >= 0"),
    (("added_mass", 0, "y"), DELETE, "added_mass[1].y: required in the spatial model"),
    (("added_mass", 0, "mount"), [], "added_mass[1].mount: unknown key for kind 'one_point'"),
    (("added_mass", 1, "spring"), 1e5, "added_mass[2].spring: unknown key for kind 'multi"),
    (("added_mass", 1, "roll_inertia"), -1.0, "added_mass[2].roll_inertia: must be > 0"),
    (("added_mass", 1, "pitch_inertia"), DELETE, "added_mass[2].pitch_inertia: required"),
    (("added_mass", 1, "mount", 0, "spring"), 0, "added_mass[2].mount[1].spring: must be > 0"),
    (("added_mass", 1, "mount", 2, "damper"), -1, "added_mass[2].mount[3].damper: must be >= 0"),
    (("added_mass", 1, "mount", 1, "dy"), DELETE, "added_mass[2].mount[2].dy: required"),
    (("added_mass", 1, "mount", 1, "dz"), 0.1, "added_mass[2].mount[2].dz: unknown key"),
    (("added_mass", 1, "mount", 1), "x", "added_mass[2].mount[2]: must be a table"),
])
def test_each_rule_names_its_key(path, value, message):
    found = problems(with_change(path, value))
    assert any(p.startswith(message) for p in found), found


def test_fewer_than_two_axles():
    d = base()
    d["axle"] = d["axle"][:1]
    assert "axle: at least 2 axles needed, got 1" in problems(d)


def test_axles_all_at_one_x():
    d = base()
    d["axle"][1]["x"] = 1.2
    assert any(p.startswith("axle: the axles need at least 2 different x") for p in problems(d))


def test_multi_point_needs_three_mounts_not_collinear():
    d = base()
    d["added_mass"][1]["mount"] = d["added_mass"][1]["mount"][:2]
    assert any(p.startswith("added_mass[2].mount: a multi-point mass needs at least 3 mounts")
               for p in problems(d))
    d = base()
    d["added_mass"][1]["mount"][2].update(dx=0.25, dy=0.1)  # all at dx = 0.25: one line
    assert any(p.startswith("added_mass[2].mount: the mounts (dx, dy) must not all lie")
               for p in problems(d))


def test_plane_multi_point_needs_two_distinct_dx():
    d = base(model="plane")
    for m in d["added_mass"][1]["mount"]:
        m["dx"] = 0.2
    assert any(p.startswith("added_mass[2].mount: a multi-point mass in the plane model needs")
               for p in problems(d))


def test_plane_model_ignores_spatial_keys():
    d = base(model="plane")  # keeps roll_inertia, half_track, y, dy: accepted and ignored
    v = Vehicle.from_dict(d)
    assert v.p == 2 and v.dof[:4] == ("a1.z", "a2.z", "a2.pitch", "body.z")
    assert v.inputs == ("h1", "h2")
    assert v.body.roll_inertia is None and v.axles[0].half_track is None


def test_reduced_model_ignores_wheel_masses():
    v = Vehicle.from_dict(base(unsprung=False))
    assert v.m == 0 and v.axles[0].unsprung_mass is None


def test_all_problems_reported_at_once():
    d = base()
    d["body"]["mass"] = -1
    d["axle"][1]["tire"] = -3.0
    d["added_mass"][0]["spring"] = 0
    found = problems(d)
    assert len(found) == 3
    assert found[0].startswith("body.mass")
    err = VehicleSpecError(found)
    assert str(err).splitlines() == found


def test_not_a_table_at_all():
    assert problems([1, 2]) == ["<vehicle>: must be a table, got [1, 2]"]


def test_toml_round_trip_and_errors(tmp_path):
    v = Vehicle.from_dict(base())
    assert loads(v.to_toml()) == v
    f = tmp_path / "v.toml"
    f.write_text(v.to_toml())
    assert load(f) == v
    with pytest.raises(VehicleSpecError, match="not valid TOML"):
        loads("body = [", source="bad.toml")
    with pytest.raises(InputError, match="cannot read"):
        load(tmp_path / "missing.toml")


@pytest.mark.parametrize("name", example_names())
def test_examples_load_and_round_trip(name):
    v = load_example(name)
    assert loads(v.to_toml()) == v
    assert "#" in example_text(name)  # each example says where its values come from


def test_truck_example_has_the_papers_layout():
    v = load_example("truck-8-wheel")
    assert [a.number for a in v.axles] == [1, 3, 2, 4]
    assert [a.x > 0 for a in v.axles] == [True, True, False, False]
    kinds = [a.kind for a in v.added_masses]
    assert kinds == ["one_point", "multi_point", "one_point"]
    assert len(v.added_masses[1].mounts) == 4
    assert (v.n, v.p, v.m) == (5, 3, 8)


@given(vehicle_dicts())
def test_valid_descriptions_round_trip(d):
    v = Vehicle.from_dict(d)
    assert loads(v.to_toml()) == v


toml_like = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5),
    lambda children: st.lists(children, max_size=4)
    | st.dictionaries(st.sampled_from(["mass", "x", "y", "kind", "spring", "tire", "mount",
                                       "axle", "body", "dx", "dy", "model", "unsprung", "name",
                                       "half_track", "number", "added_mass", "other"]),
                      children, max_size=6),
    max_leaves=25,
)


@given(toml_like)
def test_arbitrary_data_raises_only_vehicle_spec_error(data):
    try:
        Vehicle.from_dict(data)
    except VehicleSpecError:
        pass


@given(vehicle_dicts(), st.data())
def test_perturbed_valid_descriptions_raise_only_vehicle_spec_error(d, data):
    """Replace one value anywhere in a valid description by junk."""
    paths = []

    def walk(node, path):
        if isinstance(node, dict):
            for k, v in node.items():
                paths.append(path + (k,))
                walk(v, path + (k,))
        elif isinstance(node, list):
            for i, v in enumerate(node):
                paths.append(path + (i,))
                walk(v, path + (i,))

    walk(d, ())
    path = data.draw(st.sampled_from(paths))
    junk = data.draw(st.one_of(st.none(), st.text(max_size=3), st.floats(), st.integers(),
                               st.lists(st.integers(), max_size=2), st.just(DELETE)))
    try:
        Vehicle.from_dict(with_change(path, junk, d))
    except VehicleSpecError as exc:
        assert exc.problems and all(":" in p for p in exc.problems)
