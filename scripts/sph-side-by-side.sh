#!/bin/bash
# The SPH's cost, two binaries side by side on this machine: the real run (the
# standing wave at H/dx = 300 to t = 0.05 s) and nwt bench (100,000 particles, 20 RK4
# steps), both on 2 threads, the binaries alternated within each rep.
#
#   scripts/sph-side-by-side.sh OLD_BINARY NEW_BINARY [REPS] [SCRATCH_DIR]
#
# Build the old binary in a worktree (git worktree add /tmp/old <commit>; cargo build
# --release there) and copy both binaries out of target/ first, so that a rebuild
# during the script does not change them.
set -euo pipefail
OLD=$1; NEW=$2; REPS=${3:-2}; OUT=${4:-/tmp/sph-side-by-side}
mkdir -p "$OUT"
echo "cpu: $(lscpu | grep 'Model name' | sed 's/.*: *//'), $(nproc) cores; $(date -u +%FT%TZ); load: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$REPS"); do
  for B in "$OLD" "$NEW"; do
    n=$(basename "$B")
    rm -rf "$OUT/run-$n"
    "$B" run standing_wave --solver sph --resolution 300 --t-end 0.05 --threads 2 --out "$OUT/run-$n" > /dev/null 2>&1
    w=$(python3 -c "import json;d=json.load(open('$OUT/run-$n/summary.json'));print(d['us_per_particle_step'], d['wall_time'], d['steps'], d['particles'])")
    echo "run   $n rep $r: us per particle-step, wall, steps, particles: $w; load $(cut -d' ' -f1 /proc/loadavg)"
    b=$("$B" bench --threads 2 --particles 100000 --steps 20 | sed -E 's/.* ([0-9.]+) us per particle per RK4 step.*/\1/')
    echo "bench $n rep $r: $b us per particle per RK4 step; load $(cut -d' ' -f1 /proc/loadavg)"
  done
done
