"""A union-find over hashable items: which items one chain of joins connects.

In: pairs joined (:meth:`UnionFind.union`). Out: a representative per item
(:meth:`UnionFind.find`), the smallest of its class, so that classes are found in a stable
order; :func:`classes` counts the classes of some items.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import Any

__all__ = ["UnionFind", "classes"]


class UnionFind:
    def __init__(self) -> None:
        self.parent: dict[Any, Any] = {}

    def find(self, x: Any) -> Any:
        self.parent.setdefault(x, x)
        root = x
        while self.parent[root] != root:
            root = self.parent[root]
        while self.parent[x] != root:
            self.parent[x], x = root, self.parent[x]
        return root

    def union(self, a: Any, b: Any) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[max(ra, rb)] = min(ra, rb)


def classes(uf: UnionFind, items: Iterable[Hashable]) -> int:
    """How many classes of ``uf`` the ``items`` fall in."""
    return len({uf.find(i) for i in items})
