#!/usr/bin/env bash
# bench/sbb/trial_pairs.sh OLD NEW ROUNDS OUT CASE...: whole trials of two
# `sbb` binaries (e.g. before and after a change), one thread each, the two
# of a pair run at the same time on the machine's two cores (so both see the
# same load; the order in which they start alternates by round). Prints per
# run its wall and CPU seconds and the champion's test line, and per pair
# the ratio OLD/NEW of CPU seconds; the results go to OUT/results.tsv.
# A CASE is NAME=CONFIG[,ARG...] (arguments for `sbb run`, comma-separated):
#   bench/sbb/trial_pairs.sh old/sbb build/bin/sbb 2 runs/pairs \
#     truck-modular=experiments/truck/modular.toml \
#     pinball-layered-cut=experiments/pinball/layered.toml,--generations,20
# (docs/performance.md, "Whole trials").
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2"); rounds=$3; out=$4; shift 4
mkdir -p "$out"
printf "case\tround\tbinary\twall_s\tcpu_s\ttest\n" > "$out/results.tsv"
one() {  # binary label case round config args...
  local bin=$1 label=$2 name=$3 round=$4 config=$5; shift 5
  local base="$out/$name-$label-$round"
  /usr/bin/time -f "%e %U %S" -o "$base.time" "$bin" run -c "$config" --threads 1 --seed 1 \
      --out "$base.h5" --overwrite "$@" > "$base.log" 2>&1 || { echo "FAILED: $base" >&2; tail -3 "$base.log" >&2; }
}
for r in $(seq 1 "$rounds"); do
  for c in "$@"; do
    name=${c%%=*}; spec=${c#*=}
    IFS=, read -r -a parts <<< "$spec"
    config=${parts[0]}; args=("${parts[@]:1}")
    if [ $((r % 2)) -eq 1 ]; then
      one "$old" old "$name" "$r" "$config" "${args[@]}" & sleep 1
      one "$new" new "$name" "$r" "$config" "${args[@]}" &
    else
      one "$new" new "$name" "$r" "$config" "${args[@]}" & sleep 1
      one "$old" old "$name" "$r" "$config" "${args[@]}" &
    fi
    wait
    declare -A cpu=()
    for label in old new; do
      base="$out/$name-$label-$r"
      read -r wall user sys < "$base.time"
      cpu[$label]=$(echo "$user + $sys" | bc)
      test_line=$(grep -E '^test:' "$base.log" | head -1 || true)
      printf "%s\t%d\t%s\t%s\t%s\t%s\n" "$name" "$r" "$label" "$wall" "${cpu[$label]}" "$test_line" \
          | tee -a "$out/results.tsv"
    done
    printf "%s round %d: old/new CPU time %.2f\n" "$name" "$r" "$(echo "${cpu[old]} / ${cpu[new]}" | bc -l)"
  done
done
