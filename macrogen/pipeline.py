"""The compiler's stages chained: read the encoding, compose the spec, write the encodings.

>>> compiled = compile_macros("saes.lp", "paper.macros")  # doctest: +SKIP
>>> maes_only = compiled.text(only_macros=True)           # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from macrogen.compose import Composition, compose_all
from macrogen.emit import emit
from macrogen.errors import SourceLocation, SpecError
from macrogen.fileio import read_text
from macrogen.model import Domain
from macrogen.parse import load_domain
from macrogen.spec import read_spec

__all__ = ["Compiled", "compile_macros"]


@dataclass(frozen=True)
class Compiled:
    domain: Domain
    compositions: tuple[Composition, ...]
    spec_file: str
    sources: dict[str, str]

    def text(self, *, only_macros: bool = False, incremental: bool = False, name: str = "") -> str:
        return emit(
            self.domain,
            self.compositions,
            only_macros=only_macros,
            incremental=incremental,
            sources=self.sources,
            header=f"Macros from {self.spec_file}; run `macrogen compose` (or `make generated`).",
            name=name or "<macros>",
        )


def compile_macros(base: str | Sequence[str], spec: str) -> Compiled:
    files = [base] if isinstance(base, str) else list(base)
    sources = {f: read_text(f, "encoding") for f in files}
    domain = load_domain(files)
    specs = read_spec(spec)
    if not specs:
        raise SpecError("the specification defines no macro", SourceLocation(spec))
    comps = compose_all(domain, specs)
    return Compiled(domain, tuple(comps), spec, sources)
