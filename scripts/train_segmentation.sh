#!/usr/bin/env bash
# The segmentation chain with one command: RGB + label images recorded by the simulator
# (trav_sim --image-dir) in the `forest` and `hill` scenes over several seeds, Fast-SCNN trained on
# them (training/train_segmentation.py) in six phases and exported to weights/fastscnn.safetensors
# (F16), with the held-out metrics in training/runs/fastscnn{,_phase2,...,_phase6}/metrics.{json,md}
# (copied into weights/MODEL_CARD.md by hand):
#   1. from scratch, lr 3e-3, 58 min budget;  2. from 1, lr 1e-3, 18 min budget (time budgets for
#   a shared machine);  3. from 2, class-aware crops (--rare-crops 0.5: half of the crops
#   centred on a pixel of a class below 1.5 % of the training pixels: stone, rock, bush,
#   fallen_trunk, canopy), lr 1e-3, 3000 iterations;  4. from 3, --rare-crops 0.2, lr 3e-4, 1500
#   iterations (phase 3 alone over-predicted the rare classes);  5. from 4, uniform crops again, lr
#   3e-4, 1500 iterations (gives back some of the ground/trail separation phases 3-4 cost);
#   6. from 5, whole images instead of crops (batch 4, lr 3e-4, 1500 iterations), of the 640 x 480
#   camera and of the 320 x 240 one (the evaluation's; each batch of one size, in proportion to the
#   image counts): the pyramid pooling then pools over the same field of view in training as in
#   use, and objects are seen at both sizes. The C++ engine's IoU on the 320 x 240 validation and
#   test images goes into phase 6's eval_320x240.json and test_320x240.json.
# Every drive is recorded at 640 x 480 and at 320 x 240 (the same frames). Split by drive:
# training seeds 1-4; validation seeds 100 and 101 (the project's evaluation seeds, reported after
# every phase and used to choose between phases); test seeds 102 and 103, evaluated
# once on the final weights (test_* in the last phase's metrics.json), used for no choice.
#   scripts/train_segmentation.sh [--quick] [--phase3 | --phase6] [--init F] [-- extra options]
#   --quick: one short drive per split and 30 iterations (a smoke test of the chain, ~2 min)
#   --phase3: phases 3 to 6 only; --phase6: phase 6 only. Both fine-tune --init F (default
#     weights/fastscnn.safetensors; with --quick the quick chain's) into
#     training/runs/fastscnn_phase{3,...,6}/; weights/ is left alone (copy the file there by hand if
#     its metrics beat the model card's). The shipped weights are phase 5's
#     (git show 35f1109:weights/fastscnn.safetensors) fine-tuned by phase 6.
# Options after -- are passed to every phase and override its own (the last occurrence wins).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=0
from_phase=1
init=
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --phase3) from_phase=3; shift ;;
    --phase6) from_phase=6; shift ;;
    --init) init=$2; shift 2 ;;
    --) shift; break ;;
    *) break ;;
  esac
done
export PATH=/usr/bin:$PATH
bin=${TRAV_BUILD_DIR:-$root/build}/bin
data=$root/data/segmentation
runs=$root/training/runs/fastscnn
weights=$root/weights/fastscnn.safetensors
duration=30
train_seeds=(1 2 3 4)
eval_seeds=(100 101)
test_seeds=(102 103)
phase1=(--iterations 4000 --batch 8 --time-budget 58 --eval-every 200)
phase2=(--iterations 4000 --batch 8 --lr 1e-3 --time-budget 18)
phase3=(--iterations 3000 --batch 8 --lr 1e-3 --eval-every 200 --rare-crops 0.5)
phase4=(--iterations 1500 --batch 8 --lr 3e-4 --eval-every 300 --rare-crops 0.2)
phase5=(--iterations 1500 --batch 8 --lr 3e-4 --eval-every 500 --rare-crops 0)
phase6=(--iterations 1500 --batch 4 --crop 640x480 --lr 3e-4 --rare-crops 0)
if [[ $quick == 1 ]]; then
  duration=3; train_seeds=(1); eval_seeds=(100); test_seeds=(102)
  phase1=(--iterations 30 --batch 2); phase2=(--iterations 10 --batch 2)
  phase3=(--iterations 10 --batch 2 --lr 1e-3 --rare-crops 0.5)
  phase4=(--iterations 10 --batch 2 --lr 3e-4 --rare-crops 0.2)
  phase5=(--iterations 10 --batch 2 --lr 3e-4 --rare-crops 0)
  phase6=(--iterations 4 --batch 2 --crop 640x480 --lr 3e-4 --rare-crops 0)
  data=$root/data_quick/segmentation; runs=$root/training/runs_quick/fastscnn; weights=$runs/fastscnn.safetensors
fi
init=${init:-$weights}
if [[ $from_phase -gt 1 && ! -f "$init" ]]; then
  echo "--phase$from_phase starts from $init, which does not exist (run the whole chain first, or give --init)" >&2
  exit 1
