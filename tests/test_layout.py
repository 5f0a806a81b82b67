"""The size limits of the team's standards: no class over 200 lines, no function over 60, in
macrogen/ (a class or function past them is the place to split)."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "macrogen"
MAX_CLASS = 200
MAX_FUNCTION = 60


def oversized(root: Path) -> list[str]:
    """Every class over MAX_CLASS lines and function over MAX_FUNCTION, as ``file:line``."""
    out = []
    for path in sorted(root.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ClassDef):
                limit = MAX_CLASS
            elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                limit = MAX_FUNCTION
            else:
                continue
            length = (node.end_lineno or node.lineno) - node.lineno + 1
            if length > limit:
                out.append(f"{path.relative_to(root.parent)}:{node.lineno} {node.name} {length}")
    return out


def test_no_class_or_function_past_the_limits() -> None:
    assert oversized(PACKAGE) == []


def test_the_measure_finds_a_long_function(tmp_path: Path) -> None:
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    body = "".join(f"    x{i} = {i}\n" for i in range(MAX_FUNCTION))
    (pkg / "m.py").write_text(f"def long():\n{body}\n\ndef short():\n    return 1\n")
    assert oversized(pkg) == [f"pkg/m.py:1 long {MAX_FUNCTION + 1}"]
