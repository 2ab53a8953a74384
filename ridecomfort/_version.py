"""The version in one place: ``ridecomfort.__version__``, ``--version``, the package metadata."""

__version__ = "0.2.0.dev0"
