"""Load a spec file through every stage and return a validated :class:`Spec`.

All problems of all stages are reported together in one
:class:`~tactree.errors.SpecError`.
"""

from __future__ import annotations

from pathlib import Path

from tactree.errors import TactreeError
from tactree.registry import Registry, default_registry
from tactree.sim.cell_description import DEFAULT_CELL, Cell, load_cell
from tactree.trees.diagnostics import Diagnostics, did_you_mean
from tactree.trees.model import Spec
from tactree.trees.resolve import Document, inside_root, load_document, resolve_tree
from tactree.trees.validate import validate_tree

__all__ = ["load_spec", "shipped_cells"]


def shipped_cells() -> dict[str, Path]:
    """Cell files that ship with tactree, by name (``harness_3branch`` …)."""
    return {p.stem: p for p in sorted(DEFAULT_CELL.parent.glob("*.yaml"))}


def _cell_path(doc: Document, root: Path, diags: Diagnostics) -> Path | None:
    if doc.cell is None:
        return DEFAULT_CELL
    value = doc.cell.value
    if not isinstance(value, str) or not value:
        diags.error(doc.cell.loc, "cell", "`cell` must be a path to a cell file or the name of a shipped cell")
        return None
    shipped = shipped_cells()
    if "/" not in value and not value.endswith((".yaml", ".yml")):
        if value in shipped:
            return shipped[value]
        diags.error(doc.cell.loc, "cell", f"unknown shipped cell `{value}`" + did_you_mean(value, shipped))
        return None
    target = (doc.path.parent / value).resolve()
    if not inside_root(target, root):
        diags.error(doc.cell.loc, "cell", f"cell file `{value}` leaves the spec's folder {root}")
        return None
    if not target.is_file():
        diags.error(doc.cell.loc, "cell", f"cell file `{value}` not found (looked at {target})")
        return None
    return target


def load_spec(path: str | Path, registry: Registry | None = None) -> Spec:
    """Load, resolve and validate the spec at ``path``; raises :class:`~tactree.errors.SpecError`."""
    registry = registry or default_registry()
    diags = Diagnostics()
    spec_path = Path(path)
    root = spec_path.resolve().parent
    doc = load_document(spec_path, root, diags, shown_as=str(path))
    cell: Cell | None = None
    tree = None
    keys: set[str] = set()
    if doc is not None:
        cell_file = _cell_path(doc, root, diags)
        if cell_file is not None:
            cell = load_cell(cell_file, diags)
        tree = resolve_tree(doc, root, diags)
        if tree is not None:
            keys = validate_tree(tree, registry, cell, diags)
    diags.raise_if_any()
    if doc is None or tree is None or cell is None:
        raise TactreeError(f"{path}: the spec could not be loaded, but no error was recorded")
    return Spec(file=str(path), name=doc.name, tree=tree, cell=cell, faults=doc.faults, root_dir=root, blackboard_keys=keys)
