"""The reach-to-grasp synergy models of thesis ch. 7 on both simulated hands (§7.4), beside the thesis's orderings.

For each hand its data set is generated anew with the seed the shipped library was trained on
(``task_specs/synergies/<hand>.npz``), so the figures are on the training set, as the thesis's are:

* **final-pose RMSE** (Fig. 7.5): per grasp type, the RMSE over the joints between the last demonstrated and the last
  reconstructed posture, averaged over the type's five trials; per method and q the mean and spread over types;
* **per-time-step RMSE at q = 3** (Figs. 7.7–7.9): the blended and each local model's RMSE over time, averaged over
  trials, in 0.5 s bins, for the UB hand's types 14 and 25 and the AR10's moka funnel, jar lid and coffee spoon, with
  which HMM states dominate (how long each holds the largest smoothed weight);
* **executed grasps** (beyond the thesis): each type's planned trajectory (``plan_reach_to_grasp``'s) played on the
  hand in MuJoCo over the type's object, and the object's weight switched on: held or not, by physics; the
  demonstrations' mean trajectory is the reference;
* **training time** per local model (as recorded at training) and **planning time** per call;
* ``task_specs/reach_to_grasp_ar10.yaml`` with every method, by the tree's verdict and the ground truth;
* with ``--held-out``, every method retrained on four of each type's trials and tested on the fifth.

    .venv/bin/python bench/reach_to_grasp.py [--json OUT] [--hands ubhand ar10] [--held-out]   # ≈ 2 min (+ 6 held out)
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import tactree
from tactree.backend_factory import create_backend
from tactree.context import RunContext
from tactree.experiments.grasp_types import GRASP_TYPES
from tactree.experiments.reach_to_grasp_data import generate
from tactree.experiments.synergy_models import HIDDEN
from tactree.planners.local_synergy import LATENT_DIMS, METHODS, SynergyLibrary, fit_library
from tactree.planners.reach_to_grasp import LIBRARY_DIR, PlanReachToGraspParams, library, plan_reach_to_grasp
from tactree.sim.grasp_rig import build_grasp_rig, joint_ranges
from tactree.sim.hand_backend import HandBackend

SPECS = Path(__file__).resolve().parent.parent / "task_specs"

TRAJECTORY_GRASPS = {"ubhand": ("tripod", "quadpod"), "ar10": ("moka_funnel", "jar_lid", "coffee_spoon")}
"""The types whose trajectories the per-time-step figures follow: the UB hand's 14 and 25 (Fig. 7.7) and the AR10's
three of Fig. 7.9."""
BIN = 0.5
"""Width of a per-time-step figure's time bins [s]."""
PLAN_REPEATS = 5
"""Planning calls timed per grasp type and method."""


def rmse(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """RMSE over the last axis (the joints)."""
    return np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2, axis=-1))


def final_pose(lib: SynergyLibrary, data: np.ndarray) -> tuple[dict[str, dict[str, list[float]]], dict[str, dict[str, float]]]:
    """Per method and q: each type's final-pose RMSE averaged over its trials [rad], and the RMSE over every time step
    of every trial."""
    finals: dict[str, dict[str, list[float]]] = {}
    whole: dict[str, dict[str, float]] = {}
    for (method, q), model in lib.models.items():
        rebuilt = [[model.reconstruct(trial) for trial in grasp] for grasp in data]
        finals.setdefault(method, {})[f"q{q}"] = [float(np.mean([rmse(r[-1], t[-1]) for r, t in zip(rs, ts, strict=True)]))
                                                  for rs, ts in zip(rebuilt, data, strict=True)]
        whole.setdefault(method, {})[f"q{q}"] = float(np.sqrt(np.mean((np.asarray(rebuilt) - data) ** 2)))
    return finals, whole


def over_time(lib: SynergyLibrary, data: np.ndarray, grasps: tuple[str, ...]) -> dict[str, dict]:
    """For each named type: the blended and local RMSE over time at q = 3 in :data:`BIN` bins, and each state's share
    of the time it dominates."""
    out = {}
    bins = int(round(BIN * lib.rate))
    for name in grasps:
        trials = data[lib.grasps.index(name)]
        row: dict[str, object] = {}
        for method in ("pca_seg", "gplvm_seg"):
            model = lib.model(method, 3)  # type: ignore[arg-type]
            blended = np.mean([rmse(model.reconstruct(t), t) for t in trials], axis=0)
            local = np.mean([rmse(model.local(t), t) for t in trials], axis=0)
            weights = np.mean([model.weights(t) for t in trials], axis=0)
            row[method] = {"blended": _binned(blended, bins), "local": [_binned(x, bins) for x in local]}
        shares = np.bincount(weights.argmax(axis=1), minlength=len(model.codecs)) / len(weights)  # the HMM both share
        row["dominant"] = [round(float(x), 2) for x in shares]
        out[name] = row
    return out


