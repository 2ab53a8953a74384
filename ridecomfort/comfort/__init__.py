"""ISO 2631-1 ride comfort: frequency weightings, evaluation figures, comfort reports.

========================  ===============================================================
:mod:`.weighting`         the weightings Wk, Wd, Wf, Wc, We, Wj of ISO 2631-1:1997 Annex A
                          (ISO 8041-1:2017 Table 3) and their application to signals
:mod:`.metrics`           weighted r.m.s., running r.m.s. and MTVV, VDV, crest factor, the
                          vibration total value, the comfort reactions of Annex C
:mod:`.points`            where comfort is evaluated: seats and body points, their channels
:mod:`.results`           what a report holds; the statistics both methods share
:mod:`.frequency_domain`  comfort on a random road, exactly, from the response PSD
:mod:`.time_domain`       comfort from a simulated, weighted record
:mod:`.report`            ``comfort_report`` (either method) and ``speed_sweep``
========================  ===============================================================
"""

from .frequency_domain import ISO2631_BAND_HZ, frequency_comfort
from .metrics import (
    COMFORT_BANDS,
    COMFORT_FACTORS,
    CREST_FACTOR_LIMIT,
    HEALTH_FACTORS,
    MTVV_RATIO_LIMIT,
    MTVV_TAU,
    VDV_RATIO_LIMIT,
    AxisFactor,
    ComfortBand,
    VibrationEvaluation,
    VibrationTotalValue,
    comfort_reactions,
    crest_factor,
    evaluate,
    mtvv,
    running_rms,
    vdv,
    vibration_total_value,
    weighted_rms,
)
from .points import AXIS_WEIGHTINGS, ComfortPoint, MassPoint, comfort_point, comfort_points
from .report import comfort_report, speed_sweep
from .results import (
    DURATION,
    AxisComfort,
    ComfortReport,
    FrequencyGrid,
    PointComfort,
    SpeedSweep,
    TimeRecord,
    effective_bandwidth,
    gaussian_vdv,
)
from .time_domain import SETTLE_DECAY, TIME_STEP, settling_time, time_comfort
from .weighting import (
    WEIGHTINGS,
    WeightingParameters,
    apply_weighting,
    bilinear_error,
    weighting,
    weighting_sos,
)

__all__ = [
    "COMFORT_BANDS",
    "COMFORT_FACTORS",
    "CREST_FACTOR_LIMIT",
    "HEALTH_FACTORS",
    "MTVV_RATIO_LIMIT",
    "VDV_RATIO_LIMIT",
    "WEIGHTINGS",
    "AxisFactor",
    "ComfortBand",
    "VibrationEvaluation",
    "VibrationTotalValue",
    "WeightingParameters",
    "apply_weighting",
    "bilinear_error",
    "comfort_reactions",
    "crest_factor",
    "evaluate",
    "mtvv",
    "running_rms",
    "vdv",
    "vibration_total_value",
    "weighted_rms",
    "weighting",
    "weighting_sos",
]
__all__ += [
    "AXIS_WEIGHTINGS",
    "DURATION",
    "ISO2631_BAND_HZ",
    "MTVV_TAU",
    "SETTLE_DECAY",
    "TIME_STEP",
    "AxisComfort",
    "ComfortPoint",
    "ComfortReport",
    "FrequencyGrid",
    "MassPoint",
    "PointComfort",
    "SpeedSweep",
    "TimeRecord",
    "comfort_point",
    "comfort_points",
    "comfort_report",
    "effective_bandwidth",
    "frequency_comfort",
    "gaussian_vdv",
    "settling_time",
    "speed_sweep",
    "time_comfort",
]
