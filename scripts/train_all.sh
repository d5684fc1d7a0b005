#!/usr/bin/env bash
# The whole training chain: the data set (scripts/make_dataset.sh), the four trainings (ours, ours
# without ω, ours without LSTM, HDIF), the exported weights under weights/ and Table 3.
#   scripts/train_all.sh [--quick]      (--quick: the quick data set and 2 epochs, a smoke test)
# Extra arguments after --: passed to every train.py (e.g. -- --epochs 30 --set trunk_width=32).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=()
epochs=(--epochs 50)  # the paper's; about 4 min for ours on a quiet 2-core machine
if [[ "${1:-}" == "--quick" ]]; then quick=(--quick); epochs=(--epochs 2); shift; fi
if [[ "${1:-}" == "--" ]]; then shift; fi
data=$root/data
runs=$root/training/runs
weights=$root/weights
[[ ${#quick[@]} -gt 0 ]] && { data=$root/data_quick; runs=$root/training/runs_quick; weights=$runs/weights; }
export PATH=/usr/bin:$PATH

start=$(date +%s)
"$root/scripts/make_dataset.sh" "${quick[@]}" "$data"
echo "data set: $(( $(date +%s) - start )) s"
mkdir -p "$weights"
for variant in ours no_omega no_lstm hdif; do
  t0=$(date +%s)
  name=costnet
  [[ $variant != ours ]] && name=costnet_$variant
  /usr/bin/python3 "$root/training/train.py" --variant "$variant" "${epochs[@]}" \
    --train "$data/train.safetensors" --val "$data/val.safetensors" --test "$data/test.safetensors" \
    --out-dir "$runs/$variant" --export "$weights/$name.safetensors" "$@"
  echo "$variant: $(( $(date +%s) - t0 )) s"
done
/usr/bin/python3 "$root/training/make_table3.py" --runs "$runs" --out "$weights/TABLE3.md"
echo "whole chain: $(( $(date +%s) - start )) s"
