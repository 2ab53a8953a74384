"""The public API is typed (py.typed): every public function, and every public method of a
public class, annotates each parameter and its return value."""

import importlib
import inspect

import pytest

PUBLIC = ("ridecomfort", "ridecomfort.comfort", "ridecomfort.road", "ridecomfort.design",
          "ridecomfort.testing", "lagrange")


def _callables():
    seen = set()
    for name in PUBLIC:
        module = importlib.import_module(name)
        for attr in module.__all__:
            value = getattr(module, attr)
            if inspect.isclass(value):
                members = [(f"{name}.{attr}.{m}", f) for m, f in vars(value).items()
                           if not m.startswith("_") and inspect.isfunction(f)]
            elif inspect.isfunction(value):
                members = [(f"{name}.{attr}", value)]
            else:
                continue
            for where, f in members:
                if id(f) not in seen:
                    seen.add(id(f))
                    yield where, f


def _unannotated(f) -> list[str]:
    try:
        sig = inspect.signature(f)
    except (TypeError, ValueError):  # pragma: no cover - a builtin
        return []
    missing = [p.name for i, p in enumerate(sig.parameters.values())
               if p.annotation is inspect.Parameter.empty
               and not (i == 0 and p.name in ("self", "cls"))]
    if sig.return_annotation is inspect.Signature.empty:
        missing.append("return")
    return missing


#: Public callables not yet annotated when the check came in (issue 18): strict xfails, so
#: annotating one fails the suite until its name leaves this list, and no new one may join.
NOT_YET_ANNOTATED = frozenset({
    "ridecomfort.LinearSystem.matrix",
    "ridecomfort.LinearSystem.block",
    "ridecomfort.MatrixFile.matrix",
    "ridecomfort.MatrixFile.known",
    "ridecomfort.MatrixFile.as_array",
    "ridecomfort.channel_matrices",
    "ridecomfort.check_against",
    "ridecomfort.frequency_response",
    "ridecomfort.simulate",
    "ridecomfort.to_control",
    "ridecomfort.to_statespace",
    "ridecomfort.wheel_inputs",
    "ridecomfort.comfort.comfort_point",
    "ridecomfort.comfort.comfort_points",
    "ridecomfort.comfort.comfort_report",
    "ridecomfort.comfort.effective_bandwidth",
    "ridecomfort.comfort.frequency_comfort",
    "ridecomfort.comfort.settling_time",
    "ridecomfort.comfort.speed_sweep",
    "ridecomfort.comfort.time_comfort",
    "ridecomfort.road.Iso8608Spectrum.psd",
    "ridecomfort.road.Iso8608Spectrum.coherence",
    "ridecomfort.road.Iso8608Spectrum.cross_psd",
    "ridecomfort.road.iso8608_psd",
    "ridecomfort.road.isotropic_coherence",
    "ridecomfort.road.track_width",
    "ridecomfort.road.wheel_offsets",
    "ridecomfort.road.wheel_tracks",
})

CALLABLES = [pytest.param(where, f, id=where, marks=pytest.mark.xfail(
                 strict=True, reason="issue 18: not yet annotated"))
             if where in NOT_YET_ANNOTATED else pytest.param(where, f, id=where)
             for where, f in _callables()]


@pytest.mark.parametrize("where, f", CALLABLES)
def test_public_callables_are_annotated(where, f):
    assert _unannotated(f) == [], f"{where}: no annotation for {_unannotated(f)}"


def test_a_missing_annotation_is_found():
    def half(x, y: int):
        return x

    assert _unannotated(half) == ["x", "return"]
