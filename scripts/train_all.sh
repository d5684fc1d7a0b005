#!/usr/bin/env bash
# The whole training chain: the data set (scripts/make_dataset.sh), the four trainings (ours, ours
# without ω, ours without LSTM, HDIF), the exported weights under weights/ (ours calibrated:
# training/calibrate.py), Table 3, the label
# statistics per speed and the test fixtures that belong to the shipped weights (test/data/).
#   scripts/train_all.sh [--quick] [--reuse-data] [--semantics S]
#     --quick: the quick data set and 2 epochs, a smoke test
#     --reuse-data: train on the data set already in data/ (skips scripts/make_dataset.sh)
#     --semantics S: the data set's classes, passed to scripts/make_dataset.sh: truth (the default:
#       the simulator's true classes), segmenter, or mix (every drive once with the true classes and
#       once with Fast-SCNN's; twice the samples, so twice the time per epoch; the shipped weights'
#       data set). Each training's metrics.json then has the test MSE of both halves (per_semantics).
# Extra arguments after --: passed to every train.py (e.g. -- --epochs 30 --set trunk_width=32, or
# -- --device cuda). TRAV_TRAIN_PROCS=N: each training runs as N data-parallel processes under
# torchrun (launch_docs/real_robot.md, "Training"); TRAV_DATASET_JOBS=N: trav_dataset reads N bags at once.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=()
epochs=(--epochs 50)  # the paper's
reuse=0
semantics=(--semantics truth)
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=(--quick); epochs=(--epochs 2); shift ;;
    --reuse-data) reuse=1; shift ;;
    --semantics) semantics=(--semantics "${2:?--semantics needs truth, segmenter or mix}"); shift 2 ;;
    --) shift; break ;;
    *) break ;;
  esac
done
data=$root/data
runs=$root/training/runs
weights=$root/weights
[[ ${#quick[@]} -gt 0 ]] && { data=$root/data_quick; runs=$root/training/runs_quick; weights=$runs/weights; }
export PATH=/usr/bin:$PATH
procs=${TRAV_TRAIN_PROCS:-1}
[[ $procs =~ ^[1-9][0-9]*$ ]] || { echo "train_all.sh: TRAV_TRAIN_PROCS must be a positive integer, got '$procs'" >&2; exit 2; }
trainer=(/usr/bin/python3)
# --redirects 1 --tee 1: torchrun of PyTorch 1.13 under Python 3.11 fails with its default redirection.
[[ $procs -gt 1 ]] && trainer=(/usr/bin/python3 -m torch.distributed.run --standalone --nproc_per_node "$procs" --redirects 1 --tee 1)

start=$(date +%s)
if [[ $reuse == 0 ]]; then
  "$root/scripts/make_dataset.sh" "${quick[@]}" "${semantics[@]}" "$data"
else
  for f in train val test train_unbalanced; do
    [[ -s "$data/$f.safetensors" ]] || { echo "train_all.sh: --reuse-data, but $data/$f.safetensors is missing" >&2; exit 2; }
  done
fi
echo "data set: $(( $(date +%s) - start )) s"
mkdir -p "$weights"
for variant in ours no_omega no_lstm hdif; do
  t0=$(date +%s)
  name=costnet
  [[ $variant != ours ]] && name=costnet_$variant
  "${trainer[@]}" "$root/training/train.py" --variant "$variant" "${epochs[@]}" \
    --train "$data/train.safetensors" --val "$data/val.safetensors" --test "$data/test.safetensors" \
    --out-dir "$runs/$variant" --export "$weights/$name.safetensors" "$@"
  echo "$variant: $(( $(date +%s) - t0 )) s"
  if [[ $variant == ours ]]; then
    # What t means: P(label >= 0.25), fitted on the validation split and stored in the weights
    # (launch_docs/method.md §7a); the reliability diagram on the test split.
    plot=$root/results/reliability.png
    [[ ${#quick[@]} -gt 0 ]] && plot=$runs/reliability.png
    /usr/bin/python3 "$root/training/calibrate.py" --weights "$weights/$name.safetensors" --val "$data/val.safetensors" \
      --test "$data/test.safetensors" --plot "$plot" --json "$runs/$variant/calibration.json" \
      --curve "$([[ ${#quick[@]} -gt 0 ]] && echo "$runs" || echo "$root/launch_docs/images")/calibration_curve.png"
  fi
  if [[ ${#quick[@]} -eq 0 ]]; then
    mkdir -p "$weights/training_logs/$variant"
    cp "$runs/$variant/metrics.json" "$runs/$variant/log.csv" "$weights/training_logs/$variant/"
    [[ -f $runs/$variant/calibration.json ]] && cp "$runs/$variant/calibration.json" "$weights/training_logs/$variant/"
  fi
done
/usr/bin/python3 "$root/training/make_table3.py" --runs "$runs" --out "$weights/TABLE3.md"
logs=$weights/training_logs
[[ ${#quick[@]} -gt 0 ]] && logs=$runs
mkdir -p "$logs"
/usr/bin/python3 "$root/training/label_stats.py" "$data/train_unbalanced.safetensors" > "$logs/label_stats.json"
/usr/bin/python3 "$root/training/label_stats.py" --markdown "$data/train_unbalanced.safetensors"
/usr/bin/python3 "$root/training/label_stats.py" --by slope "$data/train_unbalanced.safetensors" > "$logs/label_stats_slope.json"
/usr/bin/python3 "$root/training/label_stats.py" --by slope --markdown "$data/train_unbalanced.safetensors"
if [[ ${#quick[@]} -eq 0 ]]; then
  # The committed test split and PyTorch's predictions on it (test/nn/test_shipped_weights.cpp).
  cp "$data/test.safetensors" "$root/test/data/test_split.safetensors"
  /usr/bin/python3 "$root/training/make_weights_fixture.py" --weights "$weights/costnet.safetensors" \
    --test "$root/test/data/test_split.safetensors" --out "$root/test/data/costnet_shipped_golden.safetensors"
  /usr/bin/python3 "$root/training/velocity_sweep.py" --weights "$weights/costnet.safetensors" \
    --data "$data/val.safetensors" > "$logs/velocity_sweep_val.json"
fi
echo "whole chain: $(( $(date +%s) - start )) s"
