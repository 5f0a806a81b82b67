"""Pictures of an articulated object and of a plan: one frame per state.

In: an instance, optionally a plan (steps in the JSON shape, macro steps with ``expands_to``),
and an output path (.svg or .png: a grid of frames; .gif: an animation, one frame a second).
Out: the file, and the number of frames (the plan's steps plus one: the initial state first).

Each frame draws the chain as it lies: link ``L`` is a segment of length 1 at its absolute
angle ``hasAngle(L,A)``, ``A`` degrees counter-clockwise from the workspace's x axis, from the
end of link ``L - 1``. In the simple model link 1 hangs from the fixed base (the square, at
the origin); in the extended model the centred joint sits at the centre of the workspace (the
cross; with no joint centred, the chain is centred), the centred joint is ringed in red, and a
gripper that holds a link is a diamond on it near the joint (G0 orange, G1 green). The goal is
drawn faint beside it, free links (no goal) dotted at their initial angles. The caption is the
step's action; a macro step is labelled with its expansion.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from macrogen.domains.articulated.instance import Instance, SimpleInstance
from macrogen.domains.articulated.plans import validate_plan
from macrogen.domains.articulated.replay import actions_of
from macrogen.domains.articulated.simulator import apply
from macrogen.domains.articulated.states import ExtendedState, State, initial_state
from macrogen.domains.pictures import check_output, new_figure, save_animation, save_figure
from macrogen.domains.planfile import read_plan_file
from macrogen.errors import InputError

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["Frame", "draw", "draw_files", "frames"]

Point = tuple[float, float]
_GRIPPER_COLOURS = {0: "tab:orange", 1: "tab:green"}


@dataclass(frozen=True)
class Frame:
    """A state to draw and its caption."""

    state: State
    caption: str


def _call(action: str, args: Sequence[Any]) -> str:
    return f"{action}({','.join(map(str, args))})"


def frames(inst: Instance, steps: Sequence[Mapping[str, Any]]) -> list[Frame]:
    """The initial state, then the state after each step; refused when a step cannot apply."""
    verdict = validate_plan(inst, steps)
    if verdict.illegal is not None:
        raise InputError(f"the plan cannot be drawn: {verdict.illegal}")
    state = initial_state(inst)
    out = [Frame(state, "initial state")]
    for entry in steps:
        parts = entry.get("expands_to", [entry])
        for part in parts:
            state = apply(inst, state, part["action"], part["args"])
        caption = f"step {entry['step']}: {_call(entry['action'], entry['args'])}"
        if "expands_to" in entry:
            caption += " = " + " ; ".join(_call(p["action"], p["args"]) for p in parts)
        out.append(Frame(state, caption))
    return out


def _chain(inst: Instance, angles: Sequence[int], centre: int | None) -> list[Point]:
    """The joints' points: the base (simple) or the centred joint (extended) at the origin."""
    points: list[Point] = [(0.0, 0.0)]
    for angle in angles:
        x, y = points[-1]
        rad = math.radians(angle)
        points.append((x + math.cos(rad), y + math.sin(rad)))
    if isinstance(inst, SimpleInstance):
        return points
    if centre is not None:
        ox, oy = points[centre]
    else:
        ox = sum(x for x, _ in points) / len(points)
        oy = sum(y for _, y in points) / len(points)
    return [(x - ox, y - oy) for x, y in points]


def _goal_angles(inst: Instance) -> list[int]:
    return [g if g is not None else a for g, a in zip(inst.goal, inst.initial, strict=True)]


@dataclass(frozen=True)
class _Layout:
    """Where the goal goes and the limits shared by every frame."""

    goal: list[Point]
    xlim: tuple[float, float]
    ylim: tuple[float, float]


def _layout(inst: Instance, shown: Sequence[Frame]) -> _Layout:
    chains = [_chain(inst, f.state.angles, _centre(f.state)) for f in shown]
    right = max(x for chain in chains for x, _ in chain)
    goal = _chain(inst, _goal_angles(inst), None)
    gx = min(x for x, _ in goal)
    goal = [(x - gx + right + 1.2, y) for x, y in goal]
    xs = [x for chain in [*chains, goal] for x, _ in chain]
    ys = [y for chain in [*chains, goal] for _, y in chain]
    return _Layout(goal, (min(xs) - 0.6, max(xs) + 0.6), (min(ys) - 0.6, max(ys) + 0.6))


def _centre(state: State) -> int | None:
    return state.centre if isinstance(state, ExtendedState) else None


