"""``macrogen show``: a picture of an instance, or of a plan on it, one frame per step.

See docs/cli.md and docs/domain.md (what the pictures show). Needs matplotlib (the ``plot``
extra); a .gif needs Pillow too, which comes with matplotlib.
"""

from __future__ import annotations

import argparse

from macrogen.domains import plugin_for
from macrogen.domains.pictures import check_output

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "show",
        help="draw an instance, or a plan on it (svg, png: a grid of frames; gif: an animation)",
        description="Draw the instance (its initial state, the goal faint beside it) or, with "
        "--plan, one frame per step of the plan (the initial state first; the step's action "
        "as the caption, a macro step with its expansion). The plan is JSON (macrogen plan "
        "--json), clingo's printed answer or facts, as for macrogen validate --plan.",
    )
    p.add_argument("instance", help="the instance file")
    p.add_argument("--plan", metavar="PLAN", help="the plan to draw, step by step")
    p.add_argument(
        "-o", "--out", required=True, metavar="FILE", help="FILE.svg, FILE.png or FILE.gif"
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    check_output(args.out)
    plugin = plugin_for(args.instance)
    frames = plugin.draw(args.instance, args.plan, args.out)
    print(f"wrote {args.out}: {frames} frame{'s' if frames != 1 else ''}")
    return 0
