#!/usr/bin/env bash
# fuzz/make_runfile_seeds.sh SBB OUTDIR: writes the seed corpus of
# runfile_fuzz into OUTDIR: real run files made by the `sbb` program SBB
# from fuzz/runfile_seed.toml (a complete run; one stopped by SIGINT after
# its first checkpoints, so incomplete and resumable), plus inputs that stop
# at the first checks (an empty file, text, an HDF5 file that is no run
# file). Run files are ~400 KB (HDF5 metadata), so they are made, not stored.
set -euo pipefail
sbb=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$sbb" run -q -c "$here/runfile_seed.toml" --out complete.h5 > /dev/null
# Stopped: SIGINT once the file holds two generation rows.
"$sbb" run -q -c "$here/runfile_seed.toml" --set phase.1.generations=2000 --out partial.h5 \
  > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [[ -f partial.h5 ]] && h5dump -H partial.h5 2>/dev/null | grep -q 'generation_rows' && break
  sleep 0.05
done
kill -INT "$pid"
wait "$pid" || true
cp complete.h5 partial.h5 "$out/"
: > "$out/empty"
echo "not a run file" > "$out/text"
/usr/bin/python3 -c "
import h5py, sys
with h5py.File(sys.argv[1], 'w') as f:
    f.attrs['layout_version'] = 1
    f.attrs['program'] = 'sbb-testbed'
" "$out/not_a_run.h5"
ls -l "$out"
