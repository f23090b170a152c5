"""Phase-HMM files: a trained :class:`~tactree.perception.phase_hmm.PhaseModel` with what it was trained on, as JSON.

A skill names such a file and loading checks that it fits: the observation dimension the hand's sensor gives, the
number of gains the skill assigns to its states, and that the matrices are an HMM at all. A file that does not fit
is refused with ``file:line:col: error: …`` pointing at the offending key.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import NoReturn

import numpy as np

from tactree.errors import SpecError
from tactree.perception.phase_hmm import PhaseModel, model_problems
from tactree.trees.diagnostics import Diagnostic, Diagnostics, Location

__all__ = ["PhaseModelFile", "save_phase_model", "load_phase_model", "FORMAT"]

FORMAT = "tactree.phase_hmm/1"
ARRAYS = ("startprob", "transmat", "means", "covars")


@dataclass(frozen=True)
class PhaseModelFile:
    """A phase model and its provenance."""

    model: PhaseModel
    device: str = ""
    """The hand or gripper it was trained for (``ar10``, ``gripper`` …)."""
    finger: str = ""
    observation: list[str] = field(default_factory=list)
    """The name of each observation feature (``fx``, ``fy``, ``fz``; ``taxel0`` …; ``sigma``, ``force``)."""
    notes: dict = field(default_factory=dict)
    """Anything else the trainer recorded (the data set, the cross-validation score)."""


def save_phase_model(path: Path, entry: PhaseModelFile) -> None:
    """Write ``entry`` to ``path`` (JSON, one key per line so errors point somewhere useful)."""
    body = {"format": FORMAT, "device": entry.device, "finger": entry.finger, "observation": entry.observation,
            **entry.model.to_dict(), "notes": entry.notes}
    path.write_text(json.dumps(body, indent=1) + "\n", encoding="utf-8")


def load_phase_model(path: Path, *, features: int | None = None, gains: int | None = None) -> PhaseModelFile:
    """Read a phase-model file; with ``features`` and ``gains``, also check the observation dimension and the
    state count against what the caller will feed and assign. Raises :class:`~tactree.errors.SpecError`."""
    top = Location(str(path), 1, 1)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        _refuse(top, "", "no such file" if isinstance(exc, FileNotFoundError) else f"cannot read: {exc.strerror}")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        _refuse(Location(str(path), exc.lineno, exc.colno), "", f"not JSON: {exc.msg}")
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        _refuse(_where(path, text, "format"), "format", f"not a phase-model file (format must be {FORMAT!r})")
    diags = Diagnostics()
    for key in ARRAYS:
        if key not in data:
            diags.error(top, key, "missing")
    diags.raise_if_any()
    try:
        arrays = {key: np.asarray(data[key], dtype=float) for key in ARRAYS}
    except (TypeError, ValueError) as exc:
        _refuse(top, "", f"the matrices must be nested lists of numbers of a regular shape: {exc}")
    for problem in model_problems(**arrays):
        key = next((k for k in ARRAYS if problem.startswith(k) or f" {k} " in problem), "covars")
        diags.error(_where(path, text, key), key, problem)
    diags.raise_if_any()
    model = PhaseModel(**arrays)
    if features is not None and model.n_features != features:
        diags.error(_where(path, text, "means"), "means",
                    f"the model observes {model.n_features} features, but the sensor gives {features}")
    if gains is not None and model.n_states != gains:
        diags.error(_where(path, text, "transmat"), "transmat", f"the model has {model.n_states} states, but {gains} gains are given")
    diags.raise_if_any()
    return PhaseModelFile(model, str(data.get("device", "")), str(data.get("finger", "")),
                          [str(x) for x in data.get("observation", [])], dict(data.get("notes", {})))


def _refuse(at: Location, key: str, message: str) -> NoReturn:
    raise SpecError([Diagnostic(at, key, message)])


def _where(path: Path, text: str, key: str) -> Location:
    """The line and column of ``"key":`` in a JSON text (1:1 when absent)."""
    match = re.search(rf'"{re.escape(key)}"\s*:', text)
    if match is None:
        return Location(str(path), 1, 1)
    line = text.count("\n", 0, match.start()) + 1
    return Location(str(path), line, match.start() - (text.rfind("\n", 0, match.start()) + 1) + 1)
