"""The ``tactree`` command line: validate, render, run, bench, bench-merge, view, replay, blame, plot, skills.

Exit codes: 0 success (a valid spec, a tree that ended in SUCCESS), 1 a tree
that ended in FAILURE, 2 a user error (invalid spec, missing file, unknown
backend), printed as ``FILE:LINE:COL: error: …`` lines on stderr with no
traceback. Set ``TACTREE_DEBUG=1`` to see tracebacks of internal errors.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from tactree.errors import BackendError, SpecError, TactreeError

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
RUNS_DIR = Path("runs")
"""Where run logs go by default (relative to the working directory)."""


def _report(exc: TactreeError) -> None:
    if isinstance(exc, SpecError):
        for diag in exc.diagnostics:
            print(diag.format(), file=sys.stderr)
        n = len(exc.diagnostics)
        print(f"{n} error{'s' if n != 1 else ''}", file=sys.stderr)
    else:
        print(f"error: {exc}", file=sys.stderr)


@dataclass
class _World:
    spec: Any
    backend: Any


def _world(spec: Path, backend: str, seed: int | None, faults: Path | None, video: Path | None, camera: str, viewer: bool,
           overrides: dict[str, str]) -> _World:
    """Load the spec (``overrides`` replacing its vars) and build its backend with the run options that act on the
    world (faults, video, viewer)."""
    import tactree
    from tactree.backends import create_backend

    loaded = tactree.load(spec, overrides=overrides)
    block = tactree.load_faults(faults) if faults is not None else None
    if (video is not None or viewer) and backend != "sim":
        raise BackendError(f"--video and --viewer need the `sim` backend, not `{backend}`")
    world = create_backend(backend, loaded, seed, block)
    try:
        if video is not None:
            from tactree.sim.backend import record_video

            record_video(world, video, camera)  # type: ignore[arg-type]
        if viewer:
            from tactree.sim.interactive import open_viewer

            open_viewer(world)  # type: ignore[arg-type]
    except BaseException:
        world.close()
        raise
    return _World(loaded, world)


VarOption = Annotated[list[str] | None, typer.Option("--var", help="replace a value of the spec's `vars:` (NAME=VALUE, repeatable)")]


def _overrides(items: list[str] | None) -> dict[str, str]:
    """The ``--var NAME=VALUE`` options as a mapping; a malformed one exits 2."""
    from tactree.trees.loader import parse_var

    return dict(_guarded(lambda: [parse_var(item) for item in items or []]))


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
            out.print(f"ok: {spec} ({loaded.name}: {len(loaded.tree.walk())} nodes, cell {loaded.cell.name})", markup=False)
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
    out.print(f"wrote {output}", markup=False)


def default_log_path(spec: Path, seed: int | None) -> Path:
    """Where a run's log goes unless ``--log`` says otherwise: ``runs/<spec>-<date>-<time>[-s<seed>].mcap``."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    suffix = f"-s{seed}" if seed is not None else ""
    path = RUNS_DIR / f"{spec.stem}-{stamp}{suffix}.mcap"
    n = 1
    while path.exists():
        n += 1
        path = RUNS_DIR / f"{spec.stem}-{stamp}{suffix}-{n}.mcap"
    return path


def _open_page(url: str) -> None:
    import webbrowser

    if not webbrowser.open(url):
        err.print(f"no web browser to open; go to {url}")


def _serve(server: Any, what: str, open_browser: bool = False) -> None:
    """Serve until Ctrl-C (opening the page in the default browser if asked)."""
    out.print(f"viewer: {server.url}  ({what}; Ctrl-C to stop)", markup=False)
    if open_browser:
        _open_page(server.url)
    try:
        server.httpd.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.httpd.server_close()


def _viewer(host: str, port: int) -> Any:
    from tactree.trees.viewer.server import ViewerServer

    server = _guarded(lambda: ViewerServer(host, port))
    if not server.loopback:
        err.print(f"warning: the viewer listens on {host}, reachable from other machines")
    return server


