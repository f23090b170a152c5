"""The recipe tasks of thesis §5.4 / §5.5.7 (Fig. 5.15a–b) and §6.3.4 (Fig. 6.8b) in the simulation: the wearable
AR10 in the kitchen cell, 10 simulated operators, each levels LOW / MEDIUM / HIGH judged by the operator from one
vibration motor.

* ``task_specs/recipe_ar10.yaml``, 3-state shared autonomy against the constant gain: the grips held at each level
  (normalised by each operator's largest, as the thesis did), a Friedman test over the levels per controller
  (blocks: operator × the level's first or second occurrence, 20 blocks, as the thesis's χ²(2) ≤ 40 allows) with
  Bonferroni-corrected Wilcoxon post-hoc tests, and the failures per object from the tree and the ground truth.
* ``task_specs/recipe_vf6_ar10.yaml`` with the six-state velocity–force shared autonomy: a one-way ANOVA of the grip
  over the levels (20 grips per level) and the failures (a slip, or a grip over 3.5 N), at the gain design's
  k_max = 4, the constant gain, and shared autonomy at k_max = 1.5.

    .venv/bin/python bench/recipe.py [--subjects 10] [--workers 2] [--json OUT]      # ≈ 3 min on 2 cores
"""

from __future__ import annotations

import argparse
import collections
import itertools
import json
import time
from pathlib import Path

import numpy as np
from scipy import stats

from tactree.campaigns.run import run_campaign

SPECS = Path(__file__).resolve().parent.parent / "task_specs"
LEVELS = ("LOW", "MEDIUM", "HIGH")
RECIPE = ("Grip the lid HIGH", "Grip the ball LOW", "Grip the bottle MEDIUM", "Grip the bottle HIGH", "Grip the glass LOW",
          "Grip the glass to deliver MEDIUM")
"""The §5.4 recipe's six grasps (their node names), in order."""
VF6 = ("Grip the lid HIGH", "Grip the lid to carry MEDIUM", "Grip the ball LOW", "Grip the bottle MEDIUM", "Grip the bottle HIGH",
       "Grip the glass LOW")
"""The §6.3.4 sequence's six grasps."""
VF6_LOW_K_MAX = "1.5"
"""A free-motion gain under the gain design's 4, at which the §6.3.4 sequence's first closing on the rigid lid stays
under 3.5 N (the lever the figures name)."""


def grips(trial, plan: tuple[str, ...]) -> list[tuple[str, int, float]]:
    """(level, occurrence 0 | 1, grip held) of each of ``plan``'s grasps the trial held, in plan order."""
    seen: collections.Counter = collections.Counter()
    out = []
    for node in plan:
        level = node.rsplit(" ", 1)[1]
        grip = trial.metrics.get(node, {}).get("grip")
        if grip is not None:
            out.append((level, seen[level], float(grip)))
        seen[level] += 1
    return out


LID_SLID = 30.0
"""How far the forearm may turn past the lid [deg] before the fingers count as having slid round it: the hand's give
alone leaves 13–25° (the trials where the lid came off)."""


def failures(trial) -> dict[str, str]:
    """Per object that failed in a trial, what happened: the tree's failure (blamed on the step it stopped in), and
    what the ground truth saw (a lid slid round or left on, a ball not in the jar, a crumpled bottle or one not poured,
    a dented glass: a re-grasp)."""
    out: dict[str, str] = {}
    if trial.status != "SUCCESS" and trial.failure is not None:
        path = trial.failure.get("path") or trial.failure["node"]
        where = (path if isinstance(path, str) else " › ".join(path)).lower()
        thing = next((o for o in ("ball", "bottle", "glass") if o in where), "lid")
        out[thing] = f"{trial.failure['node']}: {trial.failure['reason'][:60]}"
    truth = trial.truth.get("objects", {})
    lid, ball, bottle, glass = (truth.get(k, {}) for k in ("jar", "ball", "bottle", "glass"))
    if lid and (not lid.get("opened") or lid.get("slid_round_deg", 0) > LID_SLID):
        out.setdefault("lid", f"fingers slid round it ({lid.get('slid_round_deg', 0):.0f}° past it)")
    if bottle.get("crumpled"):
        out.setdefault("bottle", f"crumpled ({bottle['dent_mm']:.1f} mm)")
    if glass.get("crumpled"):
        out.setdefault("glass", f"dented ({glass['dent_mm']:.1f} mm): re-grasp")
    if trial.status == "SUCCESS" and ball and not ball.get("in_jar"):
        out.setdefault("ball", "not in the jar")
    if trial.status == "SUCCESS" and bottle and bottle.get("poured", 0) < 0.5:
        out.setdefault("bottle", "not poured into the jar")
    return out


