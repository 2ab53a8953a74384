"""Design studies: parameter sweeps by the vehicle file's own keys.

=====================  ==========================================================
:mod:`.keys`           key paths (``axle[1].damper``) into a description, set and checked
:mod:`.space`          designs: grids and random samples, and the tree modes are tracked on
:mod:`.metrics`        what is computed per point: modes, damping, a_w, static, peak
:mod:`.sweep`          the sweep itself, here or on Dask; modes named and tracked by MAC
=====================  ==========================================================
"""

from .keys import KeyPath, description
from .metrics import Comfort, Damping, Metric, Modes, Peak, Static
from .space import Design, LogUniform, Normal, Uniform, grid, random_design
from .sweep import SweepResult, sweep

__all__ = ["Comfort", "Damping", "Design", "KeyPath", "LogUniform", "Metric", "Modes",
           "Normal", "Peak", "Static", "SweepResult", "Uniform", "description", "grid",
           "random_design", "sweep"]