@app.command()
def run(
    spec: Annotated[Path, typer.Argument(help="spec file")],
    backend: Annotated[str, typer.Option("--backend", "-b", help="dryrun | sim | ros2")] = "",
    seed: Annotated[int | None, typer.Option("--seed", help="seed of the run's random draws")] = None,
    json_out: Annotated[Path | None, typer.Option("--json", help="write the result as JSON here")] = None,
    rate: Annotated[float, typer.Option("--rate", help="tick rate [Hz]", min=0.1, max=10000)] = 50.0,
    max_time: Annotated[float | None, typer.Option("--max-time", help="stop after this much run time [s]", min=0.0)] = None,
    log: Annotated[Path | None, typer.Option("--log", help="write the run log (MCAP) here [default: runs/SPEC-DATE-TIME.mcap]")] = None,
    no_log: Annotated[bool, typer.Option("--no-log", help="write no run log")] = False,
    live: Annotated[bool, typer.Option("--live", help="show the tree updating in the terminal")] = False,
    view: Annotated[bool, typer.Option("--view", help="serve the live run in the web viewer (stays up after the run until Ctrl-C)")] = False,
    host: Annotated[str, typer.Option("--host", help="viewer address (other than loopback only when asked)")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="viewer port (0: any free one)", min=0, max=65535)] = 8765,
    pace: Annotated[float | None, typer.Option("--pace", help="run a simulation at this multiple of real time [default: 1 with --view, else as fast as possible]", min=0.001)] = None,
    open_browser: Annotated[bool, typer.Option("--open", help="open the viewer in the default web browser")] = False,
    sensor_rate: Annotated[float, typer.Option("--sensor-rate", help="log the sensors this often [Hz] (at most once a tick)", min=0.01)] = 50.0,
    faults: Annotated[Path | None, typer.Option("--faults", help="YAML file of faults/uncertainty (replaces the spec's `faults:`)")] = None,
    video: Annotated[Path | None, typer.Option("--video", help="record the simulated run to this MP4 file (headless)")] = None,
    video_camera: Annotated[str, typer.Option("--video-camera", help="overview (fixed) | follow (looks at the routing arm) | depth (the board camera)")] = "overview",
    viewer: Annotated[bool, typer.Option("--viewer", help="open MuJoCo's interactive viewer (needs a display)")] = False,
    var: VarOption = None,
) -> None:
    """Run a spec to its end; exit 0 on SUCCESS, 1 on FAILURE, 2 on an invalid spec."""
    import tactree
    from tactree.backends import DEFAULT_BACKEND
    from tactree.trees.liveterm import TerminalView
    from tactree.trees.viewer.live import LiveRun

    chosen = backend or DEFAULT_BACKEND
    log_path = None if no_log else (log or default_log_path(spec, seed))
    observers: list[Any] = []
    server = None
    if live:
        observers.append(TerminalView(err))
    if view:
        server = _viewer(host, port)
        feed = LiveRun(str(spec))
        server.add_live(feed, f"{spec} (live)")
        observers.append(feed)
        server.start()
        out.print(f"viewer: {server.url}")
        if open_browser:
            _open_page(server.url)
    overrides = _overrides(var)
    world = _guarded(lambda: _world(spec, chosen, seed, faults, video, video_camera, viewer, overrides))
    result = _guarded(lambda: tactree.run(world.spec, backend=world.backend, seed=seed, rate=rate, max_time=max_time, log=log_path,
                                          observers=observers, pace=pace if pace is not None else (1.0 if view or viewer else None),
                                          sensor_rate=sensor_rate))
    data = {"spec": str(spec), "backend": chosen, "log": str(log_path) if log_path else None, **result.to_json()}
    if json_out is not None:
        _write_json(json_out, data)
    colour = "green" if result.status == "SUCCESS" else "red"
    line = Text(result.status, style=f"bold {colour}")
    line.append(f" {spec} on {chosen}: {result.ticks} ticks, {result.sim_time:.2f} s run time, {result.wall_time:.2f} s wall")
    out.print(line)
    if result.failure is not None:
        out.print(result.failure.format(), markup=False)
    for warning in [*result.warnings, *getattr(world.backend, "warnings", [])]:
        err.print(f"warning: {warning}", markup=False)
    if log_path is not None:
        out.print(f"log: {log_path}", markup=False)
    if video is not None:
        out.print(f"video: {video}", markup=False)
    if server is not None:
        server.httpd.shutdown()
        _serve(server, "the run is over")
    raise typer.Exit(EXIT_OK if result.status == "SUCCESS" else EXIT_FAILURE)


