#!/bin/bash
# The ranks' speed check (docs/results/ranks.md): on the benchmark bed and, given a scene
# and its settled bed, on that bed, 1 process x 2 threads against 2 ranks x 1 thread,
# alternating, twice; `meniscus bench dem` before and after.
#
#   scripts/ranks_speed.sh [MENISCUS] [SCENE.toml SETTLED.ckpt]
#
# MENISCUS is a build with --features mpi (default target/release/meniscus).
set -u
M=${1:-target/release/meniscus}
SCENE=${2:-}
BED=${3:-}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Open MPI binds each of at most two ranks to a core: a rank's threads would share it
BIND="--bind-to none"
date
$M bench dem --warmup 1000 --steps 5000 2>&1 | grep "thread(s), dry"
for rep in 1 2; do
  echo "== benchmark bed, round $rep"
  RAYON_NUM_THREADS=2 mpirun -np 1 $BIND $M bench ranks --warmup 1000 --steps 5000
  RAYON_NUM_THREADS=1 mpirun -np 2 $BIND $M bench ranks --warmup 1000 --steps 5000
  RAYON_NUM_THREADS=1 mpirun -np 1 $BIND $M bench ranks --warmup 1000 --steps 5000
done
if [ -n "$SCENE" ]; then
  for rep in 1 2; do
    echo "== $SCENE, round $rep"
    for np in 1 2; do
      RAYON_NUM_THREADS=$((3 - np)) mpirun -np $np $BIND $M bench ranks --mix-scene "$SCENE" \
        --bed "$BED" --warmup 500 --steps 2000
    done
  done
fi
$M bench dem --warmup 1000 --steps 5000 2>&1 | grep "thread(s), dry"
date
