#!/bin/bash
# experiments/reproduce.sh: the thesis's experiments (Chapter 5, Appendix A)
# and their report in one command.
#
#   experiments/reproduce.sh --scale pilot|reduced|thesis [--families] [--jobs N] [--out DIR] [--seeds LIST]
#
# Runs one `sbb batch` per experiment configuration (a folder each under
# DIR/batches/, so each batch's manifest names one experiment), then
# experiments/scripts/report.py over all of them into DIR/report/. Running it
# again continues where it stopped (`sbb batch` resumes its trials).
#
#   --scale pilot     every style of both domains, every baseline, the pinball
#                     alternate goal (Figure 5.8) and alternate world (5.2.8):
#                     the sizes of the PILOT table below, per experiment
#   --scale reduced   the same experiments, seeds 1-5, populations and
#                     generations cut down (docs/reproduction.md)
#   --scale thesis    Table 4.2's parameters, seeds 1-60: for a cluster
#   --families        also the families of docs/reproduction.md ("Families"):
#                     pinball on Box2D, Sarsa's training episodes and starts,
#                     tree GP's selection and jackknife penalty, Eq. 5.1's
#                     angle; each at its twin's sizes, reported beside it
#   --jobs N          trials at once (default: sbb batch's own default)
#   --out DIR         default runs/reproduce-SCALE
#   --seeds LIST      override the seed list (sbb batch's forms: 1-60, 1,3,9)
#   --dry-run         check every batch (sbb batch --dry-run) and stop
#
# Environment: SBB names the sbb binary (default build/bin/sbb); MPIRUN, if
# set, prefixes every batch (e.g. MPIRUN="mpirun -np 16" spreads each batch's
# trials over 16 ranks, docs/cluster.md).
set -euo pipefail

# ============================================================================
# PILOT SIZES: the one place that sets --scale pilot (docs/reproduction.md).
# One entry per experiment (DOMAIN:STYLE, the file experiments/DOMAIN/STYLE.toml);
# the value is what `sbb batch` gets after the file (--set KEY=VALUE,
# --generations N). A family file runs at its twin's entry. Placeholders:
# today's reduced sizes, seeds 1-10; the lead sets them from measurements.
pilot_seeds="1-10"
declare -A PILOT=(
  [pinball:monolithic]="--set sbb.psize=30 --set sbb.pgap=6 --set sbb.hsize=30 --set sbb.hgap=15 --set evaluation.validation=50 --set evaluation.test=100 --set domain.eval_budget=2000 --set phase.0.generations=20"
  [pinball:incremental]="--set sbb.psize=30 --set sbb.pgap=6 --set sbb.hsize=30 --set sbb.hgap=15 --set evaluation.validation=50 --set evaluation.test=100 --set domain.eval_budget=2000 --generations 10"
  [pinball:modular]="--set sbb.psize=30 --set sbb.pgap=6 --set sbb.hsize=30 --set sbb.hgap=15 --set evaluation.validation=50 --set evaluation.test=100 --set domain.eval_budget=2000 --generations 10"
  [pinball:layered]="--set sbb.psize=30 --set sbb.pgap=6 --set sbb.hsize=30 --set sbb.hgap=15 --set evaluation.validation=50 --set evaluation.test=100 --set domain.eval_budget=2000 --generations 10"
  [pinball:alternate_goal]="--set sbb.psize=30 --set sbb.pgap=6 --set sbb.hsize=30 --set sbb.hgap=15 --set evaluation.validation=50 --set evaluation.test=100 --set domain.eval_budget=2000 --generations 10"
  [pinball:sarsa]="--set sarsa.episodes=300 --set evaluation.test=100"
  [truck:monolithic]="--set sbb.psize=60 --set sbb.pgap=10 --set sbb.hsize=60 --set sbb.hgap=30 --set evaluation.validation=200 --set phase.0.generations=200"
  [truck:incremental]="--set sbb.psize=60 --set sbb.pgap=10 --set sbb.hsize=60 --set sbb.hgap=30 --set evaluation.validation=200 --generations 100"
  [truck:modular]="--set sbb.psize=60 --set sbb.pgap=10 --set sbb.hsize=60 --set sbb.hgap=30 --set evaluation.validation=200 --generations 100"
  [truck:layered]="--set sbb.psize=60 --set sbb.pgap=10 --set sbb.hsize=60 --set sbb.hgap=30 --set evaluation.validation=200 --generations 100"
  [truck:sarsa]="--set sarsa.episodes=5000"
  [truck:treegp_0adf_nowall]="--set treegp.population=200 --set treegp.generations=15 --set treegp.champion_candidates=20"
  [truck:treegp_0adf]="--set treegp.population=200 --set treegp.generations=15 --set treegp.champion_candidates=20"
  [truck:treegp_1adf]="--set treegp.population=200 --set treegp.generations=15 --set treegp.champion_candidates=20"
  [truck:treegp_2adf]="--set treegp.population=200 --set treegp.generations=15 --set treegp.champion_candidates=20"
  [truck:treegp_3adf]="--set treegp.population=200 --set treegp.generations=15 --set treegp.champion_candidates=20"
  [truck:treegp_4adf]="--set treegp.population=200 --set treegp.generations=15 --set treegp.champion_candidates=20"
)
# ============================================================================

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
sbb="${SBB:-$root/build/bin/sbb}"
scale="" jobs="" out="" seeds="" dry="" families=""
usage() { sed -n '2,29p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-0}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --scale) scale="${2:-}"; shift 2 ;;
    --jobs) jobs="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --seeds) seeds="${2:-}"; shift 2 ;;
    --families) families=1; shift ;;
    --dry-run) dry=1; shift ;;
    -h|--help) usage 0 ;;
    *) echo "reproduce.sh: unknown argument '$1'" >&2; usage 2 ;;
  esac
