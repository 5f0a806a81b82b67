"""Shared test set-up: hypothesis profiles (``HYPOTHESIS_PROFILE=thorough`` for long runs)
and a ceiling on the test process's memory."""

import os
import resource
import sys
from pathlib import Path

from hypothesis import settings

# the tests' own helpers (tests/strips.py) import as top-level modules
sys.path.insert(0, str(Path(__file__).resolve().parent))

# 30 examples a property in CI (the suite's budget on 2 cores is 10 minutes; hypothesis'
# default is 100), 1000 when thorough
settings.register_profile("ci", max_examples=30, print_blob=True)
settings.register_profile("thorough", max_examples=1000, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

# A test that grounds something huge (a drawn command line, a random encoding) must fail as
# that test, not push the machine into swap until CI's time runs out: the address space of
# the test process (and the processes it starts, which may lower it further) is capped at
# MACROGEN_TEST_MEMORY_GB, 8 by default (the whole suite stays under 0.5 GB resident).
_CAP = int(float(os.environ.get("MACROGEN_TEST_MEMORY_GB", "8")) * 2**30)
_soft, _hard = resource.getrlimit(resource.RLIMIT_AS)
if _soft == resource.RLIM_INFINITY or _soft > _CAP:
    resource.setrlimit(
        resource.RLIMIT_AS, (_CAP if _hard == resource.RLIM_INFINITY else min(_CAP, _hard), _hard)
    )
