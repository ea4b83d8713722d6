#!/bin/bash
# experiments/cluster/batch.slurm: the thesis's 60-trial batches on a Slurm
# cluster (docs/cluster.md). One MPI rank per node, one trial per core of
# it; rank 0 hands the trials out and writes DIR/batch.toml. Submit again
# (or let --requeue do it) after the time limit: the batch continues.
#
#   sbatch experiments/cluster/batch.slurm                  # the four truck styles
#   sbatch --export=ALL,DOMAIN=pinball experiments/cluster/batch.slurm
#
#SBATCH --job-name=sbb-batch
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120
#SBATCH --requeue
#SBATCH --output=sbb-batch-%j.out
set -euo pipefail

DOMAIN=${DOMAIN:-truck}
SEEDS=${SEEDS:-1-60}
DIR=${DIR:-$HOME/sbb-runs/$DOMAIN}          # on a file system every node sees
SBB=${SBB:-$SLURM_SUBMIT_DIR/build/bin/sbb}
cd "$SLURM_SUBMIT_DIR"

# One thread per trial, one trial per core (docs/performance.md, "Batches").
export OMP_NUM_THREADS=1
srun --mpi=pmix --kill-on-bad-exit=0 "$SBB" batch \
    -c "experiments/$DOMAIN/monolithic.toml" -c "experiments/$DOMAIN/incremental.toml" \
    -c "experiments/$DOMAIN/modular.toml" -c "experiments/$DOMAIN/layered.toml" \
    --seeds "$SEEDS" --dir "$DIR" --jobs "$SLURM_CPUS_PER_TASK" --threads 1 --quiet
# (or: mpirun -np "$SLURM_NTASKS" --map-by ppr:1:node "$SBB" batch ...)
