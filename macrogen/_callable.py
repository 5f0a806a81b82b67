"""A module of the package that is also the facade's function of its name.

``macrogen.plan`` is the package ``macrogen/plan/`` and, called, its function ``plan``: the
facade's name does not shadow the module (``import macrogen.plan.search`` and
``macrogen.plan.load_program`` work whatever was imported first), and ``macrogen.plan(...)``
still plans. The compose package does the same with a signature of its own.
"""

from __future__ import annotations

import sys
import types
from collections.abc import Callable
from typing import Any

__all__ = ["make_callable"]


def make_callable(module: str, function: Callable[..., Any]) -> None:
    """Let the module ``module`` be called as ``function``."""

    class _Callable(types.ModuleType):
        def __call__(self, *args: Any, **kwargs: Any) -> Any:
            return function(*args, **kwargs)

    _Callable.__doc__ = f"The module {module}, callable as {function.__qualname__}."
    sys.modules[module].__class__ = _Callable
