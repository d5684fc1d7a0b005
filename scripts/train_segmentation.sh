#!/usr/bin/env bash
# The segmentation chain with one command: RGB + label images recorded by the simulator
# (trav_sim --image-dir) in the `forest` and `hill` scenes over several seeds, Fast-SCNN trained on
# them (training/train_segmentation.py) in two phases (58 min from scratch, then 18 min from its
# weights with a lower learning rate: the time budgets of the shipped run on the shared 2-core
# machine) and exported to weights/fastscnn.safetensors (F16), with the held-out metrics in
# training/runs/fastscnn{,_phase2}/metrics.{json,md} (copied into weights/MODEL_CARD.md by hand).
# Split by drive: training seeds 1-4, evaluation seeds 100 and 101 (the project's evaluation seeds,
# never used for training).
#   scripts/train_segmentation.sh [--quick] [-- extra train_segmentation.py options]
#   --quick: one short drive per split and 30 iterations (a smoke test of the chain, ~2 min)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=0
if [[ "${1:-}" == "--quick" ]]; then quick=1; shift; fi
if [[ "${1:-}" == "--" ]]; then shift; fi
export PATH=/usr/bin:$PATH
bin=${TRAV_BUILD_DIR:-$root/build}/bin
data=$root/data/segmentation
runs=$root/training/runs/fastscnn
weights=$root/weights/fastscnn.safetensors
duration=30
train_seeds=(1 2 3 4)
eval_seeds=(100 101)
phase1=(--iterations 4000 --batch 8 --time-budget 58 --eval-every 200)
phase2=(--iterations 4000 --batch 8 --lr 1e-3 --time-budget 18)
if [[ $quick == 1 ]]; then
  duration=3; train_seeds=(1); eval_seeds=(100); phase1=(--iterations 30 --batch 2); phase2=(--iterations 10 --batch 2)
  data=$root/data_quick/segmentation; runs=$root/training/runs_quick/fastscnn; weights=$runs/fastscnn.safetensors
fi
"$root/scripts/build.sh"
declare -A routes=([forest]="trail loop cross" [hill]="trail climb traverse")

start=$(date +%s)
record() {  # split rate scene seed route
  local dir="$data/$1" prefix="$3_s$4_$5"
  mkdir -p "$dir"
  if [[ ! -f "$dir/$prefix.done" ]]; then
    # 640 x 480 as the robot's camera; 2 Hz (training) or 1 Hz (evaluation) so frames differ.
    "$bin/trav_sim" --scene "$3" --seed "$4" --route "$5" --duration "$duration" --camera-rate "$2" \
      --image-dir "$dir" --image-prefix "$prefix" --no-bag 2>/dev/null | tail -n 1
    touch "$dir/$prefix.done"
  fi
}
for scene in forest hill; do
  for route in ${routes[$scene]}; do
    for seed in "${train_seeds[@]}"; do record train 2 "$scene" "$seed" "$route"; done
    for seed in "${eval_seeds[@]}"; do record eval 1 "$scene" "$seed" "$route"; done
  done
done
echo "images: $(ls "$data/train" | grep -c _rgb.png) train, $(ls "$data/eval" | grep -c _rgb.png) eval ($(( $(date +%s) - start )) s)"
mkdir -p "$(dirname "$weights")"
/usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "${phase1[@]}" \
  --out-dir "$runs" --export "$runs/phase1.safetensors" "$@"
/usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "${phase2[@]}" \
  --init "$runs/phase1.safetensors" --out-dir "${runs}_phase2" --export "$weights" "$@"
echo "segmentation chain: $(( $(date +%s) - start )) s; weights $weights, metrics ${runs}_phase2/metrics.md"