def friedman(rows: list[tuple[int, str, int, float]], subjects: int) -> dict:
    """Friedman over the levels with blocks operator × occurrence (normalised grips), and Bonferroni post-hoc tests;
    blocks missing a level (a trial that failed before it) are left out."""
    table = {(s, k, lv): g for s, lv, k, g in rows}
    blocks = [[table[(s, k, lv)] for lv in LEVELS] for s in range(subjects) for k in (0, 1) if all((s, k, lv) in table for lv in LEVELS)]
    out: dict = {"blocks": len(blocks)}
    if len(blocks) < 3:
        return out
    data = np.array(blocks)
    test = stats.friedmanchisquare(*data.T)
    out.update({"chi2": float(test.statistic), "p": float(test.pvalue),
                "medians": dict(zip(LEVELS, np.median(data, axis=0).round(3).tolist(), strict=True))})
    for a, b in itertools.combinations(range(3), 2):
        differ = np.any(data[:, a] != data[:, b])
        out[f"{LEVELS[a]} vs {LEVELS[b]} p"] = float(stats.wilcoxon(data[:, a], data[:, b]).pvalue) if differ else 1.0
    return out


def campaign(spec: str, controller: str, plan: tuple[str, ...], args: argparse.Namespace, k_max: str | None = None) -> dict:
    start = time.perf_counter()
    overrides = {"controller": controller, **({"k_max": k_max} if k_max else {})}
    tag = "-".join(overrides.values())
    result = run_campaign(SPECS / spec, args.subjects, workers=args.workers, overrides=overrides, rate=100.0,
                          out_dir=args.out_dir / f"{Path(spec).stem}-{tag}", progress=False)
    raw, normalised, failed, reasons, peaks = [], [], collections.Counter(), [], []
    for t in result.trials:
        held = grips(t, plan)
        top = max((g for _, _, g in held), default=1.0)
        subject = t.seed % 10
        raw += [(subject, lv, k, g) for lv, k, g in held]
        normalised += [(subject, lv, k, g / top) for lv, k, g in held]
        peaks.append(max((f.get("peak_grip", 0.0) for n, f in t.metrics.items() if n.startswith("Grip ")), default=0.0))
        what = failures(t)
        failed.update(what.keys())
        reasons.append({"seed": t.seed, **what})
    clean = sum(1 for t in result.trials if not failures(t))
    print(f"{spec} {tag}: {clean}/{len(result.trials)} trials without a failure ({time.perf_counter() - start:.0f} s)", flush=True)
    return {"spec": spec, "controller": controller, "trials": len(result.trials), "clean": clean, "failures": dict(failed.most_common()),
            "reasons": reasons, "peak_grips": [round(p, 2) for p in peaks], "over_3_5": sum(p > 3.5 for p in peaks),
            "grips": raw, "normalised": normalised}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--subjects", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--out-dir", type=Path, default=Path("runs/recipe"))
    args = parser.parse_args()
    out: dict = {"recipe": {}, "vf6": {}}
    for controller in ("shared_autonomy", "constant_gain"):
        r = campaign("recipe_ar10.yaml", controller, RECIPE, args)
        r["friedman"] = friedman(r["normalised"], args.subjects)
        out["recipe"][controller] = r
    for controller, k_max in (("shared_autonomy", None), ("constant_gain", None), ("shared_autonomy", VF6_LOW_K_MAX)):
        r = campaign("recipe_vf6_ar10.yaml", controller, VF6, args, k_max)
        by_level = [[g for _, lv, _, g in r["grips"] if lv == level] for level in LEVELS]
        if all(len(v) >= 2 for v in by_level):
            test = stats.f_oneway(*by_level)
            r["anova"] = {"F": float(test.statistic), "df": [2, sum(map(len, by_level)) - 3], "p": float(test.pvalue),
                          "means": dict(zip(LEVELS, [round(float(np.mean(v)), 3) for v in by_level], strict=True))}
        out["vf6"][controller if k_max is None else f"{controller}, k_max {k_max}"] = r
    print(json.dumps({k: {c: {x: y for x, y in v.items() if x not in ("grips", "normalised")} for c, v in d.items()}
                      for k, d in out.items()}, indent=2))
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