def _draw_frame(axes: Axes, inst: Instance, frame: Frame, layout: _Layout) -> None:
    axes.clear()
    axes.set_xlim(*layout.xlim)
    axes.set_ylim(*layout.ylim)
    axes.set_aspect("equal")
    axes.set_axis_off()
    _draw_goal(axes, inst, layout.goal)
    state = frame.state
    points = _chain(inst, state.angles, _centre(state))
    if isinstance(inst, SimpleInstance):
        axes.plot([0], [0], marker="s", markersize=9, color="dimgray", zorder=3)
    else:
        axes.plot([0], [0], marker="+", markersize=14, color="gray", zorder=1)
    for link in range(1, inst.links + 1):
        _draw_link(axes, inst, link, points, alpha=1.0)
    inner = points[1:-1]  # the joints between links (there are at least two links)
    axes.plot(
        [x for x, _ in inner],
        [y for _, y in inner],
        "o",
        markersize=4,
        color="white",
        markeredgecolor="0.2",
        zorder=3,
    )
    if isinstance(state, ExtendedState):
        _draw_hands(axes, state, points)
    caption = [*textwrap.wrap(frame.caption, 46), f"angles {' '.join(map(str, state.angles))}"]
    axes.set_title("\n".join(caption), fontsize=7)


def _colour(inst: Instance, link: int) -> Any:
    from matplotlib import colormaps

    return colormaps["viridis"](0.85 * (link - 1) / max(1, inst.links - 1))


def _draw_link(axes: Axes, inst: Instance, link: int, points: list[Point], alpha: float) -> None:
    """Link ``link``: thicker links lower down, so that links lying on each other both show."""
    (x0, y0), (x1, y1) = points[link - 1], points[link]
    free = alpha < 1 and inst.goal[link - 1] is None
    width = 6.0 - 4.0 * (link - 1) / max(1, inst.links - 1)
    axes.plot(
        [x0, x1],
        [y0, y1],
        ":" if free else "-",
        color=_colour(inst, link),
        alpha=alpha,
        linewidth=width,
        solid_capstyle="butt",
        zorder=2 + link / 100 if alpha == 1 else 1,
    )
    if alpha == 1:
        nx, ny = -(y1 - y0) * 0.16, (x1 - x0) * 0.16  # beside the link's middle
        mx, my = (x0 + x1) / 2 + nx, (y0 + y1) / 2 + ny
        axes.text(mx, my, str(link), fontsize=6, ha="center", va="center", color="0.25")


def _draw_goal(axes: Axes, inst: Instance, goal: list[Point]) -> None:
    for link in range(1, inst.links + 1):
        _draw_link(axes, inst, link, goal, alpha=0.3)
    top = max(y for _, y in goal)
    axes.text(sum(x for x, _ in goal) / len(goal), top + 0.25, "goal", fontsize=6, color="0.6")


def _draw_hands(axes: Axes, state: ExtendedState, points: list[Point]) -> None:
    if state.centre is not None:
        x, y = points[state.centre]
        axes.plot([x], [y], "o", markersize=9, fillstyle="none", color="tab:red", zorder=4)
    for gripper, link in sorted(state.grasped):
        near, far = points[link], points[link - 1]
        if state.centre is not None and link == state.centre + 1:
            near, far = points[link - 1], points[link]
        x = near[0] + 0.3 * (far[0] - near[0])
        y = near[1] + 0.3 * (far[1] - near[1])
        colour = _GRIPPER_COLOURS.get(gripper, "black")
        axes.plot([x], [y], "D", markersize=6, color=colour, zorder=5)
        axes.text(x, y, f" G{gripper}", fontsize=6, color=colour, zorder=5)


def draw(inst: Instance, steps: Sequence[Mapping[str, Any]] | None, out: str, title: str) -> int:
    """Write the picture of ``inst`` (and ``steps``) to ``out``; the number of frames."""
    fmt = check_output(out)
    shown = frames(inst, steps or [])
    layout = _layout(inst, shown)
    width = layout.xlim[1] - layout.xlim[0]
    height = layout.ylim[1] - layout.ylim[0]
    scale = 0.55  # inches per link length
    if fmt == "gif":
        figure = new_figure(max(4.0, width * scale * 1.5), max(3.2, height * scale * 1.5 + 0.8))
        axes = figure.add_subplot()
        figure.suptitle(title, fontsize=7)
        save_animation(figure, lambda i: _draw_frame(axes, inst, shown[i], layout), len(shown), out)
        return len(shown)
    columns = min(4, len(shown))
    rows = -(-len(shown) // columns)
    cell = (max(2.6, width * scale), max(2.2, height * scale + 0.7))
    figure = new_figure(cell[0] * columns, cell[1] * rows + 0.4)
    for index, frame in enumerate(shown):
        _draw_frame(figure.add_subplot(rows, columns, index + 1), inst, frame, layout)
    figure.suptitle(title, fontsize=8)
    save_figure(figure, out)
    return len(shown)


def draw_files(inst: Instance, plan_path: str | None, out: str) -> int:
    """:func:`draw` with the plan read from a plan file (JSON, clingo's output or facts)."""
    from macrogen.domains.articulated.plugin import describe

    check_output(out)
    steps = None
    if plan_path is not None:
        plan = read_plan_file(plan_path, actions_of(inst))
        steps = list(plan.steps)
    return draw(inst, steps, out, describe(inst) + "; the goal faint on the right")
