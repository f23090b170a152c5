"""Train the shipped synergy libraries of thesis ch. 7: each hand's data set generated anew
(:mod:`~tactree.experiments.reach_to_grasp_data`) and every method fitted on it
(:func:`~tactree.planners.local_synergy.fit_library`).

``python -m tactree.experiments.synergy_models [HAND ...] [--out DIR] [--seed N]`` retrains them (about two and a
half minutes per hand on one core); by default into ``task_specs/synergies/``, where ``plan_reach_to_grasp`` finds them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tactree.experiments.reach_to_grasp_data import ReachToGraspSet, generate
from tactree.planners.local_synergy import SynergyLibrary, fit_library
from tactree.planners.reach_to_grasp import LIBRARY_DIR
from tactree.sim.grasp_rig import HAND_JOINTS, joint_ranges

__all__ = ["train", "main", "HIDDEN"]

HIDDEN = {"ar10": 16, "ubhand": 8}
"""Hidden units per tanh layer of each hand's GP-LVM encoders (Eq. 7.5), which the thesis does not give: the size
with the lowest whole-trajectory RMSE on held-out trials in ``bench/synergy_encoder_sweep.py`` (8, 16 or 32; the
AR10's 40 training demonstrations overfit a larger one)."""


def train(data: ReachToGraspSet, seed: int = 0) -> SynergyLibrary:
    """Every method at q = 2 and 3 fitted on ``data``, the GP-LVMs with the hand's :data:`HIDDEN` encoder."""
    return fit_library(data.hand, data.joints, joint_ranges(data.hand), data.trajectories, data.grasps, data.rate,  # type: ignore[arg-type]
                       seed=seed, gplvm={"hidden": HIDDEN[data.hand]})


def main(argv: list[str] | None = None) -> None:
    """The command line: retrain the named hands' libraries (default: both) into ``--out``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("hands", nargs="*", metavar="HAND", help=f"one of {', '.join(HAND_JOINTS)} (default: both)")
    parser.add_argument("--out", type=Path, default=LIBRARY_DIR)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    unknown = [h for h in args.hands if h not in HAND_JOINTS]
    if unknown:
        parser.error(f"no hand {', '.join(unknown)} (there are {', '.join(HAND_JOINTS)})")
    args.out.mkdir(parents=True, exist_ok=True)
    for hand in args.hands or list(HAND_JOINTS):
        library = train(generate(hand, args.seed), args.seed)
        path = args.out / f"{hand}.npz"
        library.save(path)
        print(f"{path}: {len(library.grasps)} grasp types, {len(library.models)} models, {path.stat().st_size / 1e6:.1f} MB")


if __name__ == "__main__":
    main()
