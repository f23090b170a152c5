#!/usr/bin/env bash
# The main job: set up (first time only), then check, draw and run the shipped
# LU11 harness task on the best backend this release has, keeping the result,
# its run log (MCAP) and a plot of its signals.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/bootstrap.sh
out=runs/demo
mkdir -p "$out"
.venv/bin/tactree validate task_specs/harness_demo.yaml task_specs/fig3_14_lu11.yaml
.venv/bin/tactree render task_specs/harness_demo.yaml -o "$out/tree.svg"
.venv/bin/tactree render task_specs/harness_demo.yaml -o "$out/tree.txt"
cat "$out/tree.txt"
.venv/bin/tactree run task_specs/harness_demo.yaml --seed 0 --json "$out/result.json" --log "$out/run.mcap"
.venv/bin/tactree plot "$out/run.mcap" -s /left/wrench.force.norm -s /left/gripper/tactile.indicator -s /left/gripper/proximity.range -o "$out/signals.png"
echo "result: $out/result.json, tree: $out/tree.svg, log: $out/run.mcap, plot: $out/signals.png"
echo "to watch it: .venv/bin/tactree replay $out/run.mcap   (or run with --view)"