@app.command()
def bench(
    spec: Annotated[Path, typer.Argument(help="spec file")],
    trials: Annotated[int, typer.Option("--trials", "-n", help="how many trials (seeds SEED … SEED + N − 1)")],
    seed: Annotated[int, typer.Option("--seed", help="seed of the first trial")] = 0,
    workers: Annotated[int | None, typer.Option("--workers", "-w", help="trials at once [default: every CPU]")] = None,
    address: Annotated[str | None, typer.Option("--address", help="join this Ray cluster instead of starting a local Ray")] = None,
    faults: Annotated[Path | None, typer.Option("--faults", help="YAML file of faults/uncertainty (replaces the spec's `faults:`)")] = None,
    ablate: Annotated[str | None, typer.Option("--ablate", help="run without part of the tree: `recovery` (every `recovery: true` node)")] = None,
    backend: Annotated[str, typer.Option("--backend", "-b", help="sim | dryrun")] = "sim",
    out_dir: Annotated[Path | None, typer.Option("--out-dir", help="folder for the trials' logs [default: runs/SPEC-bench-DATE-TIME]")] = None,
    json_out: Annotated[Path | None, typer.Option("--json", help="write the campaign's statistics as JSON here")] = None,
    rate: Annotated[float, typer.Option("--rate", help="every trial's tick rate [Hz]", min=0.1, max=10000)] = 50.0,
    var: VarOption = None,
) -> None:
    """Run a campaign of randomized trials through Ray; exit 0 once it ran, whatever its success rate."""
    from tactree.trees.campaign import default_out_dir, run_campaign

    if ablate not in (None, "recovery"):
        print(f"error: --ablate takes `recovery`, not `{ablate}`", file=sys.stderr)
        raise typer.Exit(EXIT_USER_ERROR)
    target = out_dir or default_out_dir(spec, RUNS_DIR)
    overrides = _overrides(var)
    result = _guarded(lambda: run_campaign(spec, trials, seed=seed, workers=workers, address=address, faults=faults,
                                           ablate=ablate == "recovery", backend=backend, out_dir=target, overrides=overrides,
                                           rate=rate))
    out.print(result.summary())
    if json_out is not None:
        _write_json(json_out, result.to_json())


@app.command("bench-merge")
def bench_merge(
    campaigns: Annotated[list[Path], typer.Argument(help="`tactree bench --json` files of one spec, backend and ablation, no seed twice")],
    json_out: Annotated[Path | None, typer.Option("--json", help="write the combined statistics as JSON here")] = None,
) -> None:
    """Add up campaigns run in slices or on several machines: the same table and JSON as one `tactree bench`."""
    from tactree.trees.campaign_merge import merge_campaigns

    result = _guarded(lambda: merge_campaigns(campaigns))
    out.print(result.summary())
    if json_out is not None:
        _write_json(json_out, result.to_json())


def _write_json(path: Path, data: Any) -> None:
    """Write a command's ``--json`` file; a path that cannot be written exits 2."""
    try:
        path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    except OSError as exc:
        print(f"error: cannot write {path}: {exc}", file=sys.stderr)
        raise typer.Exit(EXIT_USER_ERROR) from None


