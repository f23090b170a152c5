"""The ``tactree`` command line: validate, render, run, skills.

Exit codes: 0 success (a valid spec, a tree that ended in SUCCESS), 1 a tree
that ended in FAILURE, 2 a user error (invalid spec, missing file, unknown
backend), printed as ``FILE:LINE:COL: error: …`` lines on stderr with no
traceback. Set ``TACTREE_DEBUG=1`` to see tracebacks of internal errors.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.table import Table

from tactree.errors import SpecError, TactreeError

__all__ = ["app", "main"]

app = typer.Typer(
    name="tactree",
    help="Behaviour-tree task orchestration for contact-rich manipulation.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)
out = Console(highlight=False, soft_wrap=True)
err = Console(stderr=True, highlight=False, soft_wrap=True)
T = TypeVar("T")

EXIT_OK, EXIT_FAILURE, EXIT_USER_ERROR, EXIT_INTERNAL = 0, 1, 2, 3


def _report(exc: TactreeError) -> None:
    if isinstance(exc, SpecError):
        for diag in exc.diagnostics:
            print(diag.format(), file=sys.stderr)
        n = len(exc.diagnostics)
        print(f"{n} error{'s' if n != 1 else ''}", file=sys.stderr)
    else:
        print(f"error: {exc}", file=sys.stderr)


def _guarded(action: Callable[[], T]) -> T:
    """Run ``action``; user errors exit 2 with their message, never a traceback."""
    try:
        return action()
    except TactreeError as exc:
        _report(exc)
        raise typer.Exit(EXIT_USER_ERROR) from None


@app.command()
def validate(specs: Annotated[list[Path], typer.Argument(help="spec files to check")]) -> None:
    """Check specs; print every problem as FILE:LINE:COL: error: …; exit 0 if all are valid, 2 otherwise."""
    import tactree

    bad = 0
    for spec in specs:
        try:
            loaded = tactree.load(spec)
            out.print(f"ok: {spec} ({loaded.name}: {len(loaded.tree.walk())} nodes, cell {loaded.cell.name})")
        except TactreeError as exc:
            _report(exc)
            bad += 1
    if bad:
        raise typer.Exit(EXIT_USER_ERROR)


@app.command()
def render(
    spec: Annotated[Path, typer.Argument(help="spec file")],
    output: Annotated[Path, typer.Option("-o", "--output", help="OUT.txt, OUT.dot, OUT.svg or OUT.png")],
) -> None:
    """Draw a spec's tree (subtrees and includes expanded) as text, DOT, SVG or PNG."""
    import tactree
    from tactree.trees.render import render_file

    def go() -> None:
        loaded = tactree.load(spec)
        render_file(loaded, output)

    _guarded(go)
    out.print(f"wrote {output}")


@app.command()
def run(
    spec: Annotated[Path, typer.Argument(help="spec file")],
    backend: Annotated[str, typer.Option("--backend", "-b", help="dryrun | sim | ros2")] = "",
    seed: Annotated[int | None, typer.Option("--seed", help="seed of the run's random draws")] = None,
    json_out: Annotated[Path | None, typer.Option("--json", help="write the result as JSON here")] = None,
    rate: Annotated[float, typer.Option("--rate", help="tick rate [Hz]", min=0.1, max=10000)] = 50.0,
    max_time: Annotated[float | None, typer.Option("--max-time", help="stop after this much run time [s]", min=0.0)] = None,
) -> None:
    """Run a spec to its end; exit 0 on SUCCESS, 1 on FAILURE, 2 on an invalid spec."""
    import tactree
    from tactree.backends import DEFAULT_BACKEND

    chosen = backend or DEFAULT_BACKEND
    result = _guarded(lambda: tactree.run(spec, backend=chosen, seed=seed, rate=rate, max_time=max_time))
    data = {"spec": str(spec), "backend": chosen, **result.to_json()}
    if json_out is not None:
        try:
            json_out.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        except OSError as exc:
            print(f"error: cannot write {json_out}: {exc}", file=sys.stderr)
            raise typer.Exit(EXIT_USER_ERROR) from None
    colour = "green" if result.status == "SUCCESS" else "red"
    out.print(
        f"[bold {colour}]{result.status}[/] {spec} on {chosen}: {result.ticks} ticks, "
        f"{result.sim_time:.2f} s run time, {result.wall_time:.2f} s wall"
    )
    if result.failure is not None:
        out.print(result.failure.format(), markup=False)
    raise typer.Exit(EXIT_OK if result.status == "SUCCESS" else EXIT_FAILURE)


@app.command()
def skills(as_json: Annotated[bool, typer.Option("--json", help="print JSON instead of tables")] = False) -> None:
    """List every registered skill, condition and planner with its params, units and defaults."""
    from tactree.catalog import describe_registry
    from tactree.registry import default_registry

    entries = _guarded(lambda: describe_registry(default_registry()))
    if as_json:
        print(json.dumps(entries, indent=2, default=str))
        return
    for entry in entries:
        title = f"{entry['kind']} [bold]{entry['name']}[/] — {entry['summary']}"
        if entry.get("resources"):
            title += "  (uses " + ", ".join(f"{k}: {v}" for k, v in entry["resources"].items()) + ")"
        table = Table(title=title, title_justify="left", show_edge=False, pad_edge=False)
        for col in ("param", "type", "unit", "default", "bounds", "description"):
            table.add_column(col)
        for p in entry["params"]:
            table.add_row(*_param_row(p))
        out.print(table)
        out.print()


def _param_row(p: dict[str, Any]) -> list[str]:
    kind = "|".join(map(str, p["choices"])) if p["choices"] else p["type"]
    if p["cell_ref"]:
        kind += f" (cell {p['cell_ref']})"
    unit = p["unit"] or ""
    if p["bare_unit"] and p["bare_unit"] != p["unit"]:
        unit += f" (bare: {p['bare_unit']})"
    default = "required" if p["required"] else json.dumps(p["default"], default=str)
    bounds = " ".join(f"{k} {v}" for k, v in p["bounds"].items())
    return [p["name"], kind, unit, default, bounds, p["description"]]


def main() -> None:
    """Console entry point: no traceback for anything short of a bug (exit 3)."""
    try:
        app()
    except SystemExit:
        raise
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(130)
    except Exception as exc:
        if os.environ.get("TACTREE_DEBUG"):
            raise
        print(f"internal error: {type(exc).__name__}: {exc} (set TACTREE_DEBUG=1 for a traceback)", file=sys.stderr)
        sys.exit(EXIT_INTERNAL)
