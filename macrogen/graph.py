"""The action dependency graph: which action achieves or clobbers what another needs.

An edge ``a -> b`` carries ``achieves``: pairs (what ``a`` adds, what ``b`` needs) of the same
fluent, and ``clobbers``: pairs (what ``a`` deletes, what ``b`` needs). Literals match by
predicate and arity (the arguments are the actions' own parameters, so whether two literals
meet depends on the bindings a macro chooses).

>>> g = dependency_graph(domain)                              # doctest: +SKIP
>>> g.edges["move_link_to_central", "take_links_to_move"]["achieves"]   # doctest: +SKIP
[('in_centre(J)', 'in_centre(J)')]
"""

from __future__ import annotations

import networkx as nx

from macrogen.model import ActionSchema, Atom, Domain

__all__ = ["dependency_graph", "to_dot"]


def _needs(a: ActionSchema) -> list[Atom]:
    return list(a.pre)


def _meets(x: Atom, y: Atom) -> bool:
    return x.pred == y.pred and len(x.args) == len(y.args) and x.neg == y.neg


def dependency_graph(domain: Domain) -> nx.DiGraph:
    g = nx.DiGraph()
    for a in domain.actions:
        g.add_node(a.name, params=a.params)
    for a in domain.actions:
        adds = [e.atom for e in (*a.add, *a.conditional) if not e.atom.neg]
        dels = [e.atom for e in a.delete]
        for b in domain.actions:
            need = _needs(b)
            achieves = [(str(x), str(y)) for x in adds for y in need if _meets(x, y)]
            clobbers = [(str(x), str(y)) for x in dels for y in need if _meets(x, y)]
            if achieves or clobbers:
                g.add_edge(a.name, b.name, achieves=achieves, clobbers=clobbers)
    return g


def _quoted(text: str) -> str:
    """A DOT string: backslashes (clingo's modulo ``\\``) and quotes escaped."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_dot(g: nx.DiGraph) -> str:
    """The graph in Graphviz DOT: green edges achieve, red ones clobber."""
    lines = ["digraph actions {", "  rankdir=LR;", "  node [shape=box];"]
    for n in g.nodes:
        lines.append(f"  {_quoted(n)};")
    for a, b, data in g.edges(data=True):
        for kind, color in (("achieves", "darkgreen"), ("clobbers", "red3")):
            pairs = data.get(kind, [])
            if pairs:
                label = "\\n".join(_quoted(x)[1:-1] for x in sorted({x for x, _ in pairs}))
                lines.append(f'  {_quoted(a)} -> {_quoted(b)} [color={color}, label="{label}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"
