"""Force-aware programming by demonstration in the simulation (thesis §6.3.5, Figs. 6.9–6.11).

For each state count: ``tactree teach``'s pipeline records the demonstrations (the simulated teacher guiding the
Panda, a simulated operator setting the grip through the gripper's 3-state shared autonomy at 1.5 V), aligns them
and fits the HMM; then the spec it writes runs ``gmr_motion`` in the simulation on the demonstrated block and on the
thinner one. Reported against the aligned demonstrations, sample by sample in time: the path error (RMS and largest
distance of the tool-centre point from the demonstrations' mean), the grip error while the block is carried (RMS of
f_G against the demonstrations' mean), the grip and the gripper's closure while carrying on each block, and where
each block was put down (ground truth, for the bench only).

    .venv/bin/python bench/pbd.py [--demos 5] [--states 12 20 30] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from tactree.api import load, run
from tactree.backend_factory import create_backend
from tactree.cell import load_cell
from tactree.diagnostics import Diagnostics
from tactree.experiments.teaching import teach, write_lesson
from tactree.planners.hmm_gmr import align_demonstrations
from tactree.sim.panda import PLACE_AT

CELL = Path(__file__).resolve().parent.parent / "task_specs" / "cells" / "panda_block.yaml"
RATE = 100.0
CARRY_HEIGHT = 0.05
"""The block counts as carried while the tool-centre point is this high over the table with the grip on [m]."""


class Sampler:
    """Keeps the tool-centre point, the grip and the gripper's closure at every frame."""

    wants_samples = False

    def __init__(self, backend) -> None:
        self.backend = backend
        self.rows: list[list[float]] = []

    def start(self, tree) -> None:
        pass

    def frame(self, frame) -> None:
        arm = self.backend.velocity_arms["panda"]
        hand = self.backend.hands["hand"]
        grip = float(np.linalg.norm(hand.tactile()[0]))
        self.rows.append([*arm.position(), grip, float(hand.rig.closure().mean())])

    def finish(self, result) -> None:
        pass


def reproduce(spec: Path, workpiece: str) -> dict:
    """Run the written spec on a copy of its cell holding ``workpiece``."""
    cell, variant = spec.parent / "cell.yaml", spec.parent / f"cell_{workpiece}.yaml"
    variant.write_text(cell.read_text(encoding="utf-8").replace("workpiece: block", f"workpiece: {workpiece}"), encoding="utf-8")
    spec_variant = spec.parent / f"reproduce_{workpiece}.yaml"
    spec_variant.write_text(spec.read_text(encoding="utf-8").replace("cell: cell.yaml", f"cell: {variant.name}"), encoding="utf-8")
    loaded = load(spec_variant)
    backend = create_backend("sim", loaded, 0)
    sampler = Sampler(backend)
    result = run(loaded, backend, rate=RATE, observers=[sampler])
    block, _ = backend.velocity_arms["panda"].rig.block_pose()
    return {"status": str(result.status), "rows": np.array(sampler.rows), "block": block}


def figures(trace: np.ndarray, mean: np.ndarray) -> dict[str, float]:
    n = min(len(trace), len(mean))
    path = np.linalg.norm(trace[:n, :3] - mean[:n, :3], axis=1)
    carried = (mean[:n, 7] > 0.3) & (mean[:n, 2] > CARRY_HEIGHT)
    grip = trace[:n, 3]
    return {"path_rms_mm": 1000 * float(np.sqrt(np.mean(path**2))), "path_max_mm": 1000 * float(path.max()),
            "grip_rms_V": float(np.sqrt(np.mean((grip[carried] - mean[:n, 7][carried]) ** 2))),
            "grip_carry_V": float(np.median(grip[carried])), "closure_carry": float(np.median(trace[:n, 4][carried]))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--demos", type=int, default=5)
    parser.add_argument("--states", type=int, nargs="+", default=[12, 20, 30])
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    diags = Diagnostics()
    cell = load_cell(CELL, diags)
    diags.raise_if_any()
    rows = []
    for states in args.states:
        t0 = time.perf_counter()
        lesson = teach(cell, args.demos, states)
        good = [d.samples for d in lesson.demonstrations if d.ok]
        aligned = np.array(align_demonstrations(good))
        mean = aligned.mean(axis=0)
        spread = np.sqrt(np.mean(np.linalg.norm(aligned[:, :, :3] - mean[None, :, :3], axis=2) ** 2))
        demo_grip = float(np.median(mean[(mean[:, 7] > 0.3) & (mean[:, 2] > CARRY_HEIGHT), 7]))
        with tempfile.TemporaryDirectory() as tmp:
            _, _, spec = write_lesson(lesson, cell, Path(tmp))
            runs = {w: reproduce(spec, w) for w in ("block", "thin_block")}
        row = {"states": states, "demos_ok": len(good), "demos": args.demos, "demo_spread_mm": 1000 * float(spread),
               "demo_grip_carry_V": demo_grip, "seconds": time.perf_counter() - t0}
        for w, r in runs.items():
            f = figures(r["rows"], mean)
            row[w] = {"status": r["status"], "placed_error_mm": 1000 * float(np.linalg.norm(r["block"][:2] - PLACE_AT)), **f}
        rows.append(row)
        print(json.dumps(row))
    print("\n| states | demos | demo spread | block: status, placed | path RMS / max | grip carry (demos) | grip RMS | "
          "thin block: status, placed | grip carry | closure big → thin |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        b, t = r["block"], r["thin_block"]
        print(f"| {r['states']} | {r['demos_ok']}/{r['demos']} | {r['demo_spread_mm']:.1f} mm | {b['status']}, {b['placed_error_mm']:.1f} mm | "
              f"{b['path_rms_mm']:.1f} / {b['path_max_mm']:.1f} mm | {b['grip_carry_V']:.2f} V ({r['demo_grip_carry_V']:.2f}) | "
              f"{b['grip_rms_V']:.2f} V | {t['status']}, {t['placed_error_mm']:.1f} mm | {t['grip_carry_V']:.2f} V | "
              f"{b['closure_carry']:.3f} → {t['closure_carry']:.3f} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
