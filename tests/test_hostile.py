"""Hostile and extreme input (issue 12): the promises the command line and the API keep.

The promise: bad input gives exit 2 and exactly one line on stderr
(``ridecomfort: error: ...``, naming key, value and rule), never a
traceback or a numpy warning; a check that finds a real difference exits 1;
valid input exits 0 with finite, correct numbers; every run is bounded in
time and memory.  Each test states that promise for one way it was found
broken (the catalogue is ``/work/notes/hostile.md``, grouped by the issue's
classes A-G); a test that fails on today's program is marked
``xfail(strict=True)`` with the cause, so the fixer removes the marker as
each way is closed (an unexpected pass fails the suite).

The program is driven only through its command line (in process by the
``cli`` fixture, or in a subprocess ``python -m ridecomfort`` under
``RLIMIT_AS`` and a timeout where memory or time is the point) and through
the top-level names of ``ridecomfort`` and ``lagrange``.  In-process runs
are bounded in time by ``SIGALRM`` and record Python warnings (numpy's
RuntimeWarnings) instead of letting pytest swallow them.

The size cases run under an address-space limit of :data:`MEMORY_MIB`: a
memory budget that refuses a size up front must take such a limit into
account (as it takes the machine's memory), or these runs fail with a
MemoryError instead of the refusal.

Tests marked ``slow`` are skipped unless ``-m slow`` is given or
``RIDECOMFORT_SLOW_TESTS=1`` is set.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import lagrange
import ridecomfort as rc
from ridecomfort.cli.roadspec import parse_road

# -- markers and limits ------------------------------------------------------------


def xfail(cause: str):
    """Fails on today's program for `cause`; strict, so a fix shows as XPASS."""
    return pytest.mark.xfail(strict=True, reason=f"issue 12: {cause}")


def failing(values, ids, cause: str, *, names=None):
    """Parameters of which those named in `ids` still fail for `cause` (strict xfail)."""
    names = list(values) if names is None else names
    return [pytest.param(v, id=n, marks=xfail(cause) if n in ids else ())
            for v, n in zip(values, names, strict=True)]


#: Longest acceptable error line (the issue found lines of 30-110 MB).
MAX_LINE = 2000
#: Address-space limit of the size cases, MiB (a plain run needs about 400).
MEMORY_MIB = 768
#: Time limit of an in-process run, s (a refusal or a small result takes well under 1 s).
QUICK = 4.0

_HANDLED_LINE = re.compile(r"ridecomfort(?: [a-z]+)?: error: \S")
_NONFINITE_TEXT = re.compile(r"(?<![\w.])[-+]?(?:nan|inf)(?![\w])", re.IGNORECASE)


@pytest.fixture(autouse=True)
def _slow_gate(request):
    if request.node.get_closest_marker("slow") is None:
        return
    expr = request.config.getoption("markexpr", "") or ""
    if os.environ.get("RIDECOMFORT_SLOW_TESTS") or ("slow" in expr and "not slow" not in expr):
        return
    pytest.skip("slow: run with -m slow or RIDECOMFORT_SLOW_TESTS=1")


# -- running the program -----------------------------------------------------------


class _TimeLimit(BaseException):
    """Raised by SIGALRM inside an in-process run (a BaseException: nothing catches it)."""


@contextlib.contextmanager
def _time_limit(seconds: float):
    def expired(signum, frame):
        raise _TimeLimit

    old = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


@dataclass
class Outcome:
    """What one run did: exit status (or "timeout"/"raised"), output, warnings."""

    status: Any
    out: str
    err: str
    warned: list[str] = field(default_factory=list)
    error: BaseException | None = None
    seconds: float = 0.0

    def __str__(self) -> str:
        head = f"status {self.status!r} after {self.seconds:.1f} s"
        if self.error is not None:
            head += f", {type(self.error).__name__}: {str(self.error)[:300]}"
        if self.warned:
            head += f", warnings: {self.warned[:3]}"
        return f"{head}\nstderr: {self.err[:600]!r}\nstdout: {self.out[:300]!r}"


@pytest.fixture
def ride(cli, capsys):
    """``ridecomfort ARGS`` in process, bounded by `timeout`, warnings recorded."""

    def run(*argv, timeout: float = QUICK) -> Outcome:
        status, out, err, error = None, "", "", None
        start = time.perf_counter()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                with _time_limit(timeout):
                    status, out, err = cli(*map(str, argv))
            except _TimeLimit:
                status, error = "timeout", TimeoutError(f"no answer within {timeout} s")
            except Exception as exc:  # a traceback the user would see
                status, error = "raised", exc
        if error is not None:
            out, err = capsys.readouterr()
        return Outcome(status, out, err, [f"{w.category.__name__}: {w.message}" for w in caught],
                       error, time.perf_counter() - start)

    return run


_LIMITED = ("import resource, runpy, sys\n"
            "limit = int(sys.argv.pop(1)) << 20\n"
            "resource.setrlimit(resource.RLIMIT_AS, (limit, limit))\n"
            "sys.argv[0] = 'ridecomfort'\n"
            "runpy.run_module('ridecomfort', run_name='__main__', alter_sys=True)\n")


def isolated(*argv, memory_mib: int = MEMORY_MIB, timeout: float = 20.0,
             stdin: bytes | None = None) -> Outcome:
    """``python -m ridecomfort ARGS`` in a subprocess under RLIMIT_AS and a timeout.

    The limit is set by the child itself before it imports anything (no ``preexec_fn``,
    which is unsafe while other threads run).
    """
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
               MKL_NUM_THREADS="1", MPLBACKEND="Agg")
    start = time.perf_counter()
    try:
        p = subprocess.run([sys.executable, "-c", _LIMITED, str(memory_mib), *map(str, argv)],
                           input=stdin if stdin is not None else b"", capture_output=True,
                           timeout=timeout, env=env)
    except subprocess.TimeoutExpired as exc:
        return Outcome("timeout", (exc.stdout or b"").decode(errors="replace"),
                       (exc.stderr or b"").decode(errors="replace"),
                       error=TimeoutError(f"no answer within {timeout} s"),
                       seconds=time.perf_counter() - start)
    return Outcome(p.returncode, p.stdout.decode(errors="replace"),
                   p.stderr.decode(errors="replace"), seconds=time.perf_counter() - start)


#: The subprocess cases: id -> (argv, options of :func:`isolated`); ``@name`` in argv is
#: a file of :data:`_ISOLATED_FILES` (written once per module).  They run side by side.
_ISOLATED: dict[str, tuple[tuple, dict]] = {}
_ISOLATED_FILES: dict[str, Any] = {}


