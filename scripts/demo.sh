#!/usr/bin/env bash
# The main job: set up (first time only), check and draw the shipped specs,
# then run the whole three-branch harness (task_specs/harness_3branch.yaml)
# in the MuJoCo simulation of the cell: per branch, pick it from the
# warehouse and lock its connector in its holder (with the search recovery),
# route its wires through their clips (R, retried when the wires slip out),
# push them home and tape them. It keeps the result, the run log (MCAP), a
# video and a plot of the signals, and prints the outcome with the failing
# node and its reason when a branch fails (the routing does not succeed
# every time yet: see the README). Exit status: 0 when the task ran to a
# verdict, success or failure; otherwise tactree's error code.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/bootstrap.sh
out=runs/demo
mkdir -p "$out"
spec=task_specs/harness_3branch.yaml
.venv/bin/tactree validate "$spec" task_specs/place_lu11.yaml task_specs/harness_demo.yaml task_specs/fig3_14_lu11.yaml
.venv/bin/tactree render "$spec" -o "$out/tree.svg"
.venv/bin/tactree render "$spec" -o "$out/tree.txt"
status=0
.venv/bin/tactree run "$spec" --backend sim --seed 0 --json "$out/result.json" --log "$out/run.mcap" \
  --video "$out/run.mp4" || status=$?
.venv/bin/tactree plot "$out/run.mcap" -s /left/wrench.force.norm -s /left/gripper/tactile.indicator -s /left/tcp_pose.position.z \
  -o "$out/signals.png"
echo "result: $out/result.json, tree: $out/tree.svg, log: $out/run.mcap, video: $out/run.mp4, plot: $out/signals.png"
echo "to watch it: .venv/bin/tactree replay $out/run.mcap"
if [ "$status" -eq 1 ]; then
  echo "the task ran and failed (the reason is above); the run is kept for replay and blame"
  exit 0
fi
exit "$status"
