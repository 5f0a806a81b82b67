"""Fast Downward as a planner beside clingo: export, run, map the plan back, replay it.

Fast Downward comes with the optional extra ``fd`` (``pip install 'macrogen[fd]'``: the
``up-fast-downward`` package, which ships its binaries). Its driver is the package's
``downward/fast-downward.py``, found without importing the package (whose ``__init__`` needs
the Unified Planning framework) and run with this Python in a session of its own, so that a
time limit stops the translator and the search it starts too.

Configurations (:data:`CONFIGS`): ``hmax`` (A* with h^max: optimal, and it accepts the
conditional effects that the articulated models' rotations need; the default), ``blind``
(A* blind, optimal), ``lmcut`` (A* with LM-cut, optimal, which Fast Downward refuses for
conditional effects) and ``lama-first`` (satisficing: the first plan of LAMA).
"""

from __future__ import annotations

import importlib.util
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from macrogen.errors import InputError

__all__ = ["CONFIGS", "FdConfig", "FdRun", "fd_driver", "run_fd"]


@dataclass(frozen=True)
class FdConfig:
    """A configuration: the driver's options (an ``--alias``, before the files) or the
    search's (after them), and whether its plans are optimal."""

    name: str
    options: tuple[str, ...]
    optimal: bool

    @property
    def driver_options(self) -> list[str]:
        return list(self.options) if self.options[0] == "--alias" else []

    @property
    def search_options(self) -> list[str]:
        return [] if self.options[0] == "--alias" else list(self.options)


CONFIGS = {
    c.name: c
    for c in (
        FdConfig("hmax", ("--search", "astar(hmax())"), True),
        FdConfig("blind", ("--search", "astar(blind())"), True),
        FdConfig("lmcut", ("--search", "astar(lmcut())"), True),
        FdConfig("lama-first", ("--alias", "lama-first"), False),
    )
}
DEFAULT_OPTIMAL = "hmax"
DEFAULT_SATISFICING = "lama-first"
_GRACE_S = 0.5  # past the time limit, the driver's session is killed after this long (as plan's)


@dataclass(frozen=True)
class FdRun:
    """How a run ended: ``solved`` (with the plan file's text), ``no_plan``, ``timeout``,
    ``memout``; the driver's exit code and seconds."""

    status: str
    plan: str | None
    exit_code: int | None
    seconds: float
    message: str = ""


# Fast Downward's exit codes (https://www.fast-downward.org/ExitCodes)
_STATUS = {0: "solved", 10: "no_plan", 11: "no_plan", 12: "no_plan"}
_STATUS |= {20: "memout", 22: "memout", 21: "timeout", 23: "timeout", 24: "timeout"}


def fd_driver() -> Path:
    """The path of Fast Downward's driver script, or :class:`InputError` saying how to get it."""
    spec = importlib.util.find_spec("up_fast_downward")
    places = list(spec.submodule_search_locations or []) if spec is not None else []
    for place in places:
        driver = Path(place) / "downward" / "fast-downward.py"
        if driver.is_file():
            return driver
    raise InputError(
        "Fast Downward is not installed: install the optional extra, pip install "
        "'macrogen[fd]' (the up-fast-downward package)"
    )


def config(name: str) -> FdConfig:
    if name not in CONFIGS:
        raise InputError(
            f"unknown Fast Downward configuration '{name}' (expected one of {', '.join(CONFIGS)})"
        )
    return CONFIGS[name]


def run_fd(
    domain: str,
    problem: str,
    conf: FdConfig,
    *,
    timeout: float | None = None,
    memory_mb: int | None = None,
) -> FdRun:
    """Run Fast Downward on the PDDL texts ``domain`` and ``problem``."""
    driver = fd_driver()
    with tempfile.TemporaryDirectory(prefix="macrogen-fd-") as tmp:
        d = Path(tmp)
        (d / "domain.pddl").write_text(domain, encoding="utf-8")
        (d / "problem.pddl").write_text(problem, encoding="utf-8")
        cmd = [sys.executable, str(driver), "--plan-file", "plan"]
        if timeout is not None:
            cmd += ["--overall-time-limit", f"{max(1, int(timeout))}s"]
        if memory_mb is not None:
            cmd += ["--overall-memory-limit", f"{memory_mb}M"]
        cmd += [*conf.driver_options, "domain.pddl", "problem.pddl", *conf.search_options]
        start = time.monotonic()
        code, out = _run(cmd, d, None if timeout is None else timeout + _GRACE_S)
        seconds = time.monotonic() - start
        plan = d / "plan"
        text = plan.read_text(encoding="utf-8") if plan.is_file() else None
    if code is None:
        return FdRun("timeout", None, None, seconds, "killed at the time limit")
    status = _STATUS.get(code)
    if status is None:
        raise InputError(f"Fast Downward failed (exit code {code}): {_why(out)}")
    if status == "solved" and text is None:
        raise InputError("Fast Downward reported a plan but wrote no plan file")
    return FdRun(status, text if status == "solved" else None, code, seconds, _why(out))


def _run(cmd: list[str], cwd: Path, deadline: float | None) -> tuple[int | None, str]:
    proc = subprocess.Popen(
        cmd,
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    try:
        out, _ = proc.communicate(timeout=deadline)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # the session this call started, nothing else
        proc.communicate()
        return None, ""
    except BaseException:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    return proc.returncode, out


def _why(output: str) -> str:
    """The line of Fast Downward's output that says what went wrong, or its last line."""
    lines = [x.strip() for x in output.splitlines() if x.strip()]
    for x in lines:
        low = x.lower()
        if "does not support" in low or ("error" in low and "exit code" not in low):
            return x
    return lines[-1] if lines else "no output"