done
case "$scale" in
  pilot) seeds="${seeds:-$pilot_seeds}" ;;
  reduced) seeds="${seeds:-1-5}" ;;
  thesis) seeds="${seeds:-1-60}" ;;
  *) echo "reproduce.sh: --scale must be 'pilot', 'reduced' or 'thesis' (got '${scale}')" >&2; exit 2 ;;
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
truck_reduced="--set sbb.psize=60 --set sbb.pgap=10 --set sbb.hsize=60 --set sbb.hgap=30 --set evaluation.validation=200"
pinball_reduced="--set sbb.psize=30 --set sbb.pgap=6 --set sbb.hsize=30 --set sbb.hgap=15 --set evaluation.validation=50 --set evaluation.test=100 --set domain.eval_budget=2000"
reduced_sizes() {  # DOMAIN:STYLE -> the reduced scale's arguments
  case "$1" in
    truck:monolithic) echo "$truck_reduced --set phase.0.generations=200" ;;
    truck:sarsa) echo "--set sarsa.episodes=5000" ;;
    truck:treegp*) echo "--set treegp.population=200 --set treegp.generations=15 --set treegp.champion_candidates=20" ;;
    truck:*) echo "$truck_reduced --generations 100" ;;
    pinball:monolithic) echo "$pinball_reduced --set phase.0.generations=20" ;;
    pinball:sarsa) echo "--set sarsa.episodes=300 --set evaluation.test=100" ;;
    pinball:*) echo "$pinball_reduced --generations 10" ;;
  esac
}
# The scale's arguments of experiment DOMAIN:STYLE, less the --set of the
# keys named after it (a family's own keys: its file sets them).
sizes() {
  local key="$1"; shift
  local words=()
  case "$scale" in
    pilot) read -ra words <<< "${PILOT[$key]:-}" ;;
    reduced) read -ra words <<< "$(reduced_sizes "$key")" ;;
  esac
  local i=0 keep=()
  while [ $i -lt ${#words[@]} ]; do
    local w="${words[$i]}"
    if [ "$w" = --set ] && [ $((i + 1)) -lt ${#words[@]} ]; then
      local kv="${words[$((i + 1))]}" drop=""
      for k in "$@"; do [ "${kv%%=*}" = "$k" ] && drop=1; done
      [ -z "$drop" ] && keep+=(--set "$kv")
      i=$((i + 2))
    else
      keep+=("$w"); i=$((i + 1))
    fi
  done
  printf '%s\n' "${keep[@]}"
}

# One batch: config file, then the scale's extra arguments. Its folder is the
# file's path under experiments/ (pinball/box2d/layered.toml: pinball-box2d-layered).
batch() {
  local config="$1"; shift
  local rel="${config#"$root/experiments/"}"
  local name="${rel%.toml}"; name="${name//\//-}"
  local dir="$out/batches/$name"
  mkdir -p "$dir"
  local args=(batch --config "$config" --seeds "$seeds" --dir "$dir")
  [ -n "$jobs" ] && args+=(--jobs "$jobs")
  [ -n "$dry" ] && args+=(--dry-run)
  echo "== $name: $seeds -> $dir"
  # shellcheck disable=SC2086
  ${MPIRUN:-} "$sbb" "${args[@]}" "$@" || failed+=("$name")
}
# An experiment file at its scale: FILE, its sizes' entry, the keys it owns.
run_experiment() {
  local config="$1" key="$2"; shift 2
  [ -f "$config" ] || { echo "-- ${config#"$root/"}: not in this version: skipped"; return; }
  local extra=()
  mapfile -t extra < <(sizes "$key" "$@")
  batch "$config" "${extra[@]}"
}

failed=()
styles_pinball="monolithic incremental modular layered sarsa"
styles_truck="$styles_pinball treegp_0adf_nowall treegp_0adf treegp_1adf treegp_2adf treegp_3adf treegp_4adf"
for domain in pinball truck; do
  styles="styles_$domain"
  for style in ${!styles}; do
    run_experiment "$root/experiments/$domain/$style.toml" "$domain:$style"
  done
done
# Section 5.2.8: the four styles on the alternate world, at their sizes.
for style in monolithic incremental modular layered; do
  run_experiment "$root/experiments/pinball/alternate_world/$style.toml" "pinball:$style"
done

# The families (docs/reproduction.md, "Families"): FILE under experiments/,
# its twin's sizes' entry, the keys the family owns (not overridden).
FAMILIES=(
  "pinball/box2d/monolithic.toml pinball:monolithic domain.plant"
  "pinball/box2d/incremental.toml pinball:incremental domain.plant"
  "pinball/box2d/modular.toml pinball:modular domain.plant"
  "pinball/box2d/layered.toml pinball:layered domain.plant"
  "pinball/box2d/sarsa.toml pinball:sarsa domain.plant"
  "pinball/sensitivity/sarsa_episodes100.toml pinball:sarsa sarsa.episodes"
  "pinball/sensitivity/sarsa_episodes300.toml pinball:sarsa sarsa.episodes"
  "pinball/sensitivity/sarsa_maze_start.toml pinball:sarsa sarsa.points"
  "pinball/sensitivity/sarsa_episodes100_maze_start.toml pinball:sarsa sarsa.episodes sarsa.points"
  "pinball/sensitivity/sarsa_episodes300_maze_start.toml pinball:sarsa sarsa.episodes sarsa.points"
  "truck/sensitivity/treegp_0adf_tournament7.toml truck:treegp_0adf treegp.selection treegp.tournament_size"
  "truck/sensitivity/treegp_0adf_jackknife20000.toml truck:treegp_0adf treegp.jackknife_error"
  "truck/sensitivity/treegp_0adf_tournament7_jackknife20000.toml truck:treegp_0adf treegp.selection treegp.tournament_size treegp.jackknife_error"
  "truck/sensitivity/treegp_0adf_nowall_tournament7.toml truck:treegp_0adf_nowall treegp.selection treegp.tournament_size"
  "truck/sensitivity/treegp_0adf_nowall_jackknife20000.toml truck:treegp_0adf_nowall treegp.jackknife_error"
  "truck/sensitivity/treegp_0adf_nowall_tournament7_jackknife20000.toml truck:treegp_0adf_nowall treegp.selection treegp.tournament_size treegp.jackknife_error"
  "truck/sensitivity/treegp_0adf_constant.toml truck:treegp_0adf treegp.ephemeral_constant"
  "truck/sensitivity/treegp_0adf_nowall_constant.toml truck:treegp_0adf_nowall treegp.ephemeral_constant"
  "truck/sensitivity/monolithic_theta180.toml truck:monolithic domain.spatiotemporal_theta_deg"
  "truck/sensitivity/incremental_theta180.toml truck:incremental domain.spatiotemporal_theta_deg"
  "truck/sensitivity/modular_theta180.toml truck:modular domain.spatiotemporal_theta_deg"
  "truck/sensitivity/layered_theta180.toml truck:layered domain.spatiotemporal_theta_deg"
)
if [ -n "$families" ]; then
  for entry in "${FAMILIES[@]}"; do
    read -ra f <<< "$entry"
    run_experiment "$root/experiments/${f[0]}" "${f[@]:1}"
  done
fi

# Figure 5.8: a new level 1 against the alternate exit over the Layered
# batch's level 0 (same seed), so after the Layered batch.
mkdir -p "$out/batches"
layered="$(cd "$out/batches" && pwd)/pinball-layered/pinball-layered-seed{seed}.h5"
if [ -n "$dry" ]; then
  echo "-- pinball/alternate_goal: checked after the Layered batch exists (it loads its level 0)"
else
  mapfile -t extra < <(sizes pinball:alternate_goal)
  batch "$root/experiments/pinball/alternate_goal.toml" --set "phase.0.from=\"$layered\"" "${extra[@]}"
fi

[ -n "$dry" ] && { [ ${#failed[@]} -eq 0 ] || { echo "reproduce.sh: refused: ${failed[*]}" >&2; exit 1; }; exit 0; }
# The transfer table (issue 11, section 3): at the reduced and pilot scales
# on 100 fresh starts per champion and target, at thesis scale on the test sets.
transfer=(--transfer --sbb "$sbb")
[ "$scale" != thesis ] && transfer+=(--transfer-points 100)
/usr/bin/python3 "$root/experiments/scripts/report.py" "$out"/batches/* --out "$out/report" "${transfer[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "reproduce.sh: batches with failed trials: ${failed[*]} (run the same command again to retry)" >&2
  exit 1
fi
