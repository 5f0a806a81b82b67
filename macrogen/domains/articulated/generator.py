"""Random instances, one random stream per instance (the study's benchmark by default).

In: a model, class sizes, a count and a seed. Out: instances with their relative paths.
"""

from __future__ import annotations

import random
from collections.abc import Sequence

from macrogen.domains.articulated.instance import ExtendedInstance, Instance, Model, SimpleInstance


def generate(
    model: Model, links: Sequence[int], angles: Sequence[int], per_class: int, seed: int
) -> list[tuple[str, Instance]]:
    """``per_class`` random instances for each class (links, angles), with relative paths.

    Each instance has its own random stream, seeded by ``seed``, the model, the class and its
    index, so that a class's instances do not change when other classes are added. Every link
    gets a uniform initial and a uniform goal angle; in the extended model the centred joint is
    uniform over the ``N - 1`` joints and "none" (each with probability ``1/N``). An instance
    whose initial state already satisfies its goal is drawn again from the same stream.
    """
    if model not in ("simple", "extended"):
        raise ValueError(f"unknown model {model!r} (simple or extended)")
    for count in links:
        if count < 2:
            raise ValueError(f"a chain needs at least 2 links, not {count}")
    for count in angles:
        if count < 2 or 360 % count:
            raise ValueError(f"{count} angles do not divide 360 degrees (need n >= 2, 360 % n = 0)")
    if per_class < 0:
        raise ValueError(f"the number of instances per class must not be negative: {per_class}")
    width = max(2, len(str(per_class)))
    out: list[tuple[str, Instance]] = []
    for n_links in dict.fromkeys(links):
        for n_angles in dict.fromkeys(angles):
            for index in range(per_class):
                rng = random.Random(f"{seed}:{model}:{n_links}:{n_angles}:{index}")
                inst = _draw(model, n_links, n_angles, rng)
                out.append((f"{n_links}_{n_angles}/instance_{index + 1:0{width}d}.lp", inst))
    return out


def _draw(model: Model, links: int, angle_count: int, rng: random.Random) -> Instance:
    granularity = 360 // angle_count
    while True:
        initial = tuple(rng.randrange(angle_count) * granularity for _ in range(links))
        goal = tuple(rng.randrange(angle_count) * granularity for _ in range(links))
        if model == "simple":
            inst: Instance = SimpleInstance(links, angle_count, initial, goal)
        else:
            centre = rng.choice([None, *range(1, links)])
            inst = ExtendedInstance(links, angle_count, initial, goal, centre)
        if goal != initial:
            return inst
