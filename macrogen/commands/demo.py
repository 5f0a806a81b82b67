"""``macrogen demo``: the whole pipeline on the shipped files and a generated instance.

Parse ``saes.lp``, compose ``paper.macros``, write the macro encoding, generate an instance of
the articulated-object domain, and plan it with SAES and with MAES side by side; the macro
plan is expanded into simple actions and both plans are replayed by the reference simulator;
the MAES plan is drawn (``--picture``, when matplotlib is installed).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from macrogen.commands._options import integer, seconds
from macrogen.commands.generate import angle_count
from macrogen.commands.plan import Memout, plan_bounded
from macrogen.domains import articulated, lower_bound
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import Named, refuse_overwriting, writable, write_atomic
from macrogen.pipeline import compile_macros
from macrogen.plan import Plan

BASE = "encodings/base/saes.lp"
SYMMETRY = "encodings/base/saes_symmetry.lp"
BOUND = "encodings/base/saes_bound.lp"
MACROS = "encodings/macros/paper.macros"
GENERATED = "encodings/generated"
# The demo plans its instance optimally, twice; past this it would not finish (larger
# instances: `macrogen generate`, then `macrogen plan --timeout S --memory-limit MB`).
MAX_LINKS = 1000


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "demo",
        help="the pipeline on the shipped encodings and a generated instance",
        description="Parse encodings/base/saes.lp, compose encodings/macros/paper.macros, "
        "write the macro encoding, generate an instance, and plan it with SAES and MAES.",
    )
    p.add_argument("--root", default=".", help="the checkout (default: the current directory)")
    p.add_argument("--out", default="demo-out", help="where to write (default: demo-out)")
    p.add_argument(
        "--links",
        type=integer(2, MAX_LINKS, "a chain has at least 2; the demo plans it optimally"),
        default=6,
    )
    p.add_argument("--angles", type=angle_count, default=4, help="a divisor of 360, at least 2")
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--timeout", type=seconds, default=120.0, help="per plan, seconds")
    p.add_argument(
        "--picture",
        default=None,
        metavar="FILE",
        help="where to draw the MAES plan (.svg, .png, .gif; default OUT/plan.svg)",
    )
    p.set_defaults(run=run)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def _say(text: str = "") -> None:
    sys.stdout.write(text + "\n")
    sys.stdout.flush()


def _committed(root: Path) -> list[Named]:
    """What the demo must never write over: its inputs and the committed generated files."""
    files = [Named("an input of the demo", root / rel) for rel in (BASE, SYMMETRY, BOUND, MACROS)]
    generated = root / GENERATED
    if generated.is_dir():
        files += [Named("a committed generated file", f) for f in sorted(generated.iterdir())]
    return files


def _plan(files: list[str], instance: Path, timeout: float, constants: dict[str, str]) -> Plan:
    result = plan_bounded(
        files,
        [str(instance)],
        timeout=timeout,
        mode="incremental",
        start_horizon="auto",
        constants=constants,
        lower_bound=lower_bound,
    )
    if isinstance(result, Memout):  # only under a memory limit, which the demo does not set
        raise InputError(result.message)
    return result


def run(args: argparse.Namespace) -> int:
    root, out = Path(args.root), Path(args.out)
    if args.picture is not None:
        _check_picture(Path(args.picture))
    _prepare(root, out)
    base = [str(root / BASE), str(root / SYMMETRY)]
    maes = _compile(root, base, out)
    inst, instance = _generate(args, out)
    results = _plan_both(root, base, maes, instance, args.timeout)
    maes_plan = results[1][1]
    if maes_plan.solved:
        _say("\n6. The MAES plan, each macro step expanded into its simple actions")
        for st in maes_plan.steps:
            line = f"   {st.step:>2}  {st}"
            if st.expands_to:
                line += "\n       = " + " ; ".join(
                    f"{a}({','.join(map(str, xs))})" for a, xs in st.expands_to
                )
            _say(line)
    status = _replay(inst, results, args.timeout)
    written = "maes.lp, instance.lp"
    if maes_plan.solved:
        picture = args.picture or str(out / "plan.svg")
        drawn = _draw(str(instance), maes_plan, picture)
        if drawn:
            written += ", plan.svg" if args.picture is None else ""
    _say(f"\nFiles in {out}/: {written}. Next: docs/cli.md, README.md.")
    return status


def _prepare(root: Path, out: Path) -> None:
    """The demo's inputs are there, and its outputs may be written (never over an input)."""
    for rel in (BASE, SYMMETRY, BOUND, MACROS):
        if not (root / rel).is_file():
            raise InputError(f"{root / rel}: not found (run the demo from the checkout)")
    if out.exists() and not out.is_dir():
        raise InputError(
            "--out is a file: the demo writes a directory (maes.lp, instance.lp)",
            SourceLocation(str(out)),
        )
    outputs = [Named("--out", out / "maes.lp"), Named("--out", out / "instance.lp")]
    refuse_overwriting(outputs, _committed(root))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(
            f"cannot create the directory: {exc.strerror}", SourceLocation(str(out))
        ) from None


