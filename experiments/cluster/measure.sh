#!/bin/sh
# experiments/cluster/measure.sh: the figures of docs/performance.md,
# "Batches and MPI": interleaved rounds of
#   1. a batch of two truck trials: --jobs 2 x 1 thread, --jobs 1 x 2
#      threads, and --jobs 1 x 1 thread (one after the other);
#   2. one trial at Table 4.2 sizes (psize = hsize = 120) per domain and
#      plant: 1 rank x 1 thread, 1 rank x 2 threads, 2 ranks x 1 thread,
#      and two independent 1 x 1 runs at once ("pair": what two processes
#      that never talk get from this machine, the ceiling for 2 ranks),
#      timing the generations after the first (8,400 episodes each) from the
#      run file, the bytes per generation MPI reports and the ranks' busy
#      shares (the hand-out's balance, which the machine's speed does not
#      move);
# and at the end, per shape, the median over the rounds of the per-round
# ratios (the machine is shared: its speed drifts between runs, so a ratio
# is only taken within a round, and a single round is an anecdote).
# Usage: [PARTS="batch trial"] [GENS=3] [DOMAINS="truck/kinematic pinball/reference pinball/box2d"]
#        sh experiments/cluster/measure.sh BUILD_DIR OUT_DIR [ROUNDS]
set -eu
BUILD=${1:?build dir}; OUT=${2:?output dir}; ROUNDS=${3:-2}; PARTS=${PARTS:-batch trial}
GENS=${GENS:-3}
SBB="$BUILD/bin/sbb"
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$OUT"
: > "$OUT/results.tsv"   # round, what, shape, seconds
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
    secs=$(echo "$t1 - $t0" | bc)
    echo "round $r batch jobs $1 threads $2: $secs s"
    printf '%s\tbatch\tj%s-t%s\t%s\n' "$r" "$1" "$2" "$secs" >> "$OUT/results.tsv"
  done
  case " $PARTS " in *" trial "*) ;; *) continue ;; esac
  for cfg in ${DOMAINS:-truck/kinematic pinball/reference pinball/box2d}; do
    domain=${cfg%/*}; plant=${cfg#*/}; file=experiments/$domain/quick.toml
    TRIAL="-c $file --generations $GENS --set domain.plant=\"$plant\" --set sbb.psize=120 --set sbb.pgap=20 \
      --set sbb.hsize=120 --set sbb.hgap=60 $SMALL"
    for shape in "1 1" "1 2" "2 1" "pair 1"; do
      set -- $shape
      ranks=$1; threads=$2
      f="$OUT/trial-$domain-$plant-n$ranks-t$threads-r$r.h5"; rm -f "$f"
      bytes=""
      if [ "$ranks" = pair ]; then
        "$SBB" run $TRIAL --threads 1 --quiet --out "$f.b.h5" --overwrite > /dev/null &
        "$SBB" run $TRIAL --threads 1 --quiet --out "$f" > /dev/null
        wait
        secs=$(/usr/bin/python3 -c "import sys; print('%.3f' % ((float(sys.argv[1]) + float(sys.argv[2])) / 2))" \
               "$(gen_seconds "$f")" "$(gen_seconds "$f.b.h5")")
        echo "round $r trial $domain/$plant two 1 x 1 runs at once: $secs s per generation (each)"
        printf '%s\t%s/%s\tpair\t%s\n' "$r" "$domain" "$plant" "$secs" >> "$OUT/results.tsv"
        continue
      elif [ "$ranks" = 1 ]; then
        "$SBB" run $TRIAL --threads "$threads" --quiet --out "$f" > /dev/null
      else
        bytes=$(mpirun --oversubscribe -np "$ranks" "$SBB" run $TRIAL --threads "$threads" --out "$f" 2>&1 \
                | grep '^mpi:' || true)
      fi
      secs=$(gen_seconds "$f")
      echo "round $r trial $domain/$plant ranks $ranks threads $threads: $secs s per generation $bytes"
      printf '%s\t%s/%s\tn%s-t%s\t%s\n' "$r" "$domain" "$plant" "$ranks" "$threads" "$secs" >> "$OUT/results.tsv"
    done
  done
done
/usr/bin/python3 - "$OUT/results.tsv" <<'PY'
import sys, statistics
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
t = {(r, w, s): float(x) for r, w, s, x in rows}
for what in dict.fromkeys(w for _, w, _ in t):
    rounds = sorted({r for r, w, _ in t if w == what}, key=int)
    if what == "batch":   # speed-ups: a / b
        pairs = [("j1-t1", "j2-t1", 1, "--jobs 2 x 1 thread: speed-up over one after the other"),
                 ("j1-t2", "j2-t1", 1, "--jobs 2 x 1 thread: speed-up over --jobs 1 x 2 threads")]
    else:                 # efficiencies on 2 cores: a / (k b)
        pairs = [("n1-t1", "n1-t2", 2, "E, 1 rank x 2 threads"), ("n1-t1", "n2-t1", 2, "E, 2 ranks x 1 thread"),
                 ("n1-t1", "pair", 1, "E, two independent 1 x 1 runs at once (this machine's ceiling for 2 processes)")]
    for a, b, k, label in pairs:
        v = [t[(r, what, a)] / (k * t[(r, what, b)]) for r in rounds if (r, what, a) in t and (r, what, b) in t]
        if v:
            print("%s %s: median %.2f over %d rounds (%s)" % (what, label, statistics.median(v), len(v),
                  " ".join("%.2f" % x for x in v)))
PY