def _case(case_id: str, *argv, **options) -> str:
    _ISOLATED[case_id] = (tuple(map(str, argv)), options)
    return case_id


class _Pool:
    """Starts every subprocess case the session selected, side by side, on first use."""

    def __init__(self, session, folder: Path):
        self.folder = folder
        wanted = {item.callspec.params.get("case") for item in session.items
                  if item.module is sys.modules[__name__] and hasattr(item, "callspec")}
        self.wanted = [c for c in _ISOLATED if c in wanted]
        self.futures: dict = {}

    def get(self, case_id: str) -> Outcome:
        if not self.futures:
            from concurrent.futures import ThreadPoolExecutor

            self.executor = ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2))
            for c in dict.fromkeys([case_id, *self.wanted]):
                self.futures[c] = self.executor.submit(self._run, c)
        if case_id not in self.futures:
            self.futures[case_id] = self.executor.submit(self._run, case_id)
        return self.futures[case_id].result()

    def _run(self, case_id: str) -> Outcome:
        argv, options = _ISOLATED[case_id]
        if callable(options.get("run")):
            return options["run"]()
        paths = []
        for a in argv:
            if a.startswith("@"):
                path = self.folder / a[1:]
                if not path.exists():
                    make = _ISOLATED_FILES[a[1:]]
                    path.write_text(make() if callable(make) else make, encoding="utf-8")
                a = str(path)
            paths.append(a)
        return isolated(*paths, **options)


@pytest.fixture(scope="module")
def pool(request, tmp_path_factory):
    p = _Pool(request.session, tmp_path_factory.mktemp("isolated"))
    yield p
    if p.futures:
        p.executor.shutdown(wait=True)


@contextlib.contextmanager
def fifo_feeding(path: Path, data: bytes):
    """A named pipe at `path` that a thread fills with `data` (st_size 0, like a device)."""
    import threading

    os.mkfifo(path)

    def feed():
        with contextlib.suppress(BrokenPipeError, OSError), open(path, "wb") as fh:
            fh.write(data)

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    try:
        yield path
    finally:
        if writer.is_alive():  # nobody opened it, or stopped reading: release the writer
            with contextlib.suppress(OSError):
                fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
                time.sleep(0.05)
                os.close(fd)
        writer.join(timeout=5)


def _clean(o: Outcome) -> None:
    assert o.error is None, str(o)
    assert "Traceback" not in o.err and "Warning" not in o.err, str(o)
    assert not o.warned, str(o)


def assert_handled(o: Outcome, *, mentions: tuple[str, ...] = ()) -> str:
    """Exit 2 with exactly one bounded ``ridecomfort: error:`` line; returns the line."""
    _clean(o)
    assert o.status == 2, str(o)
    lines = o.err.splitlines()
    assert len(lines) == 1, str(o)
    line = lines[0]
    assert _HANDLED_LINE.match(line), str(o)
    assert len(line) <= MAX_LINE, f"error line of {len(line)} characters: {line[:300]}..."
    for word in mentions:
        assert word.lower() in line.lower(), f"{word!r} not named in: {line}"
    return line


def assert_refused_or_differs(o: Outcome) -> None:
    """A real difference (exit 1, no stderr) or bad input (exit 2, one line): never AGREE."""
    _clean(o)
    assert o.status in (1, 2), str(o)
    if o.status == 2:
        assert_handled(o)
    else:
        assert o.err == "", str(o)


def finite_json(text: str) -> Any:
    """Parsed JSON whose numbers are all finite (JSON null is allowed)."""

    def refuse(constant):
        raise AssertionError(f"non-finite {constant} in the JSON output")

    data = json.loads(text, parse_constant=refuse)

    def walk(x):
        if isinstance(x, float):
            assert math.isfinite(x), f"non-finite {x} in the JSON output"
        elif isinstance(x, dict):
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)

    walk(data)
    return data


def assert_ok(o: Outcome, *, json_output: bool = False) -> Any:
    """Exit 0, nothing on stderr, finite numbers in the output."""
    _clean(o)
    assert o.status == 0, str(o)
    assert o.err == "", str(o)
    if json_output:
        return finite_json(o.out)
    assert not _NONFINITE_TEXT.search(o.out), f"non-finite number in: {o.out[:600]}"
    return o.out


# -- input files ---------------------------------------------------------------------


def vehicle_toml(example: str = "car", **edits: str) -> str:
    """An example's TOML with values replaced by raw TOML text, keyed ``axle[1].spring``."""
    text = rc.load_example(example).to_toml()
    counts: dict[str, int] = {}
    path, out, used = "", [], set()
    for line in text.splitlines():
        head = re.fullmatch(r"\[\[(\w+)\]\]|\[(\w+)\]", line.strip())
        if head:
            name = head.group(1) or head.group(2)
            if head.group(1):
                counts[name] = counts.get(name, 0) + 1
                path = f"{name}[{counts[name]}]"
            else:
                path = name
        else:
            key, eq, _ = line.partition(" = ")
            where = f"{path}.{key}" if path else key
            if eq and where in edits:
                line = f"{key} = {edits[where]}"
                used.add(where)
        out.append(line)
    assert used == set(edits), f"no such keys in {example}: {set(edits) - used}"
    return "\n".join(out) + "\n"


def write(tmp_path: Path, name: str, text: str | bytes) -> Path:
    p = tmp_path / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text, encoding="utf-8")
    return p


def against_file(tmp_path: Path, entry00: Any, *, name: str = "against.json") -> Path:
    """The paper-4-wheel C with entry [1][1] replaced, the last two rows left out."""
    rows = [["cc1", "0", "-cc1", "cc1*eY1", "-cc1*eX1"],
            ["0", "cc2", "-cc2", "cc2*eY2", "-cc2*eX2"],
            ["-cc1", "-cc2", "2*c1 + 2*c2 + cc1 + cc2", "-cc1*eY1 - cc2*eY2",
             "2*a1*c1 - 2*a2*c2 + cc1*eX1 + cc2*eX2"],
            ["..."] * 5, ["..."] * 5]
    rows[0][0] = entry00
    return write(tmp_path, name, json.dumps({"C": rows}))


def numeric_C(value00: float) -> str:
    """A 5 x 5 C of zeros with C[1][1] = value00 (the issue's r10.json for 1e200)."""
    rows = [[0.0] * 5 for _ in range(5)]
    rows[0][0] = value00
    return json.dumps({"C": rows})


