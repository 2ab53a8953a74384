"""ridecomfort: verified ride-comfort models of road vehicles.

The linear equations ``M q'' + B q' + C q = Kh h + Bh h'`` of a vehicle
(main body, wheels on tires, added masses) are obtained two independent ways:
by the paper's block pattern (:func:`assemble`) and from the energies with
Lagrange's equation (:func:`derive_system`, built on :mod:`lagrange`), and
compared entry by entry (:func:`crosscheck`).  On top: natural frequencies
(:func:`modes`), the paper's state form, frequency responses, time responses
and ISO 2631-1 comfort figures (:mod:`ridecomfort.comfort`); campaigns of
random vehicles (:func:`check_family`) and design sweeps by the file's own
keys (:func:`sweep`, :mod:`ridecomfort.design`).
"""

from . import comfort, design
from ._version import __version__
from .derive.assembly import assemble
from .derive.batch import BatchSystem, Topology, batch_assemble, batch_frequencies, topology
from .derive.campaign import CampaignResult, check_family
from .derive.crosscheck import CrosscheckReport, Mismatch, check_against, compare, crosscheck
from .derive.energy import derive_system, energies, equations
from .derive.parameters import parameters
from .design import SweepResult, sweep
from .dynamics.channels import BodyPoint, Channel, ChannelMatrices, channel_matrices
from .dynamics.frequency import (
    FrequencyResponse,
    ResponsePSD,
    frequency_response,
    iso8608_response,
    road_frequency_response,
    road_psd_response,
)
from .dynamics.modes import ModalResult, modes
from .dynamics.simulate import Response, simulate
from .dynamics.statespace import StateForm, state_form, to_control, to_statespace
from .examples import example_names, load_example
from .exceptions import (
    ComputationError,
    FormulaError,
    InputError,
    LiftOffWarning,
    RideComfortError,
    VehicleSpecError,
)
from .io.formula import parse_formula
from .io.matrixfile import MatrixFile, read_matrices
from .model.system import LinearSystem
from .model.vehicle import AddedMass, Axle, Body, Mount, Vehicle, load, loads
from .road import Road, iso8608, wheel_inputs
from .teaching.explain import explain
from .teaching.induction import walk
from .teaching.paper import PaperReport, check_paper


def __getattr__(name: str):
    """Names that moved: still reachable for one minor version, with a DeprecationWarning."""
    if name == "parse_road":
        import warnings

        from .cli.roadspec import parse_road

        warnings.warn("ridecomfort.parse_road moved to the command line "
                      "(ridecomfort.cli.roadspec.parse_road); build a Road from "
                      "ridecomfort.road's profiles instead", DeprecationWarning, stacklevel=2)
        return parse_road
    raise AttributeError(f"module 'ridecomfort' has no attribute {name!r}")

__all__ = [
    "AddedMass",
    "Axle",
    "BatchSystem",
    "Body",
    "BodyPoint",
    "CampaignResult",
    "Channel",
    "ChannelMatrices",
    "ComputationError",
    "CrosscheckReport",
    "FormulaError",
    "FrequencyResponse",
    "InputError",
    "LiftOffWarning",
    "LinearSystem",
    "MatrixFile",
    "Mismatch",
    "ModalResult",
    "Mount",
    "PaperReport",
    "Response",
    "ResponsePSD",
    "RideComfortError",
    "Road",
    "StateForm",
    "SweepResult",
    "Topology",
    "Vehicle",
    "VehicleSpecError",
    "__version__",
    "assemble",
    "batch_assemble",
    "batch_frequencies",
    "channel_matrices",
    "check_against",
    "check_family",
    "check_paper",
    "comfort",
    "compare",
    "crosscheck",
    "derive_system",
    "design",
    "energies",
    "equations",
    "example_names",
    "explain",
    "frequency_response",
    "iso8608",
    "iso8608_response",
    "load",
    "load_example",
    "loads",
    "modes",
    "parameters",
    "parse_formula",
    "read_matrices",
    "road_frequency_response",
    "road_psd_response",
    "simulate",
    "state_form",
    "sweep",
    "to_control",
    "to_statespace",
    "topology",
    "walk",
    "wheel_inputs",
]
