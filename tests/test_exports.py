"""Exports for other tools (.npz, .mat, CSV): their layout, and reading them (and others') back."""

from __future__ import annotations

import io
import zipfile

import numpy as np
import pytest
import scipy.io
import sympy

from ridecomfort.derive.assembly import assemble
from ridecomfort.derive.crosscheck import check_against
from ridecomfort.examples import example_names, load_example
from ridecomfort.exceptions import InputError
from ridecomfort.io import readback
from ridecomfort.io.exports import write_csv, write_export, write_mat, write_npz
from ridecomfort.io.matrixfile import MATRIX_KEYS, read_matrices

KEYS = MATRIX_KEYS


@pytest.fixture(scope="module")
def car():
    return assemble(load_example("car"))


# -- layouts ------------------------------------------------------------------------------


def test_npz_layout_reads_without_pickle(tmp_path, car):
    path = tmp_path / "car.npz"
    assert write_npz(car, path) == (path,)
    with np.load(path, allow_pickle=False) as f:
        assert sorted(f.files) == sorted([*KEYS, "dof", "inputs", "sizes", "method"])
        for k in KEYS:
            assert f[k].dtype == np.float64
            np.testing.assert_array_equal(f[k], car.matrix(k))  # the same doubles
        assert f["dof"].dtype.kind == "U" and list(f["dof"]) == list(car.dof)
        assert list(f["inputs"]) == list(car.inputs)
        assert f["sizes"].tolist() == [1, 3, 4] and str(f["method"]) == "formal"


def test_npz_is_written_at_exactly_the_path_given(tmp_path, car):
    write_npz(car, tmp_path / "car.data")
    assert [p.name for p in tmp_path.iterdir()] == ["car.data"]  # no .npz appended


def test_mat_layout_for_matlab_and_octave(tmp_path, car):
    path = tmp_path / "car.mat"
    write_mat(car, path)
    info = {name: cls for name, _, cls in scipy.io.whosmat(path)}
    assert info == {**dict.fromkeys(KEYS, "double"), "dof": "cell", "inputs": "cell",
                    "sizes": "double", "method": "char"}
    m = scipy.io.loadmat(path)
    for k in KEYS:
        np.testing.assert_array_equal(m[k], car.matrix(k))
    assert m["dof"].shape == (1, len(car.dof))
    assert [str(c[0]) for c in m["dof"][0]] == list(car.dof)   # dof{1} is 'a1.z'
    assert m["sizes"].tolist() == [[1.0, 3.0, 4.0]] and str(m["method"][0]) == "formal"


def test_csv_layout(tmp_path, car):
    files = write_csv(car, tmp_path / "car-csv")
    assert [f.name for f in files] == ["M.csv", "B.csv", "C.csv", "Kh.csv", "Bh.csv"]
    lines = (tmp_path / "car-csv" / "C.csv").read_text().splitlines()
    assert lines[0] == "C," + ",".join(car.dof)
    assert [ln.split(",")[0] for ln in lines[1:]] == list(car.dof)
    assert (tmp_path / "car-csv" / "Kh.csv").read_text().splitlines()[0] == \
        "Kh," + ",".join(car.inputs)
    values = np.array([[float(x) for x in ln.split(",")[1:]] for ln in lines[1:]])
    np.testing.assert_array_equal(values, car.C)  # repr: the same doubles


def test_csv_symbolic_holds_formulas(tmp_path):
    s = assemble(load_example("paper-4-wheel"), symbolic=True)
    write_csv(s, tmp_path)
    rows = (tmp_path / "C.csv").read_text().splitlines()
    assert rows[3].split(",")[5] == "2*a1*c1 - 2*a2*c2 + cc1*eX1 + cc2*eX2"  # body.z, pitch


@pytest.mark.parametrize("fmt", ["npz", "mat"])
def test_symbolic_matrices_are_refused_by_the_binary_formats(tmp_path, fmt):
    s = assemble(load_example("half-car"), symbolic=True)
    with pytest.raises(InputError, match=f"^{fmt}: holds numbers, not formulas; write "
                       "symbolic matrices as JSON, LaTeX or CSV"):
        write_export(s, fmt, tmp_path / f"x.{fmt}")
    assert not list(tmp_path.iterdir())