def paper_C_mismatches(value00: float) -> int:
    """How many entries of numeric_C(value00) differ from the derived C of paper-4-wheel."""
    C = np.asarray(rc.derive_system(rc.load_example("paper-4-wheel")).matrix("C"), dtype=float)
    given = np.zeros_like(C)
    given[0, 0] = value00
    return int(np.count_nonzero(given != C))


# ======================================================================================
# A. False verification results of `check`
# ======================================================================================


@pytest.mark.parametrize("value", [1e200, 1e308])
def test_a1_huge_entry_is_never_agree(ride, tmp_path, value):
    f = write(tmp_path, "r10.json", numeric_C(value))
    o = ride("check", "--example", "paper-4-wheel", "--against", f, "--format", "json")
    assert_refused_or_differs(o)
    if o.status == 1:
        assert len(json.loads(o.out)["mismatches"]) == paper_C_mismatches(value)


def test_a1_huge_entry_in_toml_is_never_agree(ride, tmp_path):
    f = write(tmp_path, "r10.toml", "C = [[1e200,0,0,0,0],[0,0,0,0,0],[0,0,0,0,0],"
              "[0,0,0,0,0],[0,0,0,0,0]]\n")
    assert_refused_or_differs(ride("check", "--example", "paper-4-wheel", "--against", f))


def test_a1_vehicle_with_overflowing_tolerance_is_not_agree(ride, tmp_path):
    f = write(tmp_path, "v.toml", vehicle_toml(**{"axle[1].spring": "1e300"}))
    o = ride("check", f)
    assert_handled(o, mentions=("axle[1].spring",))


def test_a2_one_large_entry_does_not_mask_the_others(ride, tmp_path):
    f = write(tmp_path, "r30.json", numeric_C(1e30))
    o = ride("check", "--example", "paper-4-wheel", "--against", f, "--format", "json")
    _clean(o)
    assert o.status == 1, str(o)
    assert len(json.loads(o.out)["mismatches"]) == paper_C_mismatches(1e30) == 23


@pytest.mark.parametrize("entry", ["...", None], ids=["dots", "null"])
def test_a3_nothing_compared_is_not_agree(ride, tmp_path, entry):
    f = write(tmp_path, "none.json", json.dumps({"C": [[entry] * 5] * 5}))
    o = ride("check", "--example", "paper-4-wheel", "--against", f)
    assert_refused_or_differs(o)


@pytest.mark.parametrize("rtol", ["inf", "1e300", "2", "1e-300"])
def test_a4_rtol_out_of_range_is_refused(ride, rtol):
    assert_handled(ride("check", "--example", "paper-4-wheel", "--rtol", rtol),
                   mentions=("--rtol",))


@pytest.mark.parametrize("rtol", [math.nan, math.inf, -1.0, "x"])
def test_a4_api_rtol_is_validated(rtol):
    vehicle = rc.load_example("paper-4-wheel")
    with pytest.raises(rc.RideComfortError):
        rc.crosscheck(vehicle, rtol=rtol)


@pytest.mark.parametrize("edit", [{"axle[1].spring": "1e308"}, {"axle[1].x": "1e300"}],
                         ids=["spring", "x"])
def test_a5_overflow_is_bad_input_not_a_disagreement(ride, tmp_path, edit):
    f = write(tmp_path, "v.toml", vehicle_toml(**edit))
    assert_handled(ride("check", f), mentions=tuple(edit))


# ======================================================================================
# B. Tracebacks instead of exit 2
# ======================================================================================

_DEEP_TOML = "x = " + "[" * 1000 + "]" * 1000 + "\n"
_DEEP_INLINE = "x = " + "{a=" * 600 + "1" + "}" * 600 + "\n"


@pytest.mark.parametrize("text", [_DEEP_TOML, _DEEP_INLINE], ids=["arrays", "tables"])
def test_b1_deep_nesting_in_a_vehicle_file(ride, tmp_path, text):
    assert_handled(ride("matrices", write(tmp_path, "deep.toml", text)))


def test_b1_deep_nesting_api():
    with pytest.raises(rc.RideComfortError):
        rc.loads(_DEEP_TOML)


def test_b1_deep_nesting_in_paper_data(ride, tmp_path):
    f = write(tmp_path, "deep.json", '{"vehicles": ' + "[" * 100000 + "]" * 100000 + "}")
    assert_handled(ride("paper", "--data", f))


_BIG_INT = "1" + "0" * 5000


@pytest.mark.parametrize("where", failing(
    ["vehicle", "against-toml", "paper-data"], set(),
    "ints of more than 4300 digits: Python's int-str limit raises ValueError in the readers"))
def test_b2_five_thousand_digit_integers(ride, tmp_path, where):
    if where == "vehicle":
        o = ride("matrices", write(tmp_path, "v.toml",
                                   vehicle_toml(**{"body.mass": _BIG_INT})))
    elif where == "against-toml":
        f = write(tmp_path, "c.toml", f"C = [[{_BIG_INT},0,0,0,0],[0,0,0,0,0],[0,0,0,0,0],"
                  "[0,0,0,0,0],[0,0,0,0,0]]\n")
        o = ride("check", "--example", "paper-4-wheel", "--against", f)
    else:
        o = ride("paper", "--data", write(tmp_path, "p.json", '{"vehicles": ' + _BIG_INT + "}"))
    assert_handled(o)


def test_b2_five_thousand_digit_integer_api():
    d = rc.load_example("car").to_dict()
    d["body"]["mass"] = 10**5000
    with pytest.raises(rc.VehicleSpecError, match=r"body\.mass"):
        rc.Vehicle.from_dict(d)


_OVERFLOWING = [  # (key, TOML value): physically absurd, finite as a float
    ("axle[1].lever_ratio", "1e200"),   # OverflowError in Axle.wheel_spring
    ("axle[1].spring", "1e308"),        # inf in C
    ("axle[1].spring", "1e300"),        # finite C, nonsense modes
    ("axle[1].x", "1e300"),             # inf in B, C
    ("axle[1].half_track", "1e300"),    # inf in B, C
    ("axle[1].damper", "1e300"),        # nonsense modes
    ("axle[1].tire", "1e-300"),         # nonsense modes
    ("body.mass", "1e-300"),            # NaN in modes
    ("body.mass", "5e-324"),            # lagrange MassMatrixError traceback
    ("added_mass[1].y", "1e300"),       # inf in C
]


