#!/usr/bin/env bash
# Regenerates the training data set with one command: scripted drives in the simulator's `hill` and
# `forest` scenes over several seeds (trav_sim → rosbags), then trav_dataset per split. Splits are by
# drive (seed): no drive feeds two splits, and the evaluation seeds (100 and up) are never used here.
#   scripts/make_dataset.sh [--quick] [--semantics S] [OUT_DIR]      (default OUT_DIR: data/)
#   --quick: 8 s drives, one seed per split (a smoke test of the chain, minutes instead of ~25)
#   --semantics S: where the patches' classes come from (trav_dataset --semantics;
#     launch_docs/labels.md, "The patches' semantics"): truth (the default): the simulator's true
#     classes; segmenter: Fast-SCNN's (weights/fastscnn.safetensors) on every recorded camera image,
#     as at run time; mix (what the shipped weights were trained on): every drive twice, once each
#     way, in every split. segmenter and mix record the drives with their camera
#     images (OUT_DIR/bags_camera/, several times the size of the bags without them), and their
#     training split on seeds 5-10 instead of 1-6: Fast-SCNN was trained on seeds 1-4, where it errs
#     less than on new ground, so the cost network would see too few of its mistakes there.
# TRAV_DATASET_JOBS=N: trav_dataset reads N bags at once (--jobs; the same data set, N times the memory).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=0
semantics=truth
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --semantics) semantics=${2:?--semantics needs truth, segmenter or mix}; shift 2 ;;
    *) break ;;
  esac
done
case "$semantics" in
  truth|segmenter|mix) ;;
  *) echo "make_dataset.sh: --semantics '$semantics' is not one of: truth, segmenter, mix" >&2; exit 2 ;;
esac
out=${1:-$root/data}
bin=${TRAV_BUILD_DIR:-$root/build}/bin
jobs=${TRAV_DATASET_JOBS:-1}
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
# The segmenter reads the camera's images, which the bags of the true classes leave out.
bags_dir=$out/bags_varied
images=(--no-images)
semantics_args=()
if [[ $semantics != truth ]]; then
  bags_dir=$out/bags_camera
  images=()
  # trav_sim's camera_info gives cx = W/2, but its rays pass through pixel centres at u + 0.5 - cx:
  # -0.5 makes the segmenter's cloud the simulator's own geometry (launch_docs/segmentation.md).
  semantics_args=(--semantics "$semantics" --principal-point-offset -0.5)
fi
mkdir -p "$bags_dir"

duration=40
speeds=0.2:1.0  # up to the Husky-like vehicle's max_speed (urdf/husky_like.urdf, sim VehicleConfig)
# Six training seeds, one validation and one test seed (the roles of the seeds are fixed: 1-10
# training, 11, 13, 15 validation, 12, 14 test, 100 and up evaluation); 48 drives of 40 s, about
# 15 min of simulation on a quiet 2-core machine.
train_seeds=(1 2 3 4 5 6)
val_seeds=(11)
test_seeds=(12)
# segmenter / mix: training seeds disjoint from Fast-SCNN's (1-4, scripts/train_segmentation.sh).
[[ $semantics != truth ]] && train_seeds=(5 6 7 8 9 10)
# --quick keeps seed 1 for every semantics: a smoke test (8 s drives of seed 5 hold no steady
# driving at cruise speed to calibrate sigma on).
if [[ $quick == 1 ]]; then duration=8; train_seeds=(1); val_seeds=(11); test_seeds=(12); fi
declare -A routes=([forest]="trail loop cross" [hill]="trail climb traverse")

drive() {  # split scene seed route
  local bag="$bags_dir/$1_$2_s$3_$4.bag"
  if [[ ! -s "$bag" ]]; then
    # 320 x 240 at 10 Hz: the global map accumulates every frame, so the training patches are as dense
    # as at 640 x 480 while the simulator runs several times faster.
    # Speeds and turn rates across the vehicle's range: a new cruise speed in [0.2, 1.0] m/s every
    # 2-6 s and sharp turns (1-2 rad/s pulses, 6 a minute), seeded per drive (launch_docs/simulator.md).
    "$bin/trav_sim" --scene "$2" --seed "$3" --route "$4" --duration "$duration" --width 320 --height 240 \
      --vary-speed "$speeds" --sharp-turns 6 "${images[@]}" --out "$bag" | tail -n 1 >&2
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
  # The training split before balancing too: the label statistics per speed (training/label_stats.py).
  [[ $split == train ]] && reference=(--unbalanced-out "$out/train_unbalanced.safetensors")
  # Validation and test are labelled with the training split's IMU calibration and HDIF normalisation.
  if [[ $split != train ]]; then reference=(--reference "$out/train.safetensors"); fi
  # The paper's low:high cost ratios (2:1 on the rough hill, 5:1 in the flatter forest), in every split.
  "$bin/trav_dataset" --jobs "$jobs" "${semantics_args[@]}" "${reference[@]}" --balance hill=2,forest=5 --out "$out/$split.safetensors" "${bags[@]}" 2> "$out/$split.log" | tee "$out/$split.txt"
done
echo "data set ($semantics semantics) in $out: train.safetensors, val.safetensors, test.safetensors (summaries in *.txt, messages in *.log)"