def test_unwritable_paths_are_input_errors(tmp_path, car):
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match="cannot make the directory for the CSV files"):
        write_csv(car, tmp_path / "file")
    with pytest.raises(InputError, match="cannot write the npz file"):
        write_npz(car, tmp_path / "missing" / "x.npz")


# -- round trips in Python: write, read, check ----------------------------------------------


@pytest.mark.parametrize("name", example_names())
@pytest.mark.parametrize("fmt", ["npz", "mat", "csv"])
def test_every_example_round_trips_exactly(tmp_path, name, fmt):
    vehicle = load_example(name)
    system = assemble(vehicle)
    path = tmp_path / (f"m.{fmt}" if fmt != "csv" else "m")
    write_export(system, fmt, path)
    mf = read_matrices(path)
    assert mf.format == fmt and mf.dof == system.dof and mf.given == KEYS
    for k in KEYS:
        np.testing.assert_array_equal(mf.as_array(k), system.matrix(k))
    report = check_against(vehicle, mf)
    assert report.agree and not report.symbolic
    assert sum(report.compared.values()) == sum(system.matrix(k).size for k in KEYS)


@pytest.mark.parametrize("name", ["paper-4-wheel", "bus"])
def test_symbolic_csv_round_trips(tmp_path, name):
    vehicle = load_example(name)
    system = assemble(vehicle, symbolic=True)
    write_csv(system, tmp_path)
    mf = read_matrices(tmp_path)
    for k in KEYS:
        assert (mf.matrix(k) - system.matrix(k)).expand() == sympy.zeros(*mf.matrix(k).shape)
    report = check_against(vehicle, mf)
    assert report.agree and report.symbolic


def test_a_planted_error_survives_the_round_trip(tmp_path):
    vehicle = load_example("car")
    system = assemble(vehicle)
    path = tmp_path / "car.npz"
    write_npz(system, path)
    with np.load(path) as f:
        arrays = {k: f[k] for k in f.files}
    arrays["B"][2, 5] *= 1 + 1e-6
    np.savez(path, **arrays)
    report = check_against(vehicle, read_matrices(path))
    assert [(m.matrix, m.row, m.col) for m in report.mismatches] == [
        ("B", system.dof[2], system.dof[5])]


# -- .npz from elsewhere, and hostile ones ------------------------------------------------------


def _npz(tmp_path, name="x.npz", **arrays):
    path = tmp_path / name
    np.savez(path, **arrays)
    return path


def test_a_colleagues_npz_with_a_few_keys(tmp_path):
    path = _npz(tmp_path, C=np.array([[2, -1], [-1, 2]], dtype=np.int32),
                dof=np.array([b"body.z", b"body.pitch"]), source=np.array("FE model"))
    mf = read_matrices(path)
    assert mf.C == sympy.ImmutableMatrix([[2, -1], [-1, 2]])
    assert mf.dof == ("body.z", "body.pitch") and mf.source == "FE model"


@pytest.mark.parametrize(("arrays", "message"), [
    ({"C": np.array([[1, None], [None, 1]], dtype=object)},
     r"C: an object array; refused \(reading it would need pickle\)"),
    ({"C": np.eye(2) * 1j}, r"C: complex numbers; the matrices are real"),
    ({"C": np.zeros((2, 2, 2))}, r"C: expected a 2-D array, got shape \(2, 2, 2\)"),
    ({"C": np.array([["a", "b"]])}, r"C: expected an array of numbers, got dtype kind 'U'"),
    ({"C": np.eye(2), "dof": np.array([1, 2])}, r"dof: expected a 1-D array of strings"),
    ({"C": np.eye(2), "K": np.eye(2)}, r"^K: unknown key; .*here C is the stiffness matrix"),
    ({"C": np.eye(2), "sizes": np.array([1.0, 1.0, 0.0])}, r"sizes: expected 3 integers"),
    ({"C": np.array([[np.nan, 0], [0, 1]])}, r"^C\[1\]\[1\]: expected a finite number, got nan"),
])
def test_bad_npz_arrays(tmp_path, arrays, message):
    path = tmp_path / "x.npz"
    np.savez(path, **arrays)
    with pytest.raises(InputError, match=message):
        read_matrices(path)


