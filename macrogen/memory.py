"""Peak memory of a process, as the kernel keeps it for its current program.

``ru_maxrss`` from ``wait4`` or ``getrusage`` carries over the high-water mark of the memory a
child had before it exec'd, which for a child of a big parent is the parent's size (a child
``python -c pass`` of a 400 MB process reports 400 MB). ``VmHWM`` in ``/proc/PID/status``
starts afresh at exec, so it is the planner's own peak.
"""

from __future__ import annotations

import resource

__all__ = ["peak_rss_kib"]


def peak_rss_kib(pid: int | str = "self") -> int | None:
    """The peak resident size of ``pid`` in KiB since its program started, or None when the
    system has no ``/proc`` (or the process is gone)."""
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    if pid == "self":
        return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    return None
