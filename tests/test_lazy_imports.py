"""``import macrogen`` and ``macrogen plan`` load only what they use (the names of the facade
on first use, one command module per run); what is loaded is checked, never how long it takes."""

from __future__ import annotations

import argparse
import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

from macrogen.cli import HELP, _command_modules, build_parser, main

ROOT = Path(__file__).resolve().parent.parent
SAES = str(ROOT / "encodings/base/saes.lp")
# what planning never needs: the checker, the composer, the emitter, the suggester, the
# benchmark runner and report, and their libraries
NOT_FOR_PLANNING = (
    "macrogen.check",
    "macrogen.compose",
    "macrogen.emit",
    "macrogen.suggest",
    "macrogen.bench",
    "macrogen.report",
    "macrogen.mutants",
    "macrogen.spec",  # the macro language: only for an encoding with %@macro directives
    "macrogen.parse.domain",  # the reader of action schemas: planning needs the dialects
    "macrogen.domains.articulated.generator",
    "macrogen.domains.articulated.search",
    "networkx",
    "matplotlib",
    "tqdm",
    "lark",
    "multiprocessing",
    "concurrent.futures",
)


def loaded_after(code: str) -> set[str]:
    """The modules loaded by a fresh interpreter after running ``code``."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=ROOT
    ).stdout
    return set(json.loads(out.splitlines()[-1]))


def test_import_macrogen_loads_no_stage() -> None:
    loaded = {m for m in loaded_after("import macrogen") if m.startswith("macrogen")}
    assert loaded == {"macrogen", "macrogen._version", "macrogen.errors"}
    assert "clingo" not in loaded_after("import macrogen")


def test_planning_loads_no_other_stage(tmp_path: Path) -> None:
    from macrogen.domains import articulated as A

    ((_, inst),) = A.generate("extended", [3], [4], 1, 1)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    for argv in (["plan", "--help"], ["plan", SAES, str(path)]):
        code = (
            "import contextlib, io\nfrom macrogen.cli import main\n"
            f"with contextlib.redirect_stdout(io.StringIO()):\n"
            f"    try:\n        main({argv!r})\n    except SystemExit:\n        pass"
        )
        loaded = loaded_after(code)
        assert "macrogen.plan" in loaded
        assert not {m for m in loaded if m.split(".")[0:2] == ["macrogen", "commands"]} - {
            "macrogen.commands",
            "macrogen.commands.plan",
            "macrogen.commands._limits",  # the command layer's checks of bad numbers
            "macrogen.commands._options",
            "macrogen.commands._race",  # the search raced against the stages
        }
        wrong = {m for m in loaded for n in NOT_FOR_PLANNING if m == n or m.startswith(n + ".")}
        assert not wrong, argv


def test_planning_in_this_process_loads_no_other_stage(tmp_path: Path) -> None:
    # `macrogen plan` plans in a forked child: what the planning itself loads, in process
    from macrogen.domains import articulated as A

    ((_, inst),) = A.generate("extended", [3], [4], 1, 1)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    code = (
        "from macrogen.domains import find_plugin\nfrom macrogen.plan import plan\n"
        f"bound = find_plugin({str(path)!r}).lower_bound\n"
        f"assert plan({SAES!r}, {str(path)!r}, start_horizon='auto', lower_bound=bound).solved"
    )
    loaded = loaded_after(code)
    assert "macrogen.domains.articulated.optima" in loaded  # the bound was asked for
    wrong = {m for m in loaded for n in NOT_FOR_PLANNING if m == n or m.startswith(n + ".")}
    assert not wrong


def test_the_help_lines_are_the_commands_own() -> None:
    sub = argparse.ArgumentParser().add_subparsers()
    for name in _command_modules():
        importlib.import_module(f"macrogen.commands.{name}").register(sub)
    own = {a.dest: a.help for a in sub._choices_actions}
    assert own == {n: HELP[n] for n in own}
    assert set(own) == set(HELP)


def test_the_listing_names_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert all(name in out and HELP[name][:30] in " ".join(out.split()) for name in HELP)
    assert set(build_parser()._subparsers._group_actions[0].choices) == set(HELP)  # type: ignore[union-attr]


def test_the_facade_names_resolve_and_the_functions_stay() -> None:
    # importing a module binds it on its package: the facade's functions must stay
    import macrogen.check
    import macrogen.compose
    import macrogen.emit
    import macrogen.plan

    for name in macrogen.__all__:
        assert getattr(macrogen, name) is not None
    # each is the module itself, callable as the facade's function
    for name in ("check", "compose", "emit", "plan"):
        module = getattr(macrogen, name)
        assert module is sys.modules[f"macrogen.{name}"] and callable(module), name
    assert set(macrogen.__all__) <= set(dir(macrogen))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        macrogen.nope  # noqa: B018


def test_import_macrogen_compose_then_its_names_resolve() -> None:
    # a fresh interpreter: the facade must not shadow the package, whatever is asked first
    for first in ("import macrogen.compose", "import macrogen; macrogen.compose", ""):
        probe = (
            f"{first}\nimport macrogen.compose\nimport macrogen.compose.bindings\n"
            "from macrogen.compose import compose_all\n"
            "print(macrogen.compose.compose_all is compose_all,"
            " macrogen.compose.Composition.__module__, macrogen.compose.bindings.__name__)"
        )
        out = subprocess.run(
            [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=ROOT
        ).stdout.split()
        assert out == ["True", "macrogen.compose.macro", "macrogen.compose.bindings"], first


def test_the_plan_and_check_modules_are_not_shadowed_and_still_call() -> None:
    # a fresh interpreter each: `import macrogen.plan.search` used to find the function
    probes = [
        "import macrogen.plan.search\nimport macrogen\n"
        "print(macrogen.plan.load_program.__module__, macrogen.plan.search.__name__)",
        "import macrogen\nmacrogen.plan\nimport macrogen.plan.engines\n"
        "print(macrogen.plan.plan.__module__, macrogen.plan.engines.__name__)",
        "import macrogen.check.proof, macrogen.emit\nimport macrogen\n"
        "print(macrogen.check.proof.__name__, macrogen.emit.emit.__module__)",
    ]
    outs = [
        subprocess.run(
            [sys.executable, "-c", p], capture_output=True, text=True, check=True, cwd=ROOT
        ).stdout.split()
        for p in probes
    ]
    assert outs == [
        ["macrogen.plan.program", "macrogen.plan.search"],
        ["macrogen.plan", "macrogen.plan.engines"],
        ["macrogen.check.proof", "macrogen.emit"],
    ]


def test_the_callable_modules_do_what_their_functions_do(tmp_path: Path) -> None:
    import macrogen

    domain = macrogen.load_domain(str(ROOT / "encodings" / "base" / "saes.lp"))
    comps = macrogen.compose(domain, str(ROOT / "encodings" / "macros" / "paper.macros"))
    from macrogen.emit import emit

    assert macrogen.emit(domain, comps) == emit(domain, comps)


def test_calling_the_compose_package_is_compose_all_over_the_spec(tmp_path: Path) -> None:
    import macrogen
    import macrogen.compose
    from macrogen.compose import compose_all
    from macrogen.parse import load_domain
    from macrogen.spec import read_spec

    domain = load_domain(SAES)
    spec = ROOT / "encodings/macros/paper.macros"
    expected = compose_all(domain, read_spec(str(spec)))
    assert len(expected) > 1
    assert macrogen.compose(domain, spec) == expected
    assert macrogen.compose(domain, str(spec)) == expected
    assert macrogen.compose(domain, read_spec(str(spec))[:1]) == expected[:1]
    assert macrogen.compose(domain, read_spec(str(spec))[0]) == expected[:1]
    # spec text: the same macros, placed in '<spec>'
    from_text = macrogen.compose(domain, spec.read_text())
    assert [c.location.file for c in from_text if c.location] == ["<spec>"] * len(expected)
    assert [(c.macro, c.rules) for c in from_text] == [(c.macro, c.rules) for c in expected]
