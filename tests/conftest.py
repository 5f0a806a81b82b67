"""Shared test set-up: hypothesis profiles (``HYPOTHESIS_PROFILE=thorough`` for long runs)."""

import os
import sys
from pathlib import Path

from hypothesis import settings

# the tests' own helpers (tests/strips.py) import as top-level modules
sys.path.insert(0, str(Path(__file__).resolve().parent))

settings.register_profile("ci", max_examples=50, print_blob=True)
settings.register_profile("thorough", max_examples=1000, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