def _compile(root: Path, base: list[str], out: Path) -> Path:
    """Steps 1 to 3: parse, compose and write the macro encoding (its path)."""
    _say(f"1. Parse {BASE} (with the symmetry breaking of {SYMMETRY})")
    compiled = compile_macros(base, str(root / MACROS))
    for a in compiled.domain.actions:
        _say(
            f"   {a}: {_count(len(a.pre) + len(a.pre_neg), 'precondition')}, "
            f"{_count(len(a.add) + len(a.conditional), 'add')}, "
            f"{_count(len(a.delete), 'delete')} (the symmetry fluents included)"
        )

    _say(f"\n2. Compose {MACROS} with the published formulas")
    for c in compiled.compositions:
        m = c.macro
        _say(f"   {m.spec_text()}")
        schema = m.schema
        pre = [*map(str, schema.pre), *(f"not {x}" for x in schema.pre_neg)]
        # '; ' between literals: an effect's condition is itself a list joined by ','
        _say(f"     pre {'; '.join(pre)}")
        _say(f"     add {'; '.join(map(str, (*schema.add, *schema.conditional)))}")
        _say(f"     del {'; '.join(map(str, schema.delete))}")

    maes = out / "maes.lp"
    write_atomic(maes, compiled.text(name=str(maes)))
    _say(
        f"\n3. Write the macro encoding (MAES: the macros beside the simple actions, over SAES "
        f"with its symmetry breaking, as encodings/generated/maes_symmetry.lp): {maes}"
    )
    return maes


def _generate(args: argparse.Namespace, out: Path) -> tuple[articulated.Instance, Path]:
    """Step 4: the instance, and the file it is written to."""
    ((_, inst),) = articulated.generate("extended", [args.links], [args.angles], 1, args.seed)
    instance = out / "instance.lp"
    write_atomic(instance, articulated.write_instance(inst))
    optimum = articulated.optimum(inst)
    _say(
        f"\n4. Generate an object of {args.links} links at {args.angles} angles: {instance} "
        f"(its optimum, by the domain's own dynamic program: {optimum} simple steps)"
    )
    return inst, instance


def _plan_both(
    root: Path, base: list[str], maes: Path, instance: Path, timeout: float
) -> list[tuple[str, Plan, float]]:
    """Step 5: SAES and MAES planned, and their table."""
    _say(
        "\n5. Plan with SAES and with MAES (incremental, from the admissible lower bound; "
        "'optimal' is the fewest steps of the encoding: for MAES, macro steps)"
    )
    runs: list[tuple[str, list[str], dict[str, str]]] = [
        ("SAES", [*base, str(root / BOUND)], {}),
        ("MAES", [str(maes), str(root / BOUND)], {"setup": "1"}),
    ]
    results: list[tuple[str, Plan, float]] = []
    for name, files, constants in runs:
        t0 = time.monotonic()
        result = _plan(files, instance, timeout, constants)
        results.append((name, result, time.monotonic() - t0))
    _say(f"   {'':6}{'status':>9}{'steps':>7}{'simple steps':>14}{'time':>9}{'optimal':>9}")
    for name, result, took in results:
        simple = len(result.expanded) if result.solved else "-"
        steps = result.length if result.solved else "-"
        _say(
            f"   {name:6}{result.status:>9}{steps!s:>7}{simple!s:>14}{took:>8.2f}s"
            f"{'yes' if result.optimal else 'no':>9}"
        )
    return results


def _replay(
    inst: articulated.Instance, results: list[tuple[str, Plan, float]], timeout: float
) -> int:
    """Step 7: both plans replayed by the simulator; 1 when one is missing or invalid."""
    _say("\n7. Replay both plans in the reference simulator (Python, independent of ASP)")
    status = 0
    for name, result, _ in results:
        if not result.solved:
            _say(f"   {name}: no plan within {timeout:.0f} s")
            status = 1
            continue
        check = articulated.validate_plan(inst, [s.to_json() for s in result.steps])
        verdict = "valid, reaches the goal" if check.ok else f"INVALID: {check}"
        _say(f"   {name}: {verdict}")
        if not check.ok:
            status = 1
    return status


def _check_picture(p: Path) -> None:
    """A --picture the demo could never write is refused before the work; only a missing
    matplotlib skips the drawing at the end."""
    from macrogen.domains.pictures import FORMATS

    where = SourceLocation(str(p))
    if p.suffix.lstrip(".").lower() not in FORMATS:
        raise InputError("--picture: a picture is written as .svg, .png or .gif", where)
    directory = p.parent if str(p.parent) else Path(".")
    if not directory.is_dir():
        raise InputError("--picture: the output directory does not exist", where)
    writable(p)


def _draw(instance: str, result: Plan, picture: str) -> bool:
    """Step 8: the MAES plan drawn, one frame per step (when matplotlib is there)."""
    import json
    import tempfile

    try:
        from macrogen.domains.pictures import check_output

        check_output(picture)
    except InputError as err:
        _say(f"\n8. Draw the MAES plan: skipped ({err})")
        return False
    with tempfile.TemporaryDirectory(prefix="macrogen-demo-") as tmp:
        plan_file = Path(tmp) / "plan.json"
        plan_file.write_text(json.dumps([s.to_json() for s in result.steps]), encoding="utf-8")
        frames = articulated.PLUGIN.draw(instance, str(plan_file), picture)
    _say(f"\n8. Draw the MAES plan, one frame per step ({frames} frames): {picture}")
    return True
