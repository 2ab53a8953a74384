"""The paper's printed matrices ship with the package and are reachable by name.

``ridecomfort check --against paper:NAME`` and ``ridecomfort example paper:NAME``
need no source tree: every JSON file in ``ridecomfort/examples`` is a
registered transcription, each is for a built-in vehicle, and each is checked
here through the command line from a directory that holds nothing.
"""

from __future__ import annotations

import json
from importlib import resources

import pytest

from ridecomfort import Vehicle
from ridecomfort.examples import (
    EXAMPLES,
    TRANSCRIPTIONS,
    load_example,
    transcription,
    transcription_file,
)
from ridecomfort.exceptions import InputError

#: What checking each shipped transcription on its vehicle must give:
#: (exit status, entries compared, the entries that differ).
EXPECTED = {
    "eq5": (0, {"C": 9}, []),
    "eq6": (1, {"C": 20}, [("C", "c22", "body.roll", "body.roll")]),
}


@pytest.fixture(autouse=True)
def _elsewhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing of the source tree is at hand


def test_every_shipped_json_is_a_registered_transcription_for_a_built_in_vehicle():
    shipped = {p.name for p in resources.files("ridecomfort.examples").iterdir()
               if p.name.endswith(".json")}
    assert shipped == {t.file for t in TRANSCRIPTIONS.values()}
    assert set(EXPECTED) == set(TRANSCRIPTIONS)
    for t in TRANSCRIPTIONS.values():
        assert t.example in EXAMPLES


@pytest.mark.parametrize("name", sorted(TRANSCRIPTIONS))
def test_each_transcription_checks_through_the_command_line(cli, name):
    status, compared, differ = EXPECTED[name]
    example = TRANSCRIPTIONS[name].example
    code, out, err = cli("check", "--example", example, "--against", f"paper:{name}",
                         "--format", "json")
    assert (code, err) == (status, "")
    report = json.loads(out)
    assert report["compared"] == compared
    assert [(m["matrix"], m["block"], m["row"], m["col"]) for m in report["mismatches"]] == differ
    # without a vehicle, the one it is for: the same report
    assert cli("check", "--against", f"paper:{name}", "--format", "json") == (code, out, "")
    code, text, _ = cli("check", "--against", f"paper:{name}")
    assert text.splitlines()[0].startswith(f"{load_example(example).name}: paper:{name} against")
    assert text.rstrip().endswith("DISAGREE" if status else "AGREE")


def test_the_eq6_misprint_is_the_seat_springs_without_the_square_of_their_offset(cli):
    _, out, _ = cli("check", "--against", "paper:eq6", "--format", "json")
    (m,) = json.loads(out)["mismatches"]
    assert "cc1*eY1 + cc2*eY2" in m["formal"] and "cc1*eY1**2 + cc2*eY2**2" in m["derived"]


def test_a_transcription_on_another_vehicle_says_which_it_is_for(cli):
    code, out, err = cli("check", "--example", "car", "--against", "paper:eq5")
    assert (code, out) == (2, "")
    assert err.startswith("ridecomfort: error: paper:eq5 is for --example paper-eq5: dof: ")


def test_an_unknown_transcription_is_bad_input(cli):
    code, _, err = cli("check", "--against", "paper:eq7")
    assert code == 2
    assert err == ("ridecomfort: error: unknown paper transcription 'paper:eq7'; expected one "
                   "of paper:eq5, paper:eq6\n")
    assert cli("example", "paper:eq7")[2] == err
    with pytest.raises(InputError, match="unknown paper transcription"):
        transcription("eq7")


def test_example_lists_the_vehicles_and_the_transcriptions(cli):
    code, out, _ = cli("example", "--list")
    assert code == 0
    vehicles, papers = out.split("\n\n")
    assert [line.split()[0] for line in vehicles.splitlines()[1:]] == list(EXAMPLES)
    assert [line.split()[0] for line in papers.splitlines()[1:]] == [
        f"paper:{k}" for k in TRANSCRIPTIONS]
    for t in TRANSCRIPTIONS.values():
        assert f"(for {t.example})" in papers


@pytest.mark.parametrize("name", sorted(TRANSCRIPTIONS))
def test_example_prints_a_transcription_as_shipped(cli, name):
    code, out, _ = cli("example", f"paper:{name}")
    with transcription_file(name) as path:
        assert (code, out) == (0, path.read_text(encoding="utf-8"))
    assert "C" in json.loads(out) and "source" in json.loads(out)


def test_paper_eq5_is_paper_4_wheel_without_its_seats():
    seats = load_example("paper-4-wheel").to_dict()
    del seats["added_mass"]
    del seats["name"]
    mine = load_example("paper-eq5").to_dict()
    del mine["name"]
    assert mine == seats
    assert Vehicle.from_dict(mine).dof == ("body.z", "body.roll", "body.pitch")
