"""Writing pictures for the domain plugins: the formats, the refusals, atomic output.

In: an output path, then a matplotlib figure (svg, png) or a figure and a function that draws
frame ``i`` on it (gif). Out: the file, written whole or not at all. matplotlib is the optional
extra ``plot``; without it (or without Pillow, which a gif needs) the command is refused with
one line before anything is planned or drawn.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import atomic_output, writable

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["FORMATS", "check_output", "new_figure", "save_animation", "save_figure"]

FORMATS = ("svg", "png", "gif")


def check_output(path: str | os.PathLike[str]) -> str:
    """The format of ``path`` (its suffix), once matplotlib (and Pillow for a gif) are there."""
    p = Path(path)
    fmt = p.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        given = p.suffix or "a file without suffix"
        raise InputError(
            f"a picture is written as .svg, .png or .gif, not {given}", SourceLocation(str(p))
        )
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError("pictures need matplotlib: pip install 'macrogen[plot]'") from None
    if fmt == "gif":
        try:
            import PIL  # noqa: F401
            from matplotlib.animation import PillowWriter  # noqa: F401
        except ImportError:
            raise InputError(
                "a .gif needs Pillow (matplotlib's PillowWriter): pip install pillow, or "
                "write .svg or .png"
            ) from None
    directory = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise InputError("is a directory: give a file to write", SourceLocation(str(p)))
    if not directory.is_dir():
        raise InputError("the output directory does not exist", SourceLocation(str(directory)))
    writable(p)  # read-only, a device: refused now, not after the work
    return fmt


def new_figure(width: float, height: float) -> Figure:
    """A figure on the Agg canvas (no window, no pyplot state), laid out so that titles and
    captions never overlap."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def save_figure(figure: Figure, path: str | os.PathLike[str]) -> None:
    """Write ``figure`` as its suffix says (svg or png), atomically; an SVG keeps its text as
    text (searchable, smaller), not as paths."""
    fmt = check_output(path)
    from matplotlib import rc_context

    # text as text, and clip ids from a fixed salt: the same picture is the same file
    with (
        rc_context({"svg.fonttype": "none", "svg.hashsalt": "macrogen"}),
        atomic_output(path, binary=True) as handle,
    ):
        metadata = {"Date": None} if fmt == "svg" else None
        figure.savefig(handle, format=fmt, metadata=metadata)


def save_animation(
    figure: Figure, draw: Callable[[int], None], count: int, path: str | os.PathLike[str]
) -> None:
    """Write ``count`` frames as a gif with matplotlib's PillowWriter, one second each.

    ``draw(i)`` draws frame ``i`` on ``figure``. The frames go to a temporary file beside
    ``path``, which replaces it only when all are written.
    """
    check_output(path)
    from matplotlib.animation import PillowWriter

    p = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".gif", dir=p.parent or Path("."))
    os.close(fd)
    try:
        writer = PillowWriter(fps=1)
        with writer.saving(figure, tmp, dpi=figure.dpi):
            for index in range(count):
                draw(index)
                writer.grab_frame()
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