def _read(log: Path) -> Any:
    from tactree.trees.logread import read_log

    record = _guarded(lambda: read_log(log))
    if record.warning:
        err.print(f"warning: {record.warning}", markup=False)
    return record


@app.command()
def view(
    logs: Annotated[list[Path], typer.Argument(help="run logs (.mcap), or folders of them")],
    host: Annotated[str, typer.Option("--host", help="address to listen on (other than loopback only when asked)")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="port (0: any free one)", min=0, max=65535)] = 8765,
    open_browser: Annotated[bool, typer.Option("--open", help="open the viewer in the default web browser")] = False,
) -> None:
    """Serve the web viewer for recorded runs; a log that cannot be read shows as an error page."""
    files = [f for p in logs for f in (sorted(p.glob("*.mcap")) if p.is_dir() else [p])]
    if not files:
        print(f"error: no run logs (*.mcap) in {', '.join(map(str, logs))}", file=sys.stderr)
        raise typer.Exit(EXIT_USER_ERROR)
    server = _viewer(host, port)
    bad = 0
    for f in files:
        entry = server.add_log(f)
        if entry.error:
            err.print(f"error: {entry.error}", markup=False)
            bad += 1
    if bad == len(files):
        server.close()
        raise typer.Exit(EXIT_USER_ERROR)
    _serve(server, f"{len(files)} run log{'s' if len(files) != 1 else ''}", open_browser)


@app.command()
def replay(
    log: Annotated[Path, typer.Argument(help="run log (.mcap)")],
    host: Annotated[str, typer.Option("--host", help="address to listen on (other than loopback only when asked)")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="port (0: any free one)", min=0, max=65535)] = 8765,
    open_browser: Annotated[bool, typer.Option("--open", help="open the viewer in the default web browser")] = False,
) -> None:
    """Open a recorded run in the web viewer, with a timeline to scrub through it."""
    record = _read(log)
    server = _viewer(host, port)
    server.add_record(record)
    _serve(server, f"replaying {log}", open_browser)


@app.command("blame")
def blame_cmd(
    log: Annotated[Path, typer.Argument(help="run log (.mcap)")],
    seconds: Annotated[float, typer.Option("--seconds", "-n", help="how much of the watched signals to show [s]", min=0.0)] = 2.0,
    as_json: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
) -> None:
    """Why a logged run failed: the chain root → node, the reason, guard values, and the signals the guard watched."""
    from tactree.trees.logblame import blame_log

    found = blame_log(_read(log), seconds)
    if as_json:
        print(json.dumps(found.to_json(), indent=2, default=str))
    else:
        out.print(found.format(), markup=False)


@app.command()
def plot(
    log: Annotated[Path, typer.Argument(help="run log (.mcap)")],
    signal: Annotated[list[str] | None, typer.Option("--signal", "-s", help="signal to plot (repeat for more panels)")] = None,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="figure file (.png, .svg, .pdf)")] = None,
    list_signals: Annotated[bool, typer.Option("--list", help="list the log's signals and exit")] = False,
    shade: Annotated[bool, typer.Option("--shade/--no-shade", help="shade the active node along the time axis")] = True,
    shade_by: Annotated[str | None, typer.Option("--shade-by", help="shade by the values of this discrete signal instead (e.g. an HMM state)")] = None,
) -> None:
    """Plot logged signals over run time, with the active node of the tree shaded behind them."""
    from tactree.trees.plot import plot_signals

    record = _read(log)
    if list_signals:
        for name in record.signal_names():
            print(name)
        return
    if output is None:
        print("error: give -o FIGURE.png (or --list)", file=sys.stderr)
        raise typer.Exit(EXIT_USER_ERROR)
    _guarded(lambda: plot_signals(record, list(signal or []), output, shade=shade, shade_by=shade_by))
    out.print(f"wrote {output}", markup=False)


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
