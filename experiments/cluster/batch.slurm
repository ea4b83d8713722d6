#!/bin/bash
# experiments/cluster/batch.slurm: the thesis's 60-trial batches on a Slurm
# cluster (docs/cluster.md). One MPI rank per node, one trial per core of
# it; rank 0 hands the trials out and writes DIR/batch.toml. Before the time
# limit Slurm sends SIGTERM (--signal): the batch checkpoints its trials and
# stops, and this script requeues its own job (same job id, output appended)
# while trials are left; the next start continues the batch.
#
#   sbatch experiments/cluster/batch.slurm                  # the four truck styles
#   sbatch --export=ALL,DOMAIN=pinball experiments/cluster/batch.slurm
#   sbatch --export=ALL,LAUNCH=mpirun --signal=B:TERM@120 experiments/cluster/batch.slurm
#
# Environment (all optional):
#   DOMAIN        truck or pinball: the four styles of experiments/DOMAIN/
#   CONFIGS       the configurations instead (space-separated paths)
#   SEEDS         seed list (1-60)
#   DIR           the batch's folder, on a file system every node sees
#   SBB           the sbb binary (the submit folder's build/bin/sbb)
#   SBB_ARGS      more `sbb batch` options, e.g. "--generations 5 --set sbb.psize=60"
#   LAUNCH        srun (srun --mpi=$MPI, the default) or mpirun (Open MPI's
#                 mpirun inside the allocation; submit it with
#                 --signal=B:TERM@120: there is no job step to signal)
#   MPI           srun's MPI plugin (pmix: `srun --mpi=list` names the others)
#   MAX_REQUEUES  requeue at most this many times (20)
#
#SBATCH --job-name=sbb-batch
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=sbb-batch-%j.out
set -euo pipefail

DOMAIN=${DOMAIN:-truck}
CONFIGS=${CONFIGS:-"experiments/$DOMAIN/monolithic.toml experiments/$DOMAIN/incremental.toml
                    experiments/$DOMAIN/modular.toml experiments/$DOMAIN/layered.toml"}
SEEDS=${SEEDS:-1-60}
DIR=${DIR:-$HOME/sbb-runs/$DOMAIN}
SBB=${SBB:-$SLURM_SUBMIT_DIR/build/bin/sbb}
SBB_ARGS=${SBB_ARGS:-}
LAUNCH=${LAUNCH:-srun}
MPI=${MPI:-pmix}
MAX_REQUEUES=${MAX_REQUEUES:-20}
restart=${SLURM_RESTART_COUNT:-0}
cd "$SLURM_SUBMIT_DIR"

args=()
for c in $CONFIGS; do args+=(-c "$c"); done
# shellcheck disable=SC2206  # SBB_ARGS is a list of words on purpose
args+=(--seeds "$SEEDS" --dir "$DIR" --jobs "$SLURM_CPUS_PER_TASK" --threads 1 --quiet $SBB_ARGS)

# One thread per trial, one trial per core (docs/performance.md, "Batches").
export OMP_NUM_THREADS=1
case $LAUNCH in
  srun) launch=(srun "--mpi=$MPI" --kill-on-bad-exit=0 "$SBB" batch "${args[@]}") ;;
  # --bind-to none: the rank's trials use all of its node's cores (mpirun
  # would bind a rank to one core).
  mpirun) launch=(mpirun -np "$SLURM_NTASKS" --map-by "ppr:${SLURM_NTASKS_PER_NODE:-1}:node" --bind-to none
                  "$SBB" batch "${args[@]}") ;;
  *) echo "batch.slurm: LAUNCH is '$LAUNCH': srun or mpirun" >&2; exit 2 ;;
esac
echo "batch.slurm: job $SLURM_JOB_ID start $((restart + 1)) on $SLURM_JOB_NODELIST: ${launch[*]}"

# A SIGTERM to this shell (--signal=B:TERM@...) goes on to the launcher,
# which passes it to every rank; one to the job step reaches the ranks
# directly. Either way each rank checkpoints its trials and exits.
launcher=""
forward() { echo "batch.slurm: SIGTERM: stopping the batch"; [[ -z $launcher ]] || kill -TERM "$launcher" 2>/dev/null || true; }
trap forward TERM
"${launch[@]}" &
launcher=$!
status=0
while :; do
  wait "$launcher" && status=0 || status=$?
  kill -0 "$launcher" 2>/dev/null || break   # still running: wait was cut short by the trap
done
trap - TERM

# The manifest, not the launcher's exit code (mpirun has its own), says
# whether trials are left; the job's state whether Slurm is ending it
# (scancel: CANCELLED, not requeued) or only warned it of its time limit.
left=$("$SBB" batch --status "$DIR" --json | grep -cE '"state": "(pending|running)"' || true)
state=$(squeue --noheader --jobs="$SLURM_JOB_ID" --format=%T 2>/dev/null || true)
echo "batch.slurm: launcher exit $status; $left trials left; job $state"
if [[ $left -gt 0 && $state == RUNNING ]]; then
  if [[ $restart -ge $MAX_REQUEUES ]]; then
    echo "batch.slurm: requeued $restart times already (MAX_REQUEUES); submit again to continue" >&2
    exit 1
  fi
  echo "batch.slurm: requeueing job $SLURM_JOB_ID: the next start continues the batch"
  scontrol requeue "$SLURM_JOB_ID"
  exit 0
fi
exit "$status"
