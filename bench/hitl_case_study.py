"""The connector-programming case study in simulation (thesis §4.3, Fig. 4.11): each simulated subject runs a
programming session (``task_specs/hitl_connector_programming.yaml``; the seed picks the subject), then the cell runs
the program the session wrote, on its own. The thesis: 10 subjects, 861.7 s of completion time on average
(programming and execution), 80.0 % autonomous insertion success.

Per subject: the programming time, the execution time, their sum, whether the program picks the connector the
subject was asked for, whether its insertion locked, and how often the subject asked for retraining. Each program
is executed twice: on the nominal cell, and under the thesis-cell faults (``task_specs/faults/thesis_cell.yaml``:
the calibrated uncertainty of the harness campaigns), the seed the subject's.

Conditions: ``nominal``; ``shift``: the control bracelet is donned again as State 1 begins (electrode shift), and the
subject, knowing it, asks for retraining as State 1 begins, before any command (what the supervisory channel is
for, §4.2.5);
``shift-no-retraining``: the same on the tree without its retraining branches (``--ablate retraining``), the
ablation §4.4 says the thesis lacks; ``keypad``: the same task through the teach pendant instead
(``task_specs/keypad_connector_programming.yaml``), the baseline §4.4 says it lacks.

    .venv/bin/python bench/hitl_case_study.py [--subjects 10] [--condition nominal|shift|shift-no-retraining|keypad] [--rotation 45deg] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import tempfile
import time
from pathlib import Path

import tactree
from tactree.backend_factory import create_backend
from tactree.trees.ablate import ablate

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "task_specs" / "hitl_connector_programming.yaml"
KEYPAD_SPEC = ROOT / "task_specs" / "keypad_connector_programming.yaml"
CELL = ROOT / "task_specs" / "cells" / "hitl_connector_bench.yaml"
FAULTS = ROOT / "task_specs" / "faults" / "thesis_cell.yaml"
STATE_1_STARTS = 61.0
"""Run time [s] at which State 1 begins: State 2's script (3 gestures × 20 s) is over."""


def session_files(folder: Path, condition: str, rotation: str | None = None) -> Path:
    """The session spec (and its cell) for ``condition`` in ``folder``; ``rotation``: how far the bracelet turns when
    donned again (default: the subject's own)."""
    cell = CELL.read_text(encoding="utf-8")
    if condition.startswith("shift"):
        turn = f"  don_again_rotation: {rotation}\n" if rotation else ""
        cell = cell.replace("  arm: left\n", f"  arm: left\n  don_again: [{STATE_1_STARTS}]\n  retrain_in: [picking]\n{turn}")
    (folder / "cell.yaml").write_text(cell, encoding="utf-8")
    spec = (KEYPAD_SPEC if condition == "keypad" else SPEC).read_text(encoding="utf-8").replace("cell: cells/hitl_connector_bench.yaml", "cell: cell.yaml")
    (folder / "session.yaml").write_text(spec, encoding="utf-8")
    return folder / "session.yaml"


def trial(subject: int, condition: str, rotation: str | None = None) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        program = folder / "programmed.yaml"
        spec = tactree.load(session_files(folder, condition, rotation), overrides={"program": str(program)})
        if condition == "shift-no-retraining":
            spec = ablate(spec, "retraining")
        world = create_backend("sim", spec, subject, None)
        wall = time.perf_counter()
        session = tactree.run(spec, backend=world, seed=subject, max_time=1200)
        out = {"subject": subject, "session": session.status, "programming_time": session.sim_time,
               "requests": world.programmer.requests, "wall": 0.0}
        if session.status != "SUCCESS":
            out.update(reason=session.failure.reason if session.failure else "", execution_time=0.0, goal=False,
                       locked_nominal=False, locked_faults=False)
        else:
            text = program.read_text(encoding="utf-8")
            out["chosen"] = re.search(r"State 1 chose (\w+)", text).group(1)  # type: ignore[union-attr]
            out["goal"] = out["chosen"] == "LU10"
            programmed = tactree.load(program)
            for name, faults in (("nominal", None), ("faults", tactree.load_faults(FAULTS, programmed.cell))):
                run = tactree.run(programmed, backend=create_backend("sim", programmed, subject, faults), seed=subject)
                out[f"execution_{name}"] = run.status
                out[f"execution_time_{name}"] = run.sim_time
                out[f"locked_{name}"] = run.outcomes.get("Place LU10 connector", "").startswith("LU10 locked")
            out["execution_time"] = out["execution_time_nominal"]
            out["program"] = text
        out["wall"] = time.perf_counter() - wall
        out["completion_time"] = out["programming_time"] + out["execution_time"]
        return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subjects", type=int, default=10)
    ap.add_argument("--condition", choices=("nominal", "shift", "shift-no-retraining", "keypad"), default="nominal")
    ap.add_argument("--rotation", help="how far the bracelet turns when donned again, e.g. 45deg (default: each "
                    "subject's own, up to 10–25°)")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args()
    rows = []
    print("| subject | session | programming [s] | execution [s] | completion [s] | chosen | locked (nominal / thesis faults) "
          "| retraining asked |")
    print("|---|---|---|---|---|---|---|---|")
    for s in range(a.subjects):
        r = trial(s, a.condition, a.rotation)
        rows.append(r)
        yes = {True: "yes", False: "no"}
        print(f"| {s} | {r['session']} | {r['programming_time']:.1f} | {r['execution_time']:.1f} | {r['completion_time']:.1f} | "
              f"{r.get('chosen', '–')} | {yes[r['locked_nominal']]} / {yes[r['locked_faults']]} | {r['requests']} |", flush=True)
    done = [r for r in rows if r["session"] == "SUCCESS"]
    n = len(rows)
    locked = {k: sum(r[f"locked_{k}"] for r in rows) for k in ("nominal", "faults")}
    mean = statistics.mean(r["completion_time"] for r in done) if done else float("nan")
    print(f"\n{a.condition}{f' ({a.rotation})' if a.rotation else ''}: sessions completed {len(done)}/{n}, goal chosen {sum(bool(r.get('goal')) for r in rows)}/{n}, "
          f"locked {locked['nominal']}/{n} nominal and {locked['faults']}/{n} under the thesis-cell faults (thesis 80.0 %), "
          f"mean completion {mean:.1f} s over the completed sessions (thesis 861.7 s), retraining asked {sum(r['requests'] for r in rows)} times")
    if a.json:
        a.json.write_text(json.dumps({"condition": a.condition, "trials": rows}, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main()
