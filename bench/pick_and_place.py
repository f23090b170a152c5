"""The pick-and-place experiment of thesis §5.4 / §5.5.6 in the simulation (Fig. 5.14a analog): the wearable AR10
carries each of the 9 objects over the 10 cm wall at the three strength levels 1.0 / 1.5 / 2.0 N, with the 3-state
HMM-modulated shared autonomy and with the constant gain, for each of the 10 simulated operators.

A trial is ``task_specs/pick_and_place_ar10.yaml`` with ``object``, ``level``, ``ceiling = level + 0.1`` and
``controller`` set; its seed (0–9) picks the operator. It succeeds if the tree succeeded (the grip never passed the
ceiling, nor dropped under the floor while carried) and the simulator's ground truth has the object put down past
the wall, within 4 cm of its place, without a visible slip in the hand (10 mm) — the thesis's "no visible slip and
no target overshoot". Per operator and object, the average success AS is the share of the three levels done; the
controllers are compared by a Wilcoxon signed-rank test over the operator × object pairs (and over the operators'
means), the object categories by a Friedman test per controller (blocks: operators).

    .venv/bin/python bench/pick_and_place.py [--subjects 10] [--workers 2] [--json OUT]      # ≈ 8 min on 2 cores
"""

from __future__ import annotations

import argparse
import collections
import json
import re
import time
from pathlib import Path

import numpy as np
from scipy import stats

import tactree
from tactree.campaigns.run import run_campaign

SPEC = Path(__file__).resolve().parent.parent / "task_specs" / "pick_and_place_ar10.yaml"
LEVELS = (1.0, 1.5, 2.0)
CONTROLLERS = ("shared_autonomy", "constant_gain")
CATEGORIES = ("cube", "cylinder", "sphere")


def outcome(trial_status: str, failure: dict | None, truth: dict) -> str:
    """What became of one trial: ``success``, or what went wrong first."""
    if trial_status != "SUCCESS":
        reason = (failure or {}).get("reason", "")
        if "over max_force" in reason:
            return "overshoot while grasping"
        if "grip_force_below" in reason:
            return "overshoot while carrying"
        if "grip_force_above" in reason:
            return "lost while carrying"
        if re.search(r"timed out|timeout", reason):
            return "grasp timed out"
        return "other: " + reason[:60]
    if truth["slipped"]:
        return "slipped (ground truth)"
    if not truth["placed"]:
        return "not put down at its place (ground truth)"
    return "success"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--subjects", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--out-dir", type=Path, default=Path("runs/pick_and_place"))
    args = parser.parse_args()
    objects = list(tactree.load(SPEC).cell.hand.objects)  # type: ignore[union-attr]
    rows = []
    start = time.perf_counter()
    for controller in CONTROLLERS:
        for name in objects:
            for level in LEVELS:
                overrides = {"object": name, "level": f"{level:g}", "ceiling": f"{level + 0.1:g}", "controller": controller}
                campaign = run_campaign(SPEC, args.subjects, workers=args.workers, overrides=overrides, rate=100.0,
                                        out_dir=args.out_dir / f"{controller}-{name}-{level:g}", progress=False)
                for t in campaign.trials:
                    truth = t.truth.get("objects", {}).get(name, {"slipped": False, "placed": False, "slid_mm": 0.0})
                    rows.append({"controller": controller, "object": name, "category": name.split("_")[0], "level": level,
                                 "subject": t.seed % 10, "outcome": outcome(t.status, t.failure, truth),
                                 "slid_mm": truth.get("slid_mm", 0.0), "sim_time": t.sim_time})
            done = [r for r in rows if r["controller"] == controller]
            print(f"{controller}: {sum(r['outcome'] == 'success' for r in done)}/{len(done)} trials succeeded "
                  f"({time.perf_counter() - start:.0f} s so far)", flush=True)
    out = summarise(rows, objects, args.subjects)
    print(json.dumps({k: v for k, v in out.items() if k != "rows"}, indent=2))
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")


def summarise(rows: list[dict], objects: list[str], subjects: int) -> dict:
    """AS per operator × object and controller, the tests, the outcomes by controller, level and category."""
    success = collections.defaultdict(float)
    for r in rows:
        success[(r["controller"], r["subject"], r["object"])] += (r["outcome"] == "success") / len(LEVELS)
    table = {c: np.array([[success[(c, s, o)] for o in objects] for s in range(subjects)]) for c in CONTROLLERS}
    sa, cg = table["shared_autonomy"], table["constant_gain"]
    pairs = sa.ravel() - cg.ravel()
    out: dict = {
        "trials": len(rows),
        "AS": {c: {"mean": float(table[c].mean()), "per_subject": table[c].mean(axis=1).round(3).tolist(),
                   "per_object": dict(zip(objects, table[c].mean(axis=0).round(3).tolist(), strict=True))} for c in CONTROLLERS},
        "wilcoxon_pairs_p": float(stats.wilcoxon(sa.ravel(), cg.ravel()).pvalue) if np.any(pairs) else 1.0,
        "wilcoxon_subjects_p": (float(stats.wilcoxon(sa.mean(axis=1), cg.mean(axis=1)).pvalue)
                                if np.any(sa.mean(axis=1) != cg.mean(axis=1)) else 1.0),
        "category": {}, "outcomes": {}, "by_level": {},
    }
    for c in CONTROLLERS:
        per = np.array([[table[c][s, [i for i, o in enumerate(objects) if o.startswith(k)]].mean() for k in CATEGORIES]
                        for s in range(subjects)])
        varied = np.ptp(per, axis=1).any()
        out["category"][c] = {"means": dict(zip(CATEGORIES, per.mean(axis=0).round(3).tolist(), strict=True)),
                              "friedman_p": float(stats.friedmanchisquare(*per.T).pvalue) if varied else 1.0}
        mine = [r for r in rows if r["controller"] == c]
        out["outcomes"][c] = dict(collections.Counter(r["outcome"] for r in mine).most_common())
        out["by_level"][c] = {f"{lv:g}": sum(r["outcome"] == "success" for r in mine if r["level"] == lv) for lv in LEVELS}
    out["rows"] = rows
    return out


if __name__ == "__main__":
    main()
