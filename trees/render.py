"""Static pictures of a spec's tree: unicode text, Graphviz DOT, SVG and PNG.

Each node shows its kind, its name, its key params (as written in the spec),
its decorators (a ``recovery`` tag among them, with a bold orange border in
DOT) and its guards; expanded subtrees and includes are labelled with where
they came from. SVG and PNG are drawn by Graphviz's ``dot``.
"""

from __future__ import annotations

import html
import shutil
import subprocess
from pathlib import Path
from typing import Any

from tactree.errors import TactreeError
from tactree.trees.model import LEAVES, GuardSpec, NodeSpec, Spec

__all__ = ["KIND_STYLE", "STATUS_STYLE", "RECOVERY_BORDER", "render_text", "render_dot", "render_file", "graphviz", "node_summary"]

KIND_STYLE: dict[str, tuple[str, str, str]] = {
    "sequence": ("→", "box", "#dbe9f6"),
    "selector": ("?", "box", "#fde9c8"),
    "parallel": ("⇉", "box", "#e4dcf3"),
    "skill": ("⚙", "box", "#dff2df"),
    "condition": ("◇", "ellipse", "#fff7c2"),
    "planner": ("✎", "box", "#f6dde8"),
}
"""Per node kind: symbol, Graphviz shape and fill colour (shared with the viewers)."""

STATUS_STYLE: dict[str, str] = {
    "SUCCESS": "#2e9d4f",
    "FAILURE": "#d1342f",
    "RUNNING": "#e8a317",
    "INVALID": "#9aa0a6",
}
"""Per py_trees status: the colour the live views and plots mark a node with."""

RECOVERY_BORDER = "#b35900"
"""The border colour of a ``recovery: true`` node in drawings."""

_MAX_VALUE = 40


def _short(value: Any) -> str:
    text = str(value).replace("'", "")
    return text if len(text) <= _MAX_VALUE else text[: _MAX_VALUE - 1] + "…"


def _guards(kind: str, guards: list[GuardSpec] | None) -> str:
    if not guards:
        return ""
    items = []
    for g in guards:
        params = g.params.plain() if g.params is not None else {}
        args = ", ".join(f"{k}={_short(v)}" for k, v in params.items())
        items.append(f"{g.name}({args})" if args else g.name)
    return f"{kind}: " + ", ".join(items)


def node_summary(node: NodeSpec) -> tuple[str, list[str]]:
    """The node's headline and its detail lines (params, decorators, guards, origin)."""
    symbol = KIND_STYLE[node.kind][0]
    if node.kind in LEAVES:
        what = f"{node.kind} {node.target}" + (f" ({node.operation})" if node.operation else "")
    elif node.kind == "parallel":
        what = f"parallel policy={node.policy}"
    else:
        what = f"{node.kind}" + ("" if node.memory else " reactive")
    head = f"{symbol} {node.name}  [{what}]" if node.name else f"{symbol} {what}"
    details = []
    if node.params is not None and node.params.value:
        details.append(" ".join(f"{k}={_short(v)}" for k, v in node.params.plain().items()))
    if node.out:
        details.append(f"out → ${node.out}")
    decorators = ["recovery"] if node.recovery else []
    if node.timeout is not None:
        decorators.append(f"timeout {node.timeout:g} s")
    if node.retry:
        decorators.append(f"retry ×{node.retry}")
    if node.repeat is not None:
        decorators.append(f"repeat ×{node.repeat}")
    if node.invert:
        decorators.append("invert")
    if decorators:
        details.append(" · ".join(decorators))
    details.extend(filter(None, (_guards(k, getattr(node, k)) for k in ("pre", "hold", "post"))))
    if node.origin:
        details.append(f"⟦{node.origin}⟧")
    return head, details


def render_text(spec: Spec) -> str:
    """The tree as indented unicode text."""
    lines = [f"{spec.name}  ({spec.file}, cell {spec.cell.name})"]

    def walk(node: NodeSpec, prefix: str, last: bool, top: bool) -> None:
        head, details = node_summary(node)
        branch = "" if top else ("└── " if last else "├── ")
        lines.append(prefix + branch + head)
        child_prefix = prefix if top else prefix + ("    " if last else "│   ")
        pad = child_prefix + ("│ " if node.children else "  ")
        for d in details:
            lines.append(pad + "  " + d)
        for i, child in enumerate(node.children):
            walk(child, child_prefix, i == len(node.children) - 1, False)

    walk(spec.tree, "", True, True)
    return "\n".join(lines) + "\n"


def render_dot(spec: Spec) -> str:
    """The tree as a Graphviz digraph, top to bottom; node ``n<i>`` is the i-th node depth first
    (the ids the run log and the viewer use, and the ``id`` of its group in the SVG)."""
    out = [
        "digraph tactree {",
        '  graph [rankdir=TB, fontname="DejaVu Sans", labelloc=t, label=<' + html.escape(f"{spec.name} — cell {spec.cell.name}") + ">];",
        '  node [fontname="DejaVu Sans", fontsize=10, style="rounded,filled", penwidth=1.2];',
        "  edge [arrowsize=0.6];",
    ]
    counter = iter(range(1_000_000))

    def walk(node: NodeSpec) -> str:
        ident = f"n{next(counter)}"
        _, shape, fill = KIND_STYLE[node.kind]
        head, details = node_summary(node)
        rows = [f"<b>{html.escape(head)}</b>"] + [f'<font point-size="8">{html.escape(d)}</font>' for d in details]
        label = "<br/>".join(rows)
        style = ' style="rounded,filled,dashed"' if node.origin else ""
        if node.recovery:
            style += f', color="{RECOVERY_BORDER}", penwidth=2.4'
        out.append(f'  {ident} [id="{ident}", shape={shape}, fillcolor="{fill}"{style}, label=<{label}>];')
        for child in node.children:
            out.append(f"  {ident} -> {walk(child)};")
        return ident

    walk(spec.tree)
    out.append("}")
    return "\n".join(out) + "\n"


def _write(target: Path, text: str) -> None:
    try:
        target.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise TactreeError(f"{target}: cannot write: {exc.strerror or exc}") from exc


def graphviz(dot: str, fmt: str) -> bytes:
    """Lay out and draw DOT source with Graphviz's ``dot`` as ``fmt`` (``svg``, ``png``)."""
    exe = shutil.which("dot")
    if exe is None:
        raise TactreeError(f"drawing {fmt} needs Graphviz's `dot` (apt-get install graphviz); .txt and .dot need nothing")
    proc = subprocess.run([exe, f"-T{fmt}"], input=dot.encode(), capture_output=True, check=False, timeout=120)
    if proc.returncode != 0:
        raise TactreeError(f"graphviz failed: {proc.stderr.decode(errors='replace').strip()}")
    return proc.stdout


def render_file(spec: Spec, target: Path) -> None:
    """Write ``target``; its suffix (``.txt``, ``.dot``, ``.svg``, ``.png``) picks the format."""
    suffix = target.suffix.lower()
    if suffix == ".txt":
        _write(target, render_text(spec))
        return
    if suffix == ".dot":
        _write(target, render_dot(spec))
        return
    if suffix not in (".svg", ".png"):
        raise TactreeError(f"{target}: unknown output format `{suffix or '(none)'}`; use .txt, .dot, .svg or .png")
    try:
        data = graphviz(render_dot(spec), suffix[1:])
    except TactreeError as exc:
        raise TactreeError(f"{target}: {exc}") from None
    try:
        target.write_bytes(data)
    except OSError as exc:
        raise TactreeError(f"{target}: cannot write: {exc.strerror or exc}") from exc