def _binned(x: np.ndarray, bins: int) -> list[float]:
    """The means of ``x`` over consecutive spans of ``bins`` samples."""
    return [round(float(x[i:i + bins].mean()), 4) for i in range(0, len(x), bins)]


def executed(hand: str, lib: SynergyLibrary, data: np.ndarray) -> dict[str, dict[str, object]]:
    """Per method and q (and the demonstrations' mean), which types' planned trajectories hold their object."""
    types = {g.name: g for g in GRASP_TYPES[hand]}
    plans: dict[str, dict[str, np.ndarray]] = {"demonstrated": {g: data[i].mean(axis=0) for i, g in enumerate(lib.grasps)}}
    ctx = RunContext(HandBackend(tactree.load(SPECS / "reach_to_grasp_ar10.yaml").cell, seed=0))  # the spec's own cell
    timings: dict[str, list[float]] = {}
    for method in METHODS:
        for q in LATENT_DIMS:
            key = f"{method} q{q}"
            plans[key] = {}
            for g in lib.grasps:
                params = PlanReachToGraspParams(hand=hand, grasp=g, latent_dim=q, method=method)  # type: ignore[arg-type]
                for _ in range(PLAN_REPEATS):
                    started = time.perf_counter()
                    result = plan_reach_to_grasp(params, ctx)
                    timings.setdefault(key, []).append(time.perf_counter() - started)
                plans[key][g] = np.asarray(result["trajectory"])
    out: dict[str, dict[str, object]] = {}
    for key, by_grasp in plans.items():
        outcomes = {g: build_grasp_rig(hand, types[g].obj).execute(trajectory, lib.rate) for g, trajectory in by_grasp.items()}  # type: ignore[arg-type]
        out[key] = {"held": sorted(g for g, o in outcomes.items() if o.held), "n": len(outcomes),
                    "force": round(float(np.mean([o.force for o in outcomes.values()])), 2),
                    "drift_mm": round(float(np.median([o.drift_mm for o in outcomes.values()])), 2),
                    "pushed_mm": round(float(np.mean([o.pushed_mm for o in outcomes.values()])), 2),
                    "contact_at": {g: o.contact_at for g, o in outcomes.items()}}
    out["planning_ms"] = {key: {"median": round(float(np.median(t)) * 1e3, 2), "max": round(float(np.max(t)) * 1e3, 2), "calls": len(t)}
                          for key, t in timings.items()}
    return out


def in_the_tree(seeds: int = 3) -> dict[str, dict[str, object]]:
    """``task_specs/reach_to_grasp_ar10.yaml`` run with every method and q on the wearable AR10, ``seeds`` runs each
    (the can stands a little differently per seed): how many the tree calls SUCCESS, and how many the simulator's
    ground truth has the can lifted without slipping."""
    out = {}
    for method in METHODS:
        for q in LATENT_DIMS:
            verdicts, lifted = [], []
            for seed in range(seeds):
                spec = tactree.load(SPECS / "reach_to_grasp_ar10.yaml", overrides={"method": method, "q": str(q)})
                backend = create_backend("sim", spec, seed)
                verdicts.append(tactree.run(spec, backend, seed=seed, rate=100.0).status == "SUCCESS")
                truth = backend.truth.audit()["objects"]["coffee_can"]
                lifted.append(bool(truth["lifted"] and not truth["slipped"]))
            out[f"{method} q{q}"] = {"success": sum(verdicts), "lifted": sum(lifted), "runs": seeds}
    return out


def held_out(hand: str, data: np.ndarray, joints: tuple[str, ...], grasps: tuple[str, ...], rate: float) -> dict[str, dict[str, float]]:
    """Every method retrained on trials 1–4 of each type and tested on trial 5, which it never saw, the GP-LVMs with
    the shipped libraries' encoder size: the final-pose and the whole-trajectory RMSE on the held-out trials [rad]."""
    lib = fit_library(hand, joints, joint_ranges(hand), data[:, :-1], grasps, rate, gplvm={"hidden": HIDDEN[hand]})  # type: ignore[arg-type]
    out: dict[str, dict[str, float]] = {}
    for (method, q), model in lib.models.items():
        rebuilt = np.stack([model.reconstruct(grasp[-1]) for grasp in data])
        out[f"{method} q{q}"] = {"final": float(np.mean(rmse(rebuilt[:, -1], data[:, -1, -1]))),
                                 "trajectory": float(np.sqrt(np.mean((rebuilt - data[:, -1]) ** 2)))}
    return out