@pytest.mark.parametrize("command", [("matrices", "--format", "json"), ("matrices",),
                                     ("modes", "--format", "json"), ("modes",),
                                     ("equations", "--numeric"), ("check",)],
                         ids=["matrices-json", "matrices", "modes-json", "modes", "equations",
                              "check"])
@pytest.mark.parametrize(("key", "value"), _OVERFLOWING,
                         ids=[f"{k}={v}" for k, v in _OVERFLOWING])
def test_b3_f1_implausible_vehicle_values_are_refused(ride, tmp_path, command, key, value):
    f = write(tmp_path, "v.toml", vehicle_toml(**{key: value}))
    assert_handled(ride(command[0], f, *command[1:]), mentions=(key,))


@pytest.mark.parametrize(("key", "value"), [("lever_ratio", 1e200), ("spring", 1e308),
                                            ("x", 1e300)])
def test_b3_implausible_values_api(key, value):
    d = rc.load_example("car").to_dict()
    d["axle"][0][key] = value
    with pytest.raises(rc.VehicleSpecError, match=rf"axle\[1\]\.{key}"):
        rc.Vehicle.from_dict(d)


@pytest.mark.parametrize("road", ["bump:height=0.05,length=0.5,start=1e308",
                                  "pothole:depth=0.05,length=0.5,start=-1e308"])
@pytest.mark.parametrize("command", ["simulate", "comfort"])
def test_b4_far_away_bump(ride, command, road):
    o = ride(command, "--example", "car", "--road", road, "--speed", 10, "--duration", 2)
    assert_handled(o, mentions=("start",))


@pytest.mark.parametrize("command", [
    ("simulate", "--example", "car", "--road", "flat", "--speed", "10", "--duration", "1"),
    ("frf", "--example", "car", "--speed", "20"),
], ids=["simulate", "frf"])
def test_b5_plot_format_unknown(ride, tmp_path, command):
    o = ride(*command, "--plot", tmp_path / "p.xyz")
    assert_handled(o, mentions=("--plot",))


def test_b6_negative_seed(ride):
    assert_handled(ride("check", "--family", 3, "--seed", -1), mentions=("--seed",))


@pytest.mark.parametrize("seed", [-1, "x", 2.5])
def test_b6_iso8608_seed_api(seed):
    with pytest.raises(rc.RideComfortError):
        rc.iso8608("C", seed=seed)


_DEV_ZERO = [
    _case("dev-zero-vehicle", "matrices", "/dev/zero", timeout=30),
    _case("dev-zero-against", "check", "--example", "car", "--against", "/dev/zero", timeout=30),
    _case("dev-zero-csv-road", "simulate", "--example", "car", "--road", "csv:file=/dev/zero",
          "--speed", 10, "--duration", 1, timeout=30),
    _case("dev-zero-paper-data", "paper", "--data", "/dev/zero", timeout=30),
]


@pytest.mark.parametrize("case", failing(
    _DEV_ZERO, set(),
    "a device reports size 0, so the size cap is bypassed (CSV road and paper data have no "
    "cap): MemoryError after reading GBs"))
def test_b7_dev_zero_is_refused_within_memory(pool, case):
    assert_handled(pool.get(case))


def test_b7_pipe_is_held_to_the_size_cap(ride, tmp_path):
    stream = b'{"C": [[1]]}' + b" " * 11_000_000
    with fifo_feeding(tmp_path / "pipe", stream) as f:
        o = ride("check", "--example", "paper-4-wheel", "--against", f)
    assert_handled(o)
    assert re.search(r"byte|MB", o.err), str(o)


def test_b7_vehicle_from_a_pipe_still_works(ride, tmp_path):
    with fifo_feeding(tmp_path / "pipe", rc.load_example("car").to_toml().encode()) as f:
        o = ride("matrices", f, "--format", "json", timeout=30)
    assert assert_ok(o, json_output=True)["dof"][0] == "a1.z"


def test_b8_paper_data_not_utf8(ride, tmp_path):
    assert_handled(ride("paper", "--data", write(tmp_path, "p.json", b'{"a": "\xff\xfe"}')))


def test_b9_lagrange_errors_reach_the_user_as_one_line(ride, tmp_path):
    f = write(tmp_path, "v.toml", vehicle_toml(**{"body.mass": "5e-324"}))
    assert_handled(ride("check", f))


def test_b10_astronomic_point_count(ride):
    o = ride("frf", "--example", "car", "--speed", 20, "--points", "99999999999999999999999")
    assert_handled(o, mentions=("--points",))


def _api_misuse():
    vehicle = rc.load_example("car")
    system = rc.assemble(vehicle)
    return {
        "simulate-road-None": lambda: rc.simulate(system, None, speed=10, duration=1),
        "simulate-road-str": lambda: rc.simulate(system, "flat", speed=10, duration=1),
        "crosscheck-None": lambda: rc.crosscheck(None),
        "check_against-None": lambda: rc.check_against(vehicle, None),
        "iso8608-n_min-str": lambda: rc.iso8608("C", n_min="x"),
        "iso8608-lines-huge": lambda: rc.iso8608("C", lines=10**12),
    }


@pytest.mark.parametrize("case", list(_api_misuse()))
def test_b11_api_misuse_raises_the_package_errors(case):
    call = _api_misuse()[case]
    with pytest.raises(rc.RideComfortError):
        call()


@pytest.mark.parametrize(("argv", "named"), [
    (("modes", "@v", "--format", "json"), "body.mass"),
    (("frf", "--example", "car", "--speed", "20", "--fmax", "1e300", "--fmin", "1e-300",
      "--format", "json"), "--fmax"),
], ids=["modes-mass-1e-300", "frf-fmax-1e300"])
def test_b12_non_finite_results_never_reach_json(ride, tmp_path, argv, named):
    f = write(tmp_path, "v.toml", vehicle_toml(**{"body.mass": "1e-300"}))
    assert_handled(ride(*(str(f) if a == "@v" else a for a in argv)), mentions=(named,))


# ======================================================================================
# C. Formulas in --against
# ======================================================================================


def test_c1_coefficient_bomb(ride, tmp_path):
    f = against_file(tmp_path, "(((2*a1)**100)**100)**100")
    assert_refused_or_differs(ride("check", "--example", "paper-4-wheel", "--against", f))