def test_a_huge_declared_shape_is_refused_from_the_header(tmp_path):
    path = tmp_path / "huge.npz"
    member = io.BytesIO()
    np.lib.format.write_array_header_1_0(member, {"descr": "<f8", "fortran_order": False,
                                                  "shape": (100000, 100000)})
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("C.npy", b"\x93NUMPY\x01\x00" + member.getvalue()[8:])
    with pytest.raises(InputError, match=r"C: shape \(100000, 100000\); each side must be 1 "
                       r"to 1000"):
        read_matrices(path)


@pytest.mark.parametrize(("content", "message"), [
    (b"PK\x03\x04 not really a zip", r"not a \.npz \(zip\) archive"),
    (b"\x80\x04\x95 a pickle", r"not a \.npz \(zip\) archive"),
])
def test_not_an_npz(tmp_path, content, message):
    path = tmp_path / "x.npz"
    path.write_bytes(content)
    with pytest.raises(InputError, match=message):
        read_matrices(path)


def test_npz_members_that_are_not_arrays(tmp_path):
    path = tmp_path / "x.npz"
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("C.txt", "1")
    with pytest.raises(InputError, match=r"C.txt: not a \.npy array"):
        read_matrices(path)


def test_an_npz_is_recognised_by_its_content(tmp_path, car):
    write_npz(car, tmp_path / "car.bin")
    assert read_matrices(tmp_path / "car.bin").format == "npz"


# -- .mat from MATLAB, and hostile ones -------------------------------------------------------


def test_a_matlab_file_with_a_char_matrix_of_names_and_a_sparse_matrix(tmp_path):
    from scipy.sparse import csc_matrix

    path = tmp_path / "fe.mat"
    scipy.io.savemat(path, {"C": csc_matrix(np.array([[2.0, -1], [-1, 2]])),
                            "dof": np.array(["body.z    ", "body.pitch"]), "note": "from FE"})
    mf = read_matrices(path)
    assert mf.dof == ("body.z", "body.pitch") and mf.note == "from FE"
    assert mf.C == sympy.ImmutableMatrix([[2, -1], [-1, 2]])


def test_matlab_k_for_stiffness_gets_a_hint(tmp_path):
    path = tmp_path / "k.mat"
    scipy.io.savemat(path, {"M": np.eye(2), "K": np.eye(2)})
    with pytest.raises(InputError, match=r"^K: unknown key; .*\(here C is the stiffness matrix "
                       r"and B the damping matrix\)$"):
        read_matrices(path)


@pytest.mark.parametrize(("variables", "message"), [
    ({"C": {"a": 1.0}}, r"C: expected a numeric matrix, got class struct"),
    ({"C": np.eye(2), "dof": np.array([1.0, 2.0])}, r"dof: expected a 1 x n cell array of char "
     r"vectors, got class double"),
    ({"C": np.eye(2) * (1 + 1j)}, r"C: complex numbers"),
    ({"C": np.zeros((1, 1001))}, r"C: shape \(1, 1001\); each side must be 1 to 1000"),
])
def test_bad_mat_variables(tmp_path, variables, message):
    path = tmp_path / "x.mat"
    scipy.io.savemat(path, variables)
    with pytest.raises(InputError, match=message):
        read_matrices(path)


def test_a_compressed_mat_may_inflate_only_so_far(tmp_path, monkeypatch):
    path = tmp_path / "z.mat"
    scipy.io.savemat(path, {"C": np.zeros((300, 300))}, do_compression=True)
    assert path.stat().st_size < 10_000  # 720 kB of zeros, compressed
    monkeypatch.setattr(readback, "MAX_INFLATED_BYTES", 100_000)
    with pytest.raises(InputError, match=r"compressed variables inflate to more than 100000 "
                       r"bytes"):
        read_matrices(path)


def test_matlab_v73_is_refused_with_the_way_out(tmp_path):
    header = b"MATLAB 7.3 MAT-file, Platform: GLNXA64".ljust(116) + b"\x00" * 8 + b"\x00\x02IM"
    path = tmp_path / "v73.mat"
    path.write_bytes(header + b"\x89HDF\r\n\x1a\n" + b"\x00" * 64)
    with pytest.raises(InputError, match=r"MATLAB v7.3 \(HDF5\) file is not read; save it with "
                       r"save\(..., '-v7'\)"):
        read_matrices(path)


