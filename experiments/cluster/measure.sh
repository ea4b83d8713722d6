#!/bin/sh
# experiments/cluster/measure.sh: the figures of docs/performance.md,
# "Batches and MPI": interleaved rounds of
#   1. a batch of two truck trials: --jobs 2 x 1 thread, --jobs 1 x 2
#      threads, and --jobs 1 x 1 thread (one after the other);
#   2. one trial at Table 4.2 sizes (psize = hsize = 120) per domain and
#      plant: 1 rank x 1 thread, 1 rank x 2 threads, 2 ranks x 1 thread,
#      timing the generations after the first (8,400 episodes each) from the
#      run file, and the bytes per generation MPI reports.
# Usage: [PARTS="batch trial"] [GENS=3] [DOMAINS="truck/kinematic pinball/reference pinball/box2d"]
#        sh experiments/cluster/measure.sh BUILD_DIR OUT_DIR [ROUNDS]
set -eu
BUILD=${1:?build dir}; OUT=${2:?output dir}; ROUNDS=${3:-2}; PARTS=${PARTS:-batch trial}
GENS=${GENS:-3}
SBB="$BUILD/bin/sbb"
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$OUT"
SMALL="--set evaluation.validation=50 --set evaluation.test=50"
gen_seconds() {  # mean seconds of the generations after the first of each phase
  /usr/bin/python3 - "$1" <<'PY'
import sys, h5py
g = h5py.File(sys.argv[1], "r")["generations"]
s, pg = g["seconds"][:], g["phase_generation"][:]
t = [x for x, p in zip(s, pg) if p > 0]
print("%.3f" % (sum(t) / len(t)))
PY
}
for r in $(seq 1 "$ROUNDS"); do
  case " $PARTS " in *" batch "*) ;; *) continue_batch=no ;; esac
  for shape in "2 1" "1 2" "1 1"; do
    [ "${continue_batch:-yes}" = no ] && break
    set -- $shape
    d="$OUT/batch-j$1-t$2-r$r"; rm -rf "$d"
    t0=$(date +%s.%N)
    "$SBB" batch -q -c experiments/truck/quick.toml --seeds 1-2 --generations 3 $SMALL \
      --jobs "$1" --threads "$2" --dir "$d" > /dev/null
    t1=$(date +%s.%N)
    echo "round $r batch jobs $1 threads $2: $(echo "$t1 - $t0" | bc) s"
  done
  case " $PARTS " in *" trial "*) ;; *) continue ;; esac
  for cfg in ${DOMAINS:-truck/kinematic pinball/reference pinball/box2d}; do
    domain=${cfg%/*}; plant=${cfg#*/}; file=experiments/$domain/quick.toml
    TRIAL="-c $file --generations $GENS --set domain.plant=\"$plant\" --set sbb.psize=120 --set sbb.pgap=20 \
      --set sbb.hsize=120 --set sbb.hgap=60 $SMALL"
    for shape in "1 1" "1 2" "2 1"; do
      set -- $shape
      ranks=$1; threads=$2
      f="$OUT/trial-$domain-$plant-n$ranks-t$threads-r$r.h5"; rm -f "$f"
      bytes=""
      if [ "$ranks" = 1 ]; then
        "$SBB" run $TRIAL --threads "$threads" --quiet --out "$f" > /dev/null
      else
        bytes=$(mpirun --oversubscribe -np "$ranks" "$SBB" run $TRIAL --threads "$threads" --out "$f" 2>&1 \
                | grep '^mpi:' || true)
      fi
      echo "round $r trial $domain/$plant ranks $ranks threads $threads: $(gen_seconds "$f") s per generation $bytes"
    done
  done
done
