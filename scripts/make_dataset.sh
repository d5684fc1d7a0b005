#!/usr/bin/env bash
# Regenerates the training data set with one command: scripted drives in the simulator's `hill` and
# `forest` scenes over several seeds (trav_sim → rosbags), then trav_dataset per split. Splits are by
# drive (seed): no drive feeds two splits, and the evaluation seeds (100 and up) are never used here.
#   scripts/make_dataset.sh [--quick] [OUT_DIR]      (default OUT_DIR: data/)
#   --quick: 8 s drives, one seed per split (a smoke test of the chain, minutes instead of ~10)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=0
if [[ "${1:-}" == "--quick" ]]; then quick=1; shift; fi
out=${1:-$root/data}
bin=${TRAV_BUILD_DIR:-$root/build}/bin
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
mkdir -p "$out/bags"

duration=40
# Ten training seeds: the per-scene balance keeps every high-cost sequence and only 2 (hill) or 5
# (forest) low-cost ones per high-cost one, and high cost is rare on these drives (about 5 %).
train_seeds=(1 2 3 4 5 6 7 8 9 10)
# Three validation and two test seeds: one seed gave fewer than 300 sequences after balancing, too few
# to pick the best epoch on (the validation loss jumped by ±0.01 between epochs).
val_seeds=(11 13 15)
test_seeds=(12 14)
if [[ $quick == 1 ]]; then duration=8; train_seeds=(1); val_seeds=(11); test_seeds=(12); fi
declare -A routes=([forest]="trail loop cross" [hill]="trail climb traverse")

drive() {  # split scene seed route
  local bag="$out/bags/$1_$2_s$3_$4.bag"
  if [[ ! -s "$bag" ]]; then
    # 320 x 240 at 10 Hz: the global map accumulates every frame, so the training patches are as dense
    # as at 640 x 480 while the simulator runs several times faster.
    "$bin/trav_sim" --scene "$2" --seed "$3" --route "$4" --duration "$duration" --width 320 --height 240 \
      --no-images --out "$bag" | tail -n 1 >&2
  fi
  echo "$bag"
}

for split in train val test; do
  seeds_var="${split}_seeds[@]"
  bags=()
  for scene in forest hill; do
    for seed in "${!seeds_var}"; do
      for route in ${routes[$scene]}; do
        bags+=("$(drive "$split" "$scene" "$seed" "$route" | tail -n 1)")
      done
    done
  done
  echo "== $split: ${#bags[@]} drives"
  reference=()
  # Validation and test are labelled with the training split's IMU calibration and HDIF normalisation.
  if [[ $split != train ]]; then reference=(--reference "$out/train.safetensors"); fi
  # The paper's low:high cost ratios (2:1 on the rough hill, 5:1 in the flatter forest), in every split.
  "$bin/trav_dataset" "${reference[@]}" --balance hill=2,forest=5 --out "$out/$split.safetensors" "${bags[@]}" 2> "$out/$split.log" | tee "$out/$split.txt"
done
echo "data set in $out: train.safetensors, val.safetensors, test.safetensors (summaries in *.txt, messages in *.log)"
