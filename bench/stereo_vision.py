"""What the stereo pair near the gripper buys the programmed insertion (thesis §4.2.2: it "compensates for
grasp-induced misalignments"). The program a session writes (``place_connector`` of LU10 with ``vision``) runs with
vision, without, with the harness cell's fingertip-ToF search for the hung housing instead (``locate``, ch. 3), and
with both, on the connector-programming bench under two kinds of uncertainty:

* ``grasp``: the thesis cell's hand-hung branches (``branch_pose`` of ``task_specs/faults/thesis_cell.yaml``, σ 2 mm
  and 2°), fixtures where the cell file puts them: what the pair is for;
* ``thesis``: all of ``thesis_cell.yaml``, the holders' own registration error (σ 1 mm) included, which the pair
  does not see.

Per trial it also scores the pose estimate against the simulator's ground truth (here, and only here: the skill
never reads it), captured as the skill captures, once the branch is lifted.

    .venv/bin/python bench/stereo_vision.py [--trials 20] [--modes none,locate,vision,both] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

import tactree
from tactree.backend_factory import create_backend
from tactree.faults import FaultsBlock, SimFaults
from tactree.perception.stereo_pose import estimate_housing_pose, rotation_angle
from tactree.skills.connector_vision import nominal_grasp

ROOT = Path(__file__).resolve().parents[1]
FAULTS = ROOT / "task_specs" / "faults" / "thesis_cell.yaml"
PROGRAM = """tactree: 1
name: place-lu10
cell: hitl_connector_bench
tree:
  sequence:
    - skill: place_connector
      name: Place LU10 connector
      connector: LU10
      via: [[-0.60, -0.10, 0.315], [-0.41, -0.15, 0.074]]
      vision: {vision}
      locate: {locate}
"""
MODES = ("none", "locate", "vision", "both")
LIFTED = 6.0
"""Run time [s] by which the branch is picked and lifted, and not yet over its holder."""


def _faults(kind: str, cell) -> FaultsBlock:  # type: ignore[no-untyped-def]
    thesis = tactree.load_faults(FAULTS, cell)
    return thesis if kind == "thesis" else replace(thesis, faults=SimFaults(branch_pose=thesis.faults.branch_pose))  # type: ignore[union-attr]


def trial(folder: Path, seed: int, kind: str, mode: str) -> dict:
    vision, locate = mode in ("vision", "both"), mode in ("locate", "both")
    path = folder / f"place_{mode}.yaml"
    path.write_text(PROGRAM.format(vision=str(vision).lower(), locate=str(locate).lower()), encoding="utf-8")
    spec = tactree.load(path)
    conn = spec.cell.connector("LU10")
    world = create_backend("sim", spec, seed, _faults(kind, spec.cell))
    seen: dict = {}

    def lifted(b) -> None:  # type: ignore[no-untyped-def]
        if vision and "images" not in seen and b.clock.now() >= LIFTED:
            seen.update(images=b.stereo["left"].capture(), truth=b.truth.connector_in_tool("LU10", "left"))

    world.add_step_observer(lifted)
    run = tactree.run(spec, backend=world, seed=seed)
    out = {"seed": seed, "faults": kind, "mode": mode, "locked": run.status == "SUCCESS",  # the insertion proved latched
           "reason": run.failure.reason if run.failure else ""}
    if seen:
        pose = estimate_housing_pose(seen["images"], world.stereo["left"].cameras, conn.housing(), nominal_grasp(conn))
        position, rotation = seen["truth"]
        out.update(offset_true=(position - nominal_grasp(conn)[1]).tolist(), position_error=float(np.abs(pose.position - position).max()),
                   rotation_error=float(np.degrees(rotation_angle(pose.rotation, rotation))))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--modes", default=",".join(MODES), help="comma-separated, of " + ", ".join(MODES))
    ap.add_argument("--json", type=Path)
    a = ap.parse_args()
    modes = [m for m in MODES if m in a.modes.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ("grasp", "thesis"):
            for mode in modes:
                for seed in range(a.trials):
                    rows.append(trial(Path(tmp), seed, kind, mode))
                    r = rows[-1]
                    print(f"{kind} {mode} seed {seed}: {'locked' if r['locked'] else r['reason']}", flush=True)
    print("\n| uncertainty | aimed by | locked | in-hand offset (true, mean |x|, max) | pose error: position max, rotation mean / max |")
    print("|---|---|---|---|---|")
    for kind in ("grasp", "thesis"):
        for mode in modes:
            sel = [r for r in rows if r["faults"] == kind and r["mode"] == mode]
            cell = f"| {kind} | {mode} | {sum(r['locked'] for r in sel)}/{len(sel)} |"
            if mode in ("vision", "both"):
                off = np.array([r["offset_true"] for r in sel])
                cell += (f" {np.abs(off[:, 0]).mean() * 1e3:.2f} mm, {np.abs(off).max() * 1e3:.2f} mm |"
                         f" {max(r['position_error'] for r in sel) * 1e3:.2f} mm, {np.mean([r['rotation_error'] for r in sel]):.2f}° / "
                         f"{max(r['rotation_error'] for r in sel):.2f}° |")
            else:
                cell += " – | – |"
            print(cell)
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main()