def training_seconds(lib: SynergyLibrary) -> dict[str, list[float]]:
    """Each GP-LVM's recorded training time [s], per model."""
    return {f"{m} q{q}": [round(float(c.info["seconds"]), 1) for c in model.codecs]
            for (m, q), model in lib.models.items() if m.startswith("gplvm")}


def main() -> None:
    """Run the figures for each hand and print them (``--json`` writes them all)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path)
    parser.add_argument("--hands", nargs="*", default=["ubhand", "ar10"])
    parser.add_argument("--held-out", action="store_true", help="also retrain every method on 4 of each type's 5 trials "
                        "and test it on the fifth (≈ 3 min per hand)")
    args = parser.parse_args()
    report: dict[str, dict] = {}
    for hand in args.hands:
        lib = library(LIBRARY_DIR / f"{hand}.npz")
        data = generate(hand, int(lib.info.get("seed", 0))).trajectories  # type: ignore[arg-type]
        started = time.perf_counter()
        finals, whole = final_pose(lib, data)
        report[hand] = {"grasps": list(lib.grasps), "final_pose": finals, "trajectory": whole, "over_time": over_time(lib, data, TRAJECTORY_GRASPS[hand]),
                        "executed": executed(hand, lib, data), "training_seconds": training_seconds(lib),
                        "state_samples": lib.info.get("state_samples")}
        print(f"\n## {hand}: {len(lib.grasps)} grasp types × {data.shape[1]} trials ({time.perf_counter() - started:.0f} s)")
        print("final-pose RMSE [rad], mean ± sd over types:")
        for method in METHODS:
            cells = [f"q{q} {np.mean(finals[method][f'q{q}']):.4f} ± {np.std(finals[method][f'q{q}']):.4f}" for q in LATENT_DIMS]
            print(f"  {method:10s} " + "   ".join(cells))
        print("whole-trajectory RMSE [rad], every time step of every trial:")
        for method in METHODS:
            print(f"  {method:10s} " + "   ".join(f"q{q} {whole[method][f'q{q}']:.4f}" for q in LATENT_DIMS))
        for name, row in report[hand]["over_time"].items():
            print(f"over time, {name}: dominant-state shares {row['dominant']}")
            for method in ("pca_seg", "gplvm_seg"):
                print(f"  {method:10s} blended {row[method]['blended']}")
                for n, local in enumerate(row[method]["local"]):
                    print(f"  {'':10s} local {n}  {local}")
        ex = report[hand]["executed"]
        print("executed: held / types, mean contact force [N], median drift under the weight [mm], mean push while "
              "closing [mm], first contact vs the demonstration's [s, mean |difference|]")
        reference = ex["demonstrated"]["contact_at"]
        for key, row in ex.items():
            if key != "planning_ms":
                lead = [abs(row["contact_at"][g] - reference[g]) for g in reference
                        if row["contact_at"].get(g) is not None and reference[g] is not None]
                print(f"  {key:14s} {len(row['held']):2d} / {row['n']}  {row['force']:6.2f}  {row['drift_mm']:7.2f}  "
                      f"{row['pushed_mm']:6.2f}  {np.mean(lead) if lead else float('nan'):.3f}")
        print("planning per call [ms]: " + ", ".join(f"{k} {v['median']:.1f} (max {v['max']:.1f})" for k, v in ex["planning_ms"].items()))
        secs = [s for v in report[hand]["training_seconds"].values() for s in v]
        print(f"training per GP-LVM: median {np.median(secs):.1f} s, max {max(secs):.1f} s")
        if args.held_out:
            generated = generate(hand, int(lib.info.get("seed", 0)))  # type: ignore[arg-type]
            report[hand]["held_out"] = rows = held_out(hand, generated.trajectories, generated.joints, generated.grasps, generated.rate)
            print("held out (trained on trials 1–4, tested on trial 5): final-pose / whole-trajectory RMSE [rad]")
            for key, row in rows.items():
                print(f"  {key:14s} {row['final']:.4f}  {row['trajectory']:.4f}")
    if "ar10" in args.hands:
        report["in_the_tree"] = runs = in_the_tree()
        print("\nreach_to_grasp_ar10.yaml per method (3 seeds): tree SUCCESS / can lifted without slipping (ground truth)")
        for key, row in runs.items():
            print(f"  {key:14s} {row['success']} / {row['runs']}   {row['lifted']} / {row['runs']}")
    if args.json:
        args.json.write_text(json.dumps(report, indent=1, default=float))


if __name__ == "__main__":
    main()
