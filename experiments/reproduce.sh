#!/bin/bash
# experiments/reproduce.sh: the thesis's experiments (Chapter 5, Appendix A)
# and their report in one command.
#
#   experiments/reproduce.sh --scale reduced|thesis [--jobs N] [--out DIR] [--seeds LIST]
#
# Runs one `sbb batch` per experiment configuration (a folder each under
# DIR/batches/, so each batch's manifest names one experiment), then
# experiments/scripts/report.py over all of them into DIR/report/. Running it
# again continues where it stopped (`sbb batch` resumes its trials).
#
#   --scale reduced   every style of both domains, every baseline, and the
#                     pinball alternate goal (Figure 5.8), seeds 1-5,
#                     populations and generations cut down (docs/reproduction.md)
#   --scale thesis    Table 4.2's parameters, seeds 1-60: for a cluster
#   --jobs N          trials at once (default: sbb batch's own default)
#   --out DIR         default runs/reproduce-SCALE
#   --seeds LIST      override the seed list (sbb batch's forms: 1-60, 1,3,9)
#   --dry-run         check every batch (sbb batch --dry-run) and stop
#
# Environment: SBB names the sbb binary (default build/bin/sbb); MPIRUN, if
# set, prefixes every batch (e.g. MPIRUN="mpirun -np 16" spreads each batch's
# trials over 16 ranks, docs/cluster.md).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
sbb="${SBB:-$root/build/bin/sbb}"
scale="" jobs="" out="" seeds="" dry=""
usage() { sed -n '2,25p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-0}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --scale) scale="${2:-}"; shift 2 ;;
    --jobs) jobs="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --seeds) seeds="${2:-}"; shift 2 ;;
    --dry-run) dry=1; shift ;;
    -h|--help) usage 0 ;;
    *) echo "reproduce.sh: unknown argument '$1'" >&2; usage 2 ;;
  esac
done
case "$scale" in
  reduced) seeds="${seeds:-1-5}" ;;
  thesis) seeds="${seeds:-1-60}" ;;
  *) echo "reproduce.sh: --scale must be 'reduced' or 'thesis' (got '${scale}')" >&2; exit 2 ;;
esac
out="${out:-runs/reproduce-$scale}"

if [ ! -x "$sbb" ]; then
  echo "reproduce.sh: no sbb binary at $sbb (build it, or set SBB)" >&2; exit 2
fi
if ! "$sbb" --help 2>/dev/null | grep -qE '^ +batch( |$)'; then
  echo "reproduce.sh: $sbb has no 'batch' subcommand (issue 9, sbb batch, is not in this build):" >&2
  echo "  the batches cannot be run. Make them with 'sbb run' per seed, then run" >&2
  echo "  /usr/bin/python3 experiments/scripts/report.py DIR... --out DIR/report" >&2
  exit 2
fi

# The reduced scale: the sizes of docs/analyses.md's demo batches.
truck_reduced=(--set sbb.psize=60 --set sbb.pgap=10 --set sbb.hsize=60 --set sbb.hgap=30
               --set evaluation.validation=200 --set run.test_episodes=-1)
pinball_reduced=(--set domain.plant=reference --set sbb.psize=30 --set sbb.pgap=6 --set sbb.hsize=30
                 --set sbb.hgap=15 --set evaluation.validation=50 --set evaluation.test=100
                 --set domain.eval_budget=2000)

# One batch: config file, then the scale's extra arguments.
batch() {
  local config="$1"; shift
  local name; name="$(basename "$(dirname "$config")")-$(basename "$config" .toml)"
  local dir="$out/batches/$name"
  mkdir -p "$dir"
  local args=(batch --config "$config" --seeds "$seeds" --dir "$dir")
  [ -n "$jobs" ] && args+=(--jobs "$jobs")
  [ -n "$dry" ] && args+=(--dry-run)
  echo "== $name: $seeds -> $dir"
  # shellcheck disable=SC2086
  ${MPIRUN:-} "$sbb" "${args[@]}" "$@" || failed+=("$name")
}

failed=()
styles_pinball="monolithic incremental modular layered sarsa"
styles_truck="$styles_pinball treegp_0adf_nowall treegp_0adf treegp_1adf treegp_2adf treegp_3adf treegp_4adf"
for domain in pinball truck; do
  styles="styles_$domain"
  for style in ${!styles}; do
    config="$root/experiments/$domain/$style.toml"
    [ -f "$config" ] || { echo "-- $domain/$style: no $config (not in this version): skipped"; continue; }
    extra=()
    if [ "$scale" = reduced ]; then
      case "$domain:$style" in
        truck:monolithic) extra=("${truck_reduced[@]}" --set phase.0.generations=200) ;;
        truck:sarsa) extra=(--set sarsa.episodes=5000) ;;
        truck:treegp*) extra=(--set treegp.population=200 --set treegp.generations=15
                              --set treegp.champion_candidates=20) ;;
        truck:*) extra=("${truck_reduced[@]}" --generations 100) ;;
        pinball:monolithic) extra=("${pinball_reduced[@]}" --set phase.0.generations=20) ;;
        pinball:sarsa) extra=(--set domain.plant=reference --set sarsa.episodes=300 --set evaluation.test=100) ;;
        pinball:*) extra=("${pinball_reduced[@]}" --generations 10) ;;
      esac
    fi
    batch "$config" "${extra[@]}"
  done
done

# Figure 5.8: a new level 1 against the alternate exit over the Layered
# batch's level 0 (same seed), so after the Layered batch.
mkdir -p "$out/batches"
layered="$(cd "$out/batches" && pwd)/pinball-layered/pinball-layered-seed{seed}.h5"
extra=(--set "phase.0.from=\"$layered\"")
[ "$scale" = reduced ] && extra+=("${pinball_reduced[@]}" --generations 10)
if [ -n "$dry" ]; then
  echo "-- pinball/alternate_goal: checked after the Layered batch exists (it loads its level 0)"
else
  batch "$root/experiments/pinball/alternate_goal.toml" "${extra[@]}"
fi

[ -n "$dry" ] && { [ ${#failed[@]} -eq 0 ] || { echo "reproduce.sh: refused: ${failed[*]}" >&2; exit 1; }; exit 0; }
# The transfer table (issue 11, section 3): at the reduced scale on 100
# fresh starts per champion and target, at thesis scale on the test sets.
transfer=(--transfer --sbb "$sbb")
[ "$scale" = reduced ] && transfer+=(--transfer-points 100)
/usr/bin/python3 "$root/experiments/scripts/report.py" "$out"/batches/* --out "$out/report" "${transfer[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "reproduce.sh: batches with failed trials: ${failed[*]} (run the same command again to retry)" >&2
  exit 1
fi