def test_garbage_called_mat(tmp_path):
    path = tmp_path / "x.mat"
    path.write_bytes(b"MATLAB" + bytes(range(256)) * 3)
    with pytest.raises(InputError, match="not a readable MATLAB file"):
        read_matrices(path)


# -- CSV from elsewhere ------------------------------------------------------------------------


def _csv(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_a_plain_csv_of_numbers_named_by_its_file(tmp_path):
    mf = read_matrices(_csv(tmp_path, "C.csv", "2,-1\n-1,2\n"))
    assert mf.given == ("C",) and mf.dof is None
    assert mf.C == sympy.ImmutableMatrix([[2, -1], [-1, 2]])


def test_a_csv_with_names_semicolons_a_bom_comments_and_dots(tmp_path):
    text = "\ufeff# exported by hand\nstiffness;body.pitch;body.z\nbody.z;-1;2\nbody.pitch;...;3\n"
    mf = read_matrices(_csv(tmp_path, "c.csv", text))
    assert mf.dof == ("body.z", "body.pitch")
    # the columns are put in the order of the rows
    assert mf.C[0, 0] == 2 and mf.C[0, 1] == -1 and mf.C[1, 0] == 3
    assert mf.missing["C"] == {(1, 1)}


def test_a_csv_names_its_matrix_in_the_corner(tmp_path):
    mf = read_matrices(_csv(tmp_path, "road.csv", "Kh,h1,h2\nw1.z,cg1,0\nw2.z,0,cg2\n"))
    assert mf.given == ("Kh",) and mf.inputs == ("h1", "h2") and mf.Kh[1, 1] == sympy.Symbol("cg2")


@pytest.mark.parametrize(("name", "text", "message"), [
    ("x.csv", ",a,b\na,1,0\nb,0,1\n", r"which matrix is this\? Put M, B, C, Kh or Bh in the "
     r"top-left cell, or name the file C.csv"),
    ("M.csv", "C,a\na,1\n", r"the top-left cell names C, the file name M"),
    ("C.csv", "C,a,b\na,1,\nb,0,1\n", r"^C\[1\]\[2\]: empty: write 0, or '...' for an entry "
     r"not given$"),
    ("C.csv", "1,nan\n0,1\n", r"^C\[1\]\[2\]: expected a finite number, got nan$"),
    ("C.csv", "C,a,b\na,1,0\nb,0\n", r"C.csv: rows of 2 and 3 cells; every row must have as "
     r"many as the first \(3\)$"),
    ("C.csv", "C,a,b\na,1,0\nc,0,1\n", r"the columns of C are a, b; its rows are a, c"),
    ("C.csv", "C,a,b\n", r"a header row and no matrix rows"),
    ("C.csv", "# nothing\n\n", r"no rows"),
    ("C.csv", "C,a\na,\"1\n", r"not valid CSV"),
])
def test_bad_csv(tmp_path, name, text, message):
    with pytest.raises(InputError, match=message):
        read_matrices(_csv(tmp_path, name, text))


def test_a_csv_directory_with_rows_in_another_order(tmp_path):
    vehicle = load_example("half-car")
    system = assemble(vehicle)
    write_csv(system, tmp_path)
    lines = (tmp_path / "B.csv").read_text().splitlines()
    (tmp_path / "B.csv").write_text("\n".join([lines[0], *reversed(lines[1:])]) + "\n")
    (tmp_path / "notes.txt").write_text("not read")
    mf = read_matrices(tmp_path)
    np.testing.assert_array_equal(mf.as_array("B"), system.B)
    assert check_against(vehicle, mf).agree


def test_bad_csv_directories(tmp_path):
    with pytest.raises(InputError, match="a directory without M.csv, B.csv, C.csv, Kh.csv or "
                       "Bh.csv"):
        read_matrices(tmp_path)
    _csv(tmp_path, "M.csv", "M,a\na,1\n")
    _csv(tmp_path, "C.csv", "5\n")
    with pytest.raises(InputError, match="name them in all files or in none"):
        read_matrices(tmp_path)
    _csv(tmp_path, "C.csv", "C,b\nb,5\n")
    with pytest.raises(InputError, match=r"C.csv: rows b; the first file has a"):
        read_matrices(tmp_path)


# -- the MATLAB reader itself: hand-made files, both byte orders, and broken ones ---------------


def _element(order, mtype, payload):
    import struct

    pad = b"\0" * (-len(payload) % 8)
    return struct.pack(order + "II", mtype, len(payload)) + payload + pad


def _mat_file(order, name, values, cls=6, mtype=9, code="d"):
    """A MATLAB 5 file with one 2-D numeric variable, written by hand from the format."""
    import struct

    rows, cols = values.shape
    body = (_element(order, 6, struct.pack(order + "II", cls, 0))
            + _element(order, 5, struct.pack(order + "ii", rows, cols))
            + _element(order, 1, name.encode())
            + _element(order, mtype, struct.pack(order + f"{rows * cols}{code}",
                                                 *values.ravel(order="F"))))
    header = b"MATLAB 5.0 MAT-file, written by hand".ljust(116) + b"\0" * 8
    header += struct.pack(order + "H", 0x0100) + (b"IM" if order == "<" else b"MI")
    return header + _element(order, 14, body)


@pytest.mark.parametrize("order", ["<", ">"])
def test_the_mat_reader_reads_both_byte_orders(tmp_path, order):
    values = np.array([[2.0, -1.0, 0.0], [-1.0, 2.5, 0.0]])
    (tmp_path / "Kh.mat").write_bytes(_mat_file(order, "Kh", values))
    mf = read_matrices(tmp_path / "Kh.mat")
    np.testing.assert_array_equal(mf.as_array("Kh"), values)


def test_the_mat_reader_takes_doubles_stored_as_small_integers(tmp_path):
    values = np.array([[3, 0], [0, 250]])
    (tmp_path / "M.mat").write_bytes(_mat_file("<", "M", values, mtype=2, code="B"))
    assert read_matrices(tmp_path / "M.mat").M == sympy.ImmutableMatrix([[3, 0], [0, 250]])


def test_what_savemat_writes_reads_back(tmp_path):
    from scipy.sparse import csc_matrix

    path = tmp_path / "all.mat"
    scipy.io.savemat(path, {"M": np.diag([1.5, 2.0]).astype(np.float32),
                            "B": csc_matrix(np.array([[0.0, 1], [1, 0]])),
                            "C": np.array([[4, -1], [-1, 4]], dtype=np.int16),
                            "dof": np.array(["body.z", "w1.z"], dtype=object),
                            "symbolic": False, "source": "Octave"}, do_compression=True)
    mf = read_matrices(path)
    assert mf.M == sympy.ImmutableMatrix([[sympy.Rational(3, 2), 0], [0, 2]])
    assert mf.B == sympy.ImmutableMatrix([[0, 1], [1, 0]])
    assert mf.C == sympy.ImmutableMatrix([[4, -1], [-1, 4]])
    assert mf.dof == ("body.z", "w1.z") and mf.symbolic is False and mf.source == "Octave"


def test_format_4_is_refused_with_the_way_out(tmp_path):
    path = tmp_path / "v4.mat"
    scipy.io.savemat(path, {"C": np.eye(2)}, format="4")
    with pytest.raises(InputError, match=r"not a MATLAB 5 or 7 file \(MATLAB's format 4 is not "
                       r"read: save it with save\(..., '-v7'\)\)"):
        read_matrices(path)


@pytest.mark.parametrize("name", ["base.mat", "compressed.mat", "base.npz"])
def test_broken_binary_files_are_refused_never_a_crash(tmp_path, name, car):
    """Bytes flipped or cut off: an InputError every time (scipy's loadmat crashed on some)."""
    import random

    path = tmp_path / name
    if name == "compressed.mat":
        scipy.io.savemat(path, {"C": car.C, "dof": np.array(car.dof, dtype=object)},
                         do_compression=True)
    else:
        write_export(car, name.rsplit(".", 1)[1], path)
    base = path.read_bytes()
    rng = random.Random(7)
    broken = tmp_path / f"broken.{name.rsplit('.', 1)[1]}"
    for _ in range(150):
        data = bytearray(base)
        if rng.random() < 0.3:
            data = data[:rng.randrange(len(data))]
        else:
            for _ in range(rng.randint(1, 8)):
                data[rng.randrange(len(data))] = rng.randrange(256)
        broken.write_bytes(bytes(data))
        try:
            read_matrices(broken)
        except InputError:
            pass