@pytest.mark.parametrize("formula", [
    "(" + "+".join(f"a{i}" for i in range(1, 16)) + ")**100",
    pytest.param("(a1+a2+a3+a4)**100*(b1+b2+b3+b4)**100", marks=pytest.mark.slow),
], ids=["sum15-pow100", "product-of-powers"])
def test_c2_expansion_bomb_is_bounded(ride, tmp_path, formula):
    f = against_file(tmp_path, formula)
    o = ride("check", "--example", "paper-4-wheel", "--against", f, timeout=2.0)
    assert_refused_or_differs(o)


@pytest.mark.parametrize("name", ["ccl", "foo", "nan", "inf", "oo", "zoo"])
def test_c3_unknown_names_are_bad_input(ride, tmp_path, name):
    f = against_file(tmp_path, f"cc1 + 0*{name}" if name != "ccl" else "ccl")
    o = ride("check", "--example", "paper-4-wheel", "--against", f)
    assert_handled(o, mentions=(name,))


def test_c_formula_guards_that_hold(ride, tmp_path):
    """Limits that work today: nesting, exponent, literal size, division by zero."""
    for formula in ["(" * 70 + "cc1" + ")" * 70, "((a1+a2)**100)**100", "1e99999",
                    "cc1/(a1-a1)", "cc1 + 0**-1"]:
        f = against_file(tmp_path, formula)
        assert_handled(ride("check", "--example", "paper-4-wheel", "--against", f, timeout=30))
    f = against_file(tmp_path, "cc1")
    o = ride("check", "--example", "paper-4-wheel", "--against", f, timeout=30)
    _clean(o)
    assert o.status == 0 and o.out.rstrip().endswith("AGREE")


# ======================================================================================
# D. Sizes that exhaust memory or time
# ======================================================================================


def _axles_toml(count: int) -> str:
    head = ('name = "long"\nmodel = "spatial"\nunsprung = true\n\n[body]\nmass = 1250.0\n'
            "roll_inertia = 480.0\npitch_inertia = 2000.0\n")
    axle = ("\n[[axle]]\nx = {x}\nhalf_track = 0.8\nspring = 30000.0\ndamper = 2000.0\n"
            "tire = 200000.0\ntire_damping = 100.0\nunsprung_mass = 40.0\n")
    return head + "".join(axle.format(x=2.0 - 0.5 * j) for j in range(count))


_ISOLATED_FILES["long.toml"] = lambda: _axles_toml(100)
_ISOLATED_FILES["too-long.toml"] = lambda: _axles_toml(250)


@pytest.mark.parametrize("case", [_case("axles-100", "frf", "@long.toml", "--speed", 20,
                                        "--points", 2, "--format", "json", timeout=60)])
def test_d1_the_most_axles_allowed_fit_in_memory(pool, case):
    """100 axles (the schema's limit): the assembly is O(members) in memory, not O(N^3)."""
    data = assert_ok(pool.get(case), json_output=True)
    assert len(data["frequency_hz"]) == 2


@pytest.mark.parametrize("case", [_case("axles-250", "frf", "@too-long.toml", "--speed", 20,
                                        "--points", 2, "--format", "json", timeout=60)])
def test_d1_more_axles_are_refused_with_the_limit(pool, case):
    line = assert_handled(pool.get(case))
    assert "axle: at most 100 allowed" in line


_SIZES = {
    _case("frf-points", "frf", "--example", "car", "--speed", 20, "--points", 20_000_000,
          timeout=20): "--points",
    _case("simulate-duration", "simulate", "--example", "car", "--road",
          "bump:height=0.05,length=0.5", "--speed", 10, "--duration", 19999,
          timeout=20): "--duration",
    _case("iso8608-lines", "simulate", "--example", "car", "--road",
          "iso8608:class=C,lines=100000000", "--speed", 10, "--duration", 1,
          timeout=20): "lines",
    _case("rk45-samples", "simulate", "--example", "car", "--road",
          "bump:height=0.05,length=0.5", "--speed", 10, "--duration", 1, "--method", "rk45",
          "--dt", "1e-7", timeout=20): "--dt",
}


@pytest.mark.parametrize("case", list(_SIZES))
def test_d2_d3_d4_d8_sizes_are_refused_up_front(pool, case):
    assert_handled(pool.get(case), mentions=(_SIZES[case],))


def _mounts_toml(count: int) -> str:
    text = vehicle_toml("car").split("[[added_mass]]")[0]
    text += ('[[added_mass]]\nname = "engine"\nkind = "multi_point"\nmass = 200.0\n'
             "roll_inertia = 10.0\npitch_inertia = 20.0\nx = 1.0\ny = 0.0\n")
    for i in range(count):
        text += (f"\n[[added_mass.mount]]\ndx = {0.001 * (i % 100)}\ndy = {0.001 * (i // 100)}"
                 "\nspring = 1000.0\ndamper = 10.0\n")
    return text


def test_d5_many_mounts_in_bounded_time(ride, tmp_path):
    f = write(tmp_path, "mounts.toml", _mounts_toml(8000))
    o = ride("matrices", f, "--format", "json", timeout=2.0)
    if o.status == 2:
        assert_handled(o)
    else:
        assert_ok(o, json_output=True)


def test_d6_huge_vehicle_file_is_refused(ride, tmp_path):
    f = tmp_path / "big.toml"
    with f.open("w", encoding="utf-8") as fh:
        fh.write(vehicle_toml("car"))
        line = "#" + "x" * 999 + "\n"
        for _ in range(64_000):
            fh.write(line)
    o = ride("matrices", f)
    assert_handled(o)
    assert re.search(r"byte|MB", o.err), str(o)


def test_d7_wrong_size_matrix_is_refused_quickly(ride, tmp_path):
    n = 700
    f = write(tmp_path, "big.json", json.dumps({"C": [[0] * n for _ in range(n)]},
                                                separators=(",", ":")))
    o = ride("check", "--example", "car", "--against", f, timeout=2.0)
    assert_handled(o, mentions=("700",))


_READY = ("import sys\nfrom ridecomfort.cli import main\nprint('ready', flush=True)\n"
          "sys.exit(main(sys.argv[1:]))\n")


@pytest.mark.slow
def test_d8_long_run_shows_progress_on_a_terminal():
    import pty

    master, slave = pty.openpty()
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", MPLBACKEND="Agg")
    p = subprocess.Popen([sys.executable, "-c", _READY, "comfort", "--example", "car",
                          "--road", "iso8608:class=C", "--speed", "20", "--method", "time",
                          "--duration", "4000"], stdout=subprocess.PIPE, stderr=slave,
                         env=env)
    os.close(slave)
    p.stdout.readline()
    time.sleep(3.0)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=30)
    chunks = []
    with contextlib.suppress(OSError):
        while chunk := os.read(master, 65536):
            chunks.append(chunk)
    os.close(master)
    shown = b"".join(chunks).decode(errors="replace")
    assert p.returncode == 130
    assert "Traceback" not in shown
    before = shown.split("ridecomfort: interrupted")[0]
    assert before.strip(), "nothing shown on the terminal before the interrupt"


