#!/usr/bin/env bash
# The segmentation chain with one command: RGB + label images recorded by the simulator
# (trav_sim --image-dir) in the `forest` and `hill` scenes over several seeds, Fast-SCNN trained on
# them (training/train_segmentation.py) in five phases and exported to weights/fastscnn.safetensors
# (F16), with the held-out metrics in training/runs/fastscnn{,_phase2,...,_phase5}/metrics.{json,md}
# (copied into weights/MODEL_CARD.md by hand):
#   1. from scratch, lr 3e-3, 58 min budget;  2. from 1, lr 1e-3, 18 min budget (session 2's time
#   budgets on a shared machine);  3. from 2, class-aware crops (--rare-crops 0.5: half of the crops
#   centred on a pixel of a class below 1.5 % of the training pixels: stone, rock, bush,
#   fallen_trunk, canopy), lr 1e-3, 3000 iterations;  4. from 3, --rare-crops 0.2, lr 3e-4, 1500
#   iterations (phase 3 alone over-predicted the rare classes);  5. from 4, uniform crops again, lr
#   3e-4, 1500 iterations (gives back some of the ground/trail separation phases 3-4 cost).
# Split by drive: training seeds 1-4, evaluation seeds 100 and 101 (the project's evaluation seeds,
# never used for training).
#   scripts/train_segmentation.sh [--quick] [--phase3] [-- extra train_segmentation.py options]
#   --quick: one short drive per split and 30 iterations (a smoke test of the chain, ~2 min)
#   --phase3: phases 3 to 5 only, fine-tuning weights/fastscnn.safetensors (with --quick the quick
#     chain's) into training/runs/fastscnn_phase{3,4,5}/; weights/ is left alone (copy the file there
#     by hand if its metrics beat the model card's). The shipped weights are session 2's phases 1-2
#     (git show 866a0ef:weights/fastscnn.safetensors) fine-tuned this way in session 3.
# Options after -- are passed to every phase and override its own (the last occurrence wins).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=0
do_phase3=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --phase3) do_phase3=1; shift ;;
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
phase1=(--iterations 4000 --batch 8 --time-budget 58 --eval-every 200)
phase2=(--iterations 4000 --batch 8 --lr 1e-3 --time-budget 18)
phase3=(--iterations 3000 --batch 8 --lr 1e-3 --eval-every 200 --rare-crops 0.5)
phase4=(--iterations 1500 --batch 8 --lr 3e-4 --eval-every 300 --rare-crops 0.2)
phase5=(--iterations 1500 --batch 8 --lr 3e-4 --eval-every 500 --rare-crops 0)
if [[ $quick == 1 ]]; then
  duration=3; train_seeds=(1); eval_seeds=(100); phase1=(--iterations 30 --batch 2); phase2=(--iterations 10 --batch 2)
  phase3=(--iterations 10 --batch 2 --lr 1e-3 --rare-crops 0.5)
  phase4=(--iterations 10 --batch 2 --lr 3e-4 --rare-crops 0.2)
  phase5=(--iterations 10 --batch 2 --lr 3e-4 --rare-crops 0)
  data=$root/data_quick/segmentation; runs=$root/training/runs_quick/fastscnn; weights=$runs/fastscnn.safetensors
fi
if [[ $do_phase3 == 1 && ! -f "$weights" ]]; then
  echo "--phase3 starts from $weights, which does not exist (run the chain without --phase3 first)" >&2
  exit 1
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
# Phases 3 to 5: fine-tuning with class-aware crops and then without, from $1, the last phase's weights to $2.
finetune() {
  /usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "${phase3[@]}" \
    --init "$1" --out-dir "${runs}_phase3" --export "${runs}_phase3/fastscnn.safetensors" "${extra[@]}"
  /usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "${phase4[@]}" \
    --init "${runs}_phase3/fastscnn.safetensors" --out-dir "${runs}_phase4" --export "${runs}_phase4/fastscnn.safetensors" "${extra[@]}"
  /usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "${phase5[@]}" \
    --init "${runs}_phase4/fastscnn.safetensors" --out-dir "${runs}_phase5" --export "$2" "${extra[@]}"
}
extra=("$@")
if [[ $do_phase3 == 1 ]]; then
  finetune "$weights" "${runs}_phase5/fastscnn.safetensors"
  echo "segmentation phases 3-5: $(( $(date +%s) - start )) s; weights ${runs}_phase5/fastscnn.safetensors, metrics ${runs}_phase5/metrics.md"
  exit 0
fi
mkdir -p "$(dirname "$weights")"
/usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "${phase1[@]}" \
  --out-dir "$runs" --export "$runs/phase1.safetensors" "${extra[@]}"
/usr/bin/python3 "$root/training/train_segmentation.py" --train "$data/train" --eval "$data/eval" "${phase2[@]}" \
  --init "$runs/phase1.safetensors" --out-dir "${runs}_phase2" --export "${runs}_phase2/fastscnn.safetensors" "${extra[@]}"
finetune "${runs}_phase2/fastscnn.safetensors" "$weights"
echo "segmentation chain: $(( $(date +%s) - start )) s; weights $weights, metrics ${runs}_phase5/metrics.md"
