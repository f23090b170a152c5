#!/usr/bin/env bash
# The main job: set up (first time only), then check and draw the shipped
# specs and run the LU11 placement task in the MuJoCo simulation of the
# harness cell: pick the branch from the warehouse, insert its connector
# through the holder's snap-fit tabs until the tactile indicator rises. It
# keeps the result, the run log (MCAP), a video and a plot of the signals.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/bootstrap.sh
out=runs/demo
mkdir -p "$out"
.venv/bin/tactree validate task_specs/place_lu11.yaml task_specs/harness_demo.yaml task_specs/fig3_14_lu11.yaml
.venv/bin/tactree render task_specs/place_lu11.yaml -o "$out/tree.svg"
.venv/bin/tactree render task_specs/place_lu11.yaml -o "$out/tree.txt"
cat "$out/tree.txt"
status=0
.venv/bin/tactree run task_specs/place_lu11.yaml --backend sim --seed 0 --json "$out/result.json" --log "$out/run.mcap" \
  --video "$out/run.mp4" || status=$?
.venv/bin/tactree plot "$out/run.mcap" -s /left/wrench.force.norm -s /left/gripper/tactile.indicator -s /left/tcp_pose.position.z \
  -o "$out/signals.png"
echo "result: $out/result.json, tree: $out/tree.svg, log: $out/run.mcap, video: $out/run.mp4, plot: $out/signals.png"
echo "to watch it: .venv/bin/tactree replay $out/run.mcap"
exit "$status"