def _interrupted() -> Outcome:
    """A long time-domain comfort run, interrupted by SIGINT (Ctrl-C) 1 s after main() starts."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", MPLBACKEND="Agg")
    p = subprocess.Popen([sys.executable, "-c", _READY, "comfort", "--example", "car",
                          "--road", "iso8608:class=C", "--speed", "20", "--method", "time",
                          "--duration", "4000"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         env=env)
    ready = p.stdout.readline()
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    return Outcome(p.returncode, (ready + out).decode(errors="replace"),
                   err.decode(errors="replace"))


@pytest.mark.parametrize("case", [_case("ctrl-c", run=_interrupted)])
def test_d8_ctrl_c_stops_cleanly(pool, case):
    o = pool.get(case)
    assert o.status == 130, str(o)
    assert o.err.splitlines() == ["ridecomfort: interrupted"], str(o)


# ======================================================================================
# E. Valid input refused
# ======================================================================================


def _sweep_a_w(data: dict) -> list[float]:
    return data["points"][0]["axes"][0]["a_w"]


@pytest.mark.parametrize(("example_name", "speed"), [("car", 1.75), ("paper-4-wheel", 1.75),
                                                     ("half-car", 98.0)])
def test_e1_comfort_converges_at_every_speed(ride, example_name, speed):
    near = speed * (1 + 1e-7)
    o = ride("comfort", "--example", example_name, "--road", "iso8608:class=C", "--speed",
             f"{speed!r},{near!r}", "--format", "json", timeout=20)
    a_w = _sweep_a_w(assert_ok(o, json_output=True))
    assert a_w[0] > 0
    assert a_w[1] == pytest.approx(a_w[0], rel=1e-5)


@pytest.mark.slow
@pytest.mark.parametrize("example_name", ["car", "bus", "truck-8-wheel", "half-car",
                                          "paper-4-wheel"])
@pytest.mark.parametrize("road_class", ["A", "C", "H"])
def test_e1_comfort_sweep_from_walking_pace_to_100(ride, example_name, road_class):
    o = ride("comfort", "--example", example_name, "--road", f"iso8608:class={road_class}",
             "--speed", "1:100:0.5", "--format", "json", timeout=600)
    a_w = _sweep_a_w(assert_ok(o, json_output=True))
    assert len(a_w) == 199 and min(a_w) > 0


def test_e2_numpy_integers_are_numbers():
    d = rc.load_example("car").to_dict()
    d["body"]["mass"] = np.int64(1250)
    assert rc.Vehicle.from_dict(d).body.mass == 1250.0


# ======================================================================================
# F. Exit 0 with NaN, inf or nonsense
# ======================================================================================


@pytest.mark.parametrize(("road", "channel", "named"), [
    ("bump:height=1e300,length=0.5", None, "height"),
    ("sine:amplitude=0.01,wavelength=1e-300", None, "wavelength"),
    ("ramp:height=1e308,length=1", None, "height"),
    ("bump:height=0.05,length=0.5", "body@x=1e308,y=1e308:acc", "x"),
], ids=["bump-height", "sine-wavelength", "ramp-height", "body-point"])
def test_f2_road_and_point_extremes(ride, road, channel, named):
    extra = ("--channel", channel) if channel else ()
    o = ride("simulate", "--example", "car", "--road", road, "--speed", 10, "--duration", 1,
             *extra)
    assert_handled(o, mentions=(named,))


def test_f2_csv_profile_extremes(ride, tmp_path):
    f = write(tmp_path, "p.csv", "0,0\n1e-300,1\n2e-300,0\n")
    o = ride("simulate", "--example", "car", "--road", f"csv:file={f}", "--speed", 10,
             "--duration", 1)
    assert_handled(o)


@pytest.mark.parametrize(("road", "speed", "dt", "option"), [
    ("bump:height=0.05,length=0.5,start=1", "10", "0.5", "--dt"),
    ("bump:height=0.05,length=1e-300", "10", "0.001", "length"),
    ("bump:height=0.05,length=0.5", "1e300", "0.001", "--speed"),
    ("iso8608:class=C,n_max=1e300", "10", "0.001", "n_max"),
], ids=["dt-0.5", "length-1e-300", "speed-1e300", "n_max-1e300"])
def test_f3_sampling_must_resolve_the_road(ride, road, speed, dt, option):
    o = ride("simulate", "--example", "car", "--road", road, "--speed", speed, "--duration", 4,
             "--dt", dt)
    assert_handled(o, mentions=(option,))


@pytest.mark.parametrize("dt", ["1", "0.02"])
def test_f4_sampling_must_resolve_the_weighting_band(ride, dt):
    o = ride("comfort", "--example", "car", "--road", "iso8608:class=C", "--speed", 20,
             "--method", "time", "--dt", dt, "--duration", 10)
    assert_handled(o, mentions=("--dt",))


@pytest.mark.parametrize("speed", ["1e300", "1e-300"])
def test_f5_absurd_speed(ride, speed):
    o = ride("comfort", "--example", "car", "--road", "iso8608:class=C", "--speed", speed)
    assert_handled(o, mentions=("--speed",))


@pytest.mark.parametrize("fmt", ["text", "json"])
@pytest.mark.parametrize(("extra", "option"), [
    (("--fmin", "1e-300", "--fmax", "1e300", "--points", "10"), "--fmax"),
    (("--output-channel", "body@x=1e308:acc"), "x"),
], ids=["fmax", "body-point"])
def test_f6_frf_extremes(ride, fmt, extra, option):
    o = ride("frf", "--example", "car", "--speed", 20, *extra, "--format", fmt)
    assert_handled(o, mentions=(option,))


def test_f7_frf_rms_is_converged(ride):
    o = ride("frf", "--example", "car", "--speed", 20, "--road-class", "C", "--fmin", 0.001,
             "--fmax", 50, "--format", "json", timeout=20)
    data = assert_ok(o, json_output=True)
    system = rc.assemble(rc.load_example("car"))

    def reference(points):
        f = np.geomspace(0.001, 50.0, points)
        return rc.iso8608_response(system, f, speed=20.0, road_class="C",
                                   outputs=["body.z"]).rms[0]

    coarse, fine = reference(10_001), reference(20_001)
    assert fine == pytest.approx(coarse, rel=1e-6)      # the reference has converged
    assert data["channels"][0]["rms"] == pytest.approx(fine, rel=1e-3)


_x, _xd = sympy.symbols("x xd")
_NONFINITE_ENERGIES = {
    "nan-in-Pi": (_xd**2 / 2, sympy.nan * _x**2, "nan"),
    "float-nan-in-Pi": (_xd**2 / 2, float("nan") * _x**2, "nan"),
    "nan-in-T": (sympy.nan * _xd**2, _x**2, "nan"),
    "oo-in-Pi": (_xd**2 / 2, sympy.oo * _x**2, "oo"),
    "oo-in-T": (sympy.oo * _xd**2, _x**2, "oo"),
    "zoo-in-Pi": (_xd**2 / 2, sympy.zoo * _x**2, "zoo"),
    "complex-in-Pi": (_xd**2 / 2, (1 + 2 * sympy.I) * _x**2, "I"),
    "python-complex": (_xd**2 / 2, complex(1, 1) * _x**2, "I"),
    "huge-float": (_xd**2 / 2, sympy.Float(1e308) * 4 * _x**2, "x"),
}


@pytest.mark.parametrize("case", list(_NONFINITE_ENERGIES))
def test_f8_lagrange_refuses_non_finite_or_complex_energies(case):
    T, Pi, shown = _NONFINITE_ENERGIES[case]
    with pytest.raises(lagrange.LagrangeError) as err:
        lagrange.derive(T, Pi, 0, [_x], [_xd])
    assert shown in str(err.value)


def test_f9_implausible_duration(ride):
    o = ride("comfort", "--example", "car", "--road", "iso8608:class=C", "--speed", 20,
             "--duration", "1e300")
    assert_handled(o, mentions=("--duration",))


# ======================================================================================
# G. Misleading output
# ======================================================================================


def test_g1_no_numpy_warnings_before_an_error(ride):
    o = ride("frf", "--example", "car", "--speed", 20, "--fmin", "1e-300", "--fmax", "1e300",
             "--points", 10, "--road-class", "C")
    assert_handled(o, mentions=("--fmax",))


def test_g2_error_has_a_reason(ride, tmp_path):
    f = write(tmp_path, "null.json", "null")
    line = assert_handled(ride("check", "--example", "paper-4-wheel", "--against", f))
    assert not line.rstrip().endswith(":") and "null" in line.split("null.json", 1)[1]


@pytest.mark.parametrize("where", failing(
    ["vehicle", "against"], set(),
    "every problem is joined into one line: megabytes for many problems"))
def test_g3_error_line_is_bounded(ride, tmp_path, where):
    if where == "vehicle":
        text = vehicle_toml("car") + "".join(f"k{i} = 1\n" for i in range(20_000))
        o = ride("matrices", write(tmp_path, "v.toml", text))
    else:
        f = write(tmp_path, "m.json", json.dumps({"C": [[True] * 200] * 200}))
        o = ride("check", "--example", "paper-4-wheel", "--against", f)
    line = assert_handled(o)
    assert re.search(r"\d{3,}", line), "the count of the problems not listed is not given"


@pytest.mark.parametrize("argv", failing([
    ("matrices", ""),
    ("check", "--example", "car", "--against", ""),
    ("matrices", "--example", ""),
    ("example", ""),
    ("simulate", "--example", "car", "--road", "flat", "--speed", "10", "--duration", "1",
     "--plot", ""),
    ("simulate", "--example", "car", "--road", "flat", "--speed", "10", "--duration", "1",
     "--output", ""),
], set(),
    "an empty path or name is taken as 'not given': the default vehicle, no --plot/--output",
    names=["file", "against", "example", "example-name", "plot", "output"]))
def test_g4_empty_path_is_refused(ride, argv):
    assert_handled(ride(*argv))


@pytest.mark.parametrize("target", ["noext", "adir"])
def test_g5_plot_writes_the_named_file_or_refuses(ride, tmp_path, target):
    path = tmp_path / target
    if target == "adir":
        path.mkdir()
    o = ride("simulate", "--example", "car", "--road", "flat", "--speed", 10, "--duration", 1,
             "--plot", path)
    if o.status == 2:
        assert_handled(o, mentions=("--plot",))
    else:
        assert_ok(o)
        assert path.is_file()
    assert not Path(f"{path}.png").exists()


@pytest.mark.parametrize(("argv", "option"), [
    (("comfort", "--example", "car", "--road", "bump:height=0.05,length=0.5,start=2",
      "--speed", "8", "--duration", "5", "--dt", "2"), "--dt"),
    (("comfort", "--example", "car", "--road", "bump:height=1e300,length=0.5", "--speed", "8",
      "--duration", "2"), "height"),
], ids=["dt", "height"])
def test_g6_errors_name_the_option(ride, argv, option):
    line = assert_handled(ride(*argv), mentions=(option,))
    assert not re.search(r"running_rms|vibration_total_value|tau\*fs", line)


@pytest.mark.parametrize("argv", [
    ("simulate", "--example", "car", "--road", "flat", "--speed", "10", "--duration", "1",
     "--dt", "1e-300"),
    ("comfort", "--example", "car", "--road", "iso8608:class=C", "--speed", "20", "--method",
     "time", "--settle", "1e300"),
], ids=["dt", "settle"])
def test_g7_no_endless_numbers_in_messages(ride, argv):
    line = assert_handled(ride(*argv))
    assert not re.search(r"\d{30,}", line), line


def test_g7_formula_exponent_message(ride, tmp_path):
    f = against_file(tmp_path, "2**100**100")
    line = assert_handled(ride("check", "--example", "paper-4-wheel", "--against", f))
    assert not re.search(r"\d{30,}", line), line


def test_guards_that_hold_today(ride, tmp_path):
    """Hostile values the program already refuses as promised (kept refused)."""
    for key, value in [("body.mass", "nan"), ("axle[1].tire", "inf"), ("body.mass", "-0.0")]:
        f = write(tmp_path, "v.toml", vehicle_toml(**{key: value}))
        assert_handled(ride("matrices", f, timeout=30), mentions=(key,))
    for argv in [("simulate", "--example", "car", "--road", "bump:height=0.05,length=0.5",
                  "--speed", "nan", "--duration", "1"),
                 ("comfort", "--example", "car", "--road", "iso8608:class=C", "--speed",
                  "1:1e9:1e-9"),
                 ("simulate", "--example", "car", "--road", "iso8608:class=C,seed=-1",
                  "--speed", "10", "--duration", "1"),
                 ("check", "--example", "car", "--against", tmp_path),
                 ("matrices", tmp_path / "missing.toml")]:
        assert_handled(ride(*argv, timeout=30))
    f = write(tmp_path, "nan.csv", "0,nan\n1,0\n")
    assert_handled(ride("simulate", "--example", "car", "--road", f"csv:file={f}", "--speed",
                        10, "--duration", 1, timeout=30))


# ======================================================================================
# Fuzz: the promise on drawn input (a handled error or a finite result)
# ======================================================================================

_EXTREME_NUMBERS = [0.0, -0.0, 5e-324, 1e-300, 1e-30, 1e-3, 1.0, 1e3, 1e30, 1e154, 1e200,
                    1e300, 1.7e308, -1.0, -1e300, math.inf, -math.inf, math.nan]
_EXTREME_VALUES = st.one_of(st.sampled_from(_EXTREME_NUMBERS),
                            st.floats(allow_nan=True, allow_infinity=True),
                            st.sampled_from([10**400, 10**5000, 0, 1, True, "1", None, [], {}]))


def _leaves(d: Any, path: tuple = ()) -> list[tuple]:
    if isinstance(d, dict):
        return [p for k, v in d.items() for p in _leaves(v, (*path, k))]
    if isinstance(d, list):
        return [p for i, v in enumerate(d) for p in _leaves(v, (*path, i))]
    return [path] if isinstance(d, float) else []


_CAR = rc.load_example("car").to_dict()
_CAR_LEAVES = _leaves(_CAR)


def _with(base: dict, edits: list[tuple[tuple, Any]]) -> dict:
    d = json.loads(json.dumps(base))
    for path, value in edits:
        obj = d
        for k in path[:-1]:
            obj = obj[k]
        obj[path[-1]] = value
    return d


def _all_finite(system) -> bool:
    return all(np.isfinite(np.asarray(system.matrix(k), dtype=float)).all()
               for k in ("M", "B", "C", "Kh", "Bh"))


@settings(max_examples=30, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from(_CAR_LEAVES), _EXTREME_VALUES), min_size=1,
                max_size=3))
@example([(("axle", 0, "lever_ratio"), 1e200)])
@example([(("body", "mass"), 10**5000)])
def test_fuzz_vehicle_mappings(edits):
    d = _with(_CAR, edits)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            vehicle = rc.Vehicle.from_dict(d)
            system = rc.assemble(vehicle)
            result = rc.modes(system)
        except rc.RideComfortError:
            return
    assert not caught, [str(w.message) for w in caught]
    assert _all_finite(system)
    assert np.isfinite(np.asarray(result.undamped_hz, dtype=float)).all()


_SHAPES = {"bump": ["height", "length", "start", "track"],
           "pothole": ["depth", "length", "start", "track"],
           "sine": ["amplitude", "wavelength", "start", "track"],
           "ramp": ["height", "length", "start", "track"],
           "iso8608": ["class", "seed", "tracks", "track_width", "n_min", "n_max", "track"],
           "flat": []}
_ROAD_VALUES = st.one_of(st.sampled_from([repr(x) for x in _EXTREME_NUMBERS]),
                         st.sampled_from(["C", "h", "left", "both", "identical", "1_0", "0x1",
                                          "", "=", "1e999", "-5"]),
                         st.text(max_size=6))


@st.composite
def road_specs(draw) -> str:
    shape = draw(st.sampled_from(sorted(_SHAPES)))
    names = draw(st.lists(st.sampled_from(_SHAPES[shape] + ["bogus"]), max_size=5)) \
        if _SHAPES[shape] else []
    parts = [f"{n}={draw(_ROAD_VALUES)}" for n in names]
    return f"{shape}:{','.join(parts)}" if parts else shape


_CAR_SYSTEM = rc.assemble(rc.load_example("car"))


@settings(max_examples=40, suppress_health_check=[HealthCheck.too_slow])
@given(road_specs())
@example("bump:height=0.05,length=0.5,start=1e308")
@example("bump:height=1e300,length=0.5")
def test_fuzz_road_specs(spec):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            road = parse_road(spec)
            response = rc.simulate(_CAR_SYSTEM, road, speed=10.0, duration=0.3, dt=0.005)
        except rc.RideComfortError:
            return
    assert not caught, [str(w.message) for w in caught]
    assert np.isfinite(response.q).all() and np.isfinite(response.qdd).all()
    assert np.isfinite(response.values).all()


_KNOWN = ["cc1", "cc2", "c1", "c2", "a1", "a2", "eX1", "eY1", "M", "Ix", "k1"]
_UNKNOWN = ["ccl", "foo", "nan", "inf", "oo", "E", "I"]


@st.composite
def formulas(draw, depth: int = 0) -> str:
    if depth > 3 or draw(st.integers(0, 3)) == 0:
        return draw(st.one_of(st.sampled_from(_KNOWN + _UNKNOWN),
                              st.sampled_from(["0", "1", "2", "0.5", "1e-400", "1e400",
                                               "9" * 390, ".5", "3."])))
    op = draw(st.sampled_from(["+", "-", "*", "/", "**", "()", "u-"]))
    a = draw(formulas(depth + 1))
    if op == "()":
        return f"({a})"
    if op == "u-":
        return f"-{a}"
    if op == "**":
        return f"({a})**{draw(st.sampled_from(['2', '3', '50', '100', '-1', 'a1']))}"
    return f"{a}{op}{draw(formulas(depth + 1))}"


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@settings(max_examples=25, suppress_health_check=[HealthCheck.too_slow,
                                                  HealthCheck.function_scoped_fixture])
@given(formulas())
@example("(((2*a1)**100)**100)**100")
@example("ccl")
def test_fuzz_against_formulas(ride, fuzz_dir, formula):
    f = against_file(fuzz_dir, formula)
    o = ride("check", "--example", "paper-4-wheel", "--against", f, timeout=2.0)
    _clean(o)
    assert o.status in (0, 1, 2), str(o)
    if o.status == 2:
        assert_handled(o)
    names = set(re.findall(r"[A-Za-z_]\w*", formula))
    if names & set(_UNKNOWN):
        assert o.status == 2, f"unknown name in {formula!r} not refused: {o}"
