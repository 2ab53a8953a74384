"""Where the repository is: the tests that read its files (README.md, docs/, pyproject.toml,
the source tree, benchmarks/) find them under :data:`ROOT`.

By default the checkout these tests sit in.  CI also runs a copy of the tests against the
installed wheel, from a directory where the source tree is not importable; it then names
the repository (the unpacked sdist) in ``RIDECOMFORT_REPO``.
"""

import os
from pathlib import Path

ROOT = Path(os.environ.get("RIDECOMFORT_REPO") or Path(__file__).resolve().parent.parent)
