"""Roads: profiles of each wheel track, ISO 8608 random roads, measured profiles.

A :class:`Road` holds one :class:`Profile` per track (``left``, ``right``);
:func:`wheel_inputs` gives the height and its rate under every wheel of a
vehicle at a speed (CONTRACT.md section 8: the wheelbase delay).

==========================  ===============================================
:mod:`.profiles`            one track's shapes: flat, bump, pothole, sine, ramp, sums
:mod:`.iso8608`             ISO 8608:2016 spectra and random roads (harmonic lines, or by FFT)
:mod:`.measured`            a measured profile from a CSV file
:mod:`.tracks`              the road, and the input under each wheel
==========================  ===============================================
"""

from .iso8608 import (
    ISO8608_BAND,
    ISO8608_CLASSES,
    ISO8608_LINES,
    ISO8608_N0,
    TRACK_MODES,
    GriddedHarmonic,
    Harmonic,
    Iso8608Spectrum,
    gridded,
    iso8608,
    iso8608_fft,
    iso8608_psd,
    isotropic_coherence,
)
from .measured import Measured, read_profile_csv
from .profiles import Bump, Flat, Pothole, Profile, Ramp, Sine, SumProfile
from .tracks import (
    DEFAULT_TRACK_WIDTH,
    TRACKS,
    Road,
    track_width,
    wheel_inputs,
    wheel_offsets,
    wheel_tracks,
)

__all__ = [
    "DEFAULT_TRACK_WIDTH",
    "Bump",
    "Flat",
    "GriddedHarmonic",
    "Harmonic",
    "ISO8608_BAND",
    "ISO8608_CLASSES",
    "ISO8608_LINES",
    "ISO8608_N0",
    "Iso8608Spectrum",
    "Measured",
    "Pothole",
    "Profile",
    "Ramp",
    "Road",
    "Sine",
    "SumProfile",
    "TRACKS",
    "TRACK_MODES",
    "gridded",
    "iso8608",
    "iso8608_fft",
    "iso8608_psd",
    "isotropic_coherence",
    "read_profile_csv",
    "track_width",
    "wheel_inputs",
    "wheel_offsets",
    "wheel_tracks",
]
