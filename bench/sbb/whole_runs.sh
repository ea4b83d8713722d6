#!/usr/bin/env bash
# bench/sbb/whole_runs.sh BEFORE AFTER [PAIRS]: whole runs of two `sbb`
# binaries (e.g. before and after a change), interleaved pair by pair (the
# order alternating), on the thesis-scale Layered cases of
# docs/performance.md ("Decisions"): truck level 1 over a frozen level 0
# with the thesis's 1000 validation and 1000 test starts, and pinball level
# 1 (reference plant) over a frozen level 0. Prints wall and CPU seconds of
# every run, and checks that both binaries print the same results.
#   bench/sbb/whole_runs.sh /tmp/sbb-before build/bin/sbb 3
# The frozen levels are made once (by AFTER) in $WORK (default
# /tmp/sbb-whole-runs).
set -euo pipefail
before=$(realpath "$1"); after=$(realpath "$2"); pairs=${3:-3}
here=$(cd "$(dirname "$0")" && pwd)
work=${WORK:-/tmp/sbb-whole-runs}
mkdir -p "$work"
for d in truck pinball; do
  if [ ! -f "$work/${d}_level0.h5" ]; then
    "$after" run -q -c "$here/runs/${d}_level0.toml" --out "$work/${d}_level0.h5" --overwrite
  fi
done
printf "case\tbinary\tpair\twall_s\tcpu_s\n"
for p in $(seq 1 "$pairs"); do
  for d in truck pinball; do
    order="before after"
    [ $((p % 2)) -eq 0 ] && order="after before"
    for which in $order; do
      bin=$before; [ "$which" = after ] && bin=$after
      out="$work/${d}_${which}_$p"
      if ! /usr/bin/time -f "%e %U %S" -o "$out.time" "$bin" run -c "$here/runs/${d}_level1.toml" \
          --set "phase.0.from=$work/${d}_level0.h5" --out "$out.h5" --overwrite > "$out.log" 2>&1; then
        echo "run failed: $bin ($d, pair $p):" >&2
        tail -5 "$out.log" >&2
        exit 1
      fi
      read -r wall user sys < "$out.time"
      printf "%s\t%s\t%d\t%s\t%.2f\n" "$d" "$which" "$p" "$wall" "$(echo "$user + $sys" | bc)"
      grep -E '^(champion|test):' "$out.log" > "$out.result"
    done
    if ! cmp -s "$work/${d}_before_$p.result" "$work/${d}_after_$p.result"; then
      echo "DIFFERENT RESULTS for $d, pair $p:" >&2
      diff "$work/${d}_before_$p.result" "$work/${d}_after_$p.result" >&2 || true
      exit 1
    fi
  done
done
