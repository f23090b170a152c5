"""The GP-LVM encoder's size for each hand's synergy library (thesis ch. 7), chosen by a measured sweep: GP-LVM_SEG
at q = 3 retrained on four of each type's five trials with 8, 16 and 32 hidden units per tanh layer, and tested on
the fifth trial, which it never saw. The thesis gives no size; the shipped libraries take the one with the lowest
whole-trajectory RMSE on the unseen trials (``tactree.experiments.synergy_models.HIDDEN``).

    .venv/bin/python bench/synergy_encoder_sweep.py [--hands ar10 ubhand] [--sizes 8 16 32]   # ≈ 4 + 6 min, one core
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from tactree.experiments.reach_to_grasp_data import generate
from tactree.planners.local_synergy import fit_library
from tactree.sim.grasp_rig import joint_ranges


def main() -> None:
    """Print, per hand and encoder size, the training and the held-out RMSE and the training time."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hands", nargs="*", default=["ar10", "ubhand"])
    parser.add_argument("--sizes", nargs="*", type=int, default=[8, 16, 32])
    args = parser.parse_args()
    for hand in args.hands:
        data = generate(hand, 0)
        train, test = data.trajectories[:, :-1], data.trajectories[:, -1]
        print(f"{hand}: hidden units | training RMSE | held-out final pose | held-out whole trajectory [rad] | s per model")
        for size in args.sizes:
            started = time.perf_counter()
            lib = fit_library(hand, data.joints, joint_ranges(hand), train, data.grasps, data.rate, methods=("gplvm_seg",),  # type: ignore[arg-type]
                              latent_dims=(3,), gplvm={"hidden": size})
            seconds = (time.perf_counter() - started) / len(lib.model("gplvm_seg", 3).codecs)
            model = lib.model("gplvm_seg", 3)
            fitted = np.stack([[model.reconstruct(t) for t in grasp] for grasp in train])
            unseen = np.stack([model.reconstruct(t) for t in test])
            final = np.mean(np.sqrt(np.mean((unseen[:, -1] - test[:, -1]) ** 2, axis=-1)))
            print(f"  {size:3d}  {np.sqrt(np.mean((fitted - train) ** 2)):.4f}  {final:.4f}  "
                  f"{np.sqrt(np.mean((unseen - test) ** 2)):.4f}  {seconds:.0f}")


if __name__ == "__main__":
    main()