fi
"$root/scripts/build.sh"
declare -A routes=([forest]="trail loop cross" [hill]="trail climb traverse")

start=$(date +%s)
record() {  # split rate scene seed route [width height]
  local dir="$data/$1" prefix="$3_s$4_$5" width=${6:-640} height=${7:-480}
  mkdir -p "$dir"
  if [[ ! -f "$dir/$prefix.done" ]]; then
    # 640 x 480 as the robot's camera, and 320 x 240 as the evaluation's and the cost network's data
    # set's camera; 2 Hz (training) or 1 Hz (evaluation) so frames differ.
    "$bin/trav_sim" --scene "$3" --seed "$4" --route "$5" --duration "$duration" --camera-rate "$2" \
      --width "$width" --height "$height" --image-dir "$dir" --image-prefix "$prefix" --no-bag 2>/dev/null | tail -n 1
    touch "$dir/$prefix.done"
  fi
}
for scene in forest hill; do
  for route in ${routes[$scene]}; do
    for seed in "${train_seeds[@]}"; do record train 2 "$scene" "$seed" "$route"; done
    for seed in "${eval_seeds[@]}"; do record eval 1 "$scene" "$seed" "$route"; done
    for seed in "${test_seeds[@]}"; do record test 1 "$scene" "$seed" "$route"; done
    # The same drives with the 320 x 240 camera, for phase 6 and the evaluation at that size.
    for seed in "${train_seeds[@]}"; do record train_320x240 2 "$scene" "$seed" "$route" 320 240; done
    for seed in "${eval_seeds[@]}"; do record eval_320x240 1 "$scene" "$seed" "$route" 320 240; done
    for seed in "${test_seeds[@]}"; do record test_320x240 1 "$scene" "$seed" "$route" 320 240; done
  done
done
count() { ls "$data/$1" | grep -c _rgb.png; }
echo "images: $(count train) + $(count train_320x240) train, $(count eval) + $(count eval_320x240) validation," \
  "$(count test) + $(count test_320x240) test (640 x 480 + 320 x 240; $(( $(date +%s) - start )) s)"
# Phase 6 also trains on the 320 x 240 images (whole images of both sizes; --train is given twice).
phase6+=(--train "$data/train_320x240")
extra=("$@")
phase() {  # number, weights to start from ("" = from scratch), weights to write, options...
  local n=$1 from=$2 to=$3 dir="${runs}_phase$1"
  shift 3
  [[ $n == 1 ]] && dir=$runs
  /usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "$@" \
    ${from:+--init "$from"} --out-dir "$dir" --export "$to" "${extra[@]}"
}
# Phases 3 to 6: fine-tuning with class-aware crops, then without, then on whole images, from $1 to $2.
finetune() {
  phase 3 "$1" "${runs}_phase3/fastscnn.safetensors" "${phase3[@]}"
  phase 4 "${runs}_phase3/fastscnn.safetensors" "${runs}_phase4/fastscnn.safetensors" "${phase4[@]}"
  phase 5 "${runs}_phase4/fastscnn.safetensors" "${runs}_phase5/fastscnn.safetensors" "${phase5[@]}"
  phase 6 "${runs}_phase5/fastscnn.safetensors" "$2" "${phase6[@]}" --test "$data/test"
  evaluate_320 "$2"
}
# The C++ engine's IoU on the 320 x 240 validation and test images, next to phase 6's metrics.
evaluate_320() {
  local split
  for split in eval test; do
    "$bin/trav_segment" --weights "$1" --eval-dir "$data/${split}_320x240" --threads 2 \
      > "${runs}_phase6/${split}_320x240.json"
    echo "${split} 320x240: $(cat "${runs}_phase6/${split}_320x240.json")"
  done
}
if [[ $from_phase -gt 1 ]]; then
  out="${runs}_phase6/fastscnn.safetensors"
  if [[ $from_phase == 3 ]]; then
    finetune "$init" "$out"
  else
    phase 6 "$init" "$out" "${phase6[@]}" --test "$data/test"
    evaluate_320 "$out"
  fi
  label="phases 3-6"; [[ $from_phase == 6 ]] && label="phase 6"
  echo "segmentation $label: $(( $(date +%s) - start )) s; weights $out, metrics ${runs}_phase6/metrics.md"
  exit 0
fi
mkdir -p "$(dirname "$weights")"
phase 1 "" "$runs/phase1.safetensors" "${phase1[@]}"
phase 2 "$runs/phase1.safetensors" "${runs}_phase2/fastscnn.safetensors" "${phase2[@]}"
finetune "${runs}_phase2/fastscnn.safetensors" "$weights"
echo "segmentation chain: $(( $(date +%s) - start )) s; weights $weights, metrics ${runs}_phase6/metrics.md"
