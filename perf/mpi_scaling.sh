#!/usr/bin/env bash
# MPI scaling on this machine (docs/mpi.md, perf/RESULTS.md "MPI"): one case run as 1 rank x 1 thread, 1 rank x 2
# threads and 2 ranks x 1 thread, alternating, ROUNDS times; per run the time loop's wall time (the log's "s in
# the time loop"), each rank's peak RSS and rank 0's halo traffic line.
#   perf/mpi_scaling.sh [N] [STEPS] [ROUNDS]      (default: the 2048 x 2048 basin of perf/basin_case.py, 40 steps, 3)
# Prints CSV: config,round,wall_s,max_rss_kb_per_rank,halo
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-2048} steps=${2:-40} rounds=${3:-3}
scarp=${SCARP:-$here/build/scarp}
work=${WORK:-/tmp/scarp-mpi-scaling}
d=$work/basin$n-$steps
mkdir -p "$d"
[ -f "$d/params.txt" ] || /usr/bin/python3 "$here/perf/basin_case.py" "$d" --n "$n" --steps "$steps" >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "config,round,wall_s,max_rss_kb_per_rank,halo"
for ((r = 1; r <= rounds; ++r)); do
  for cfg in 1x1 1x2 2x1; do
    ranks=${cfg%x*} threads=${cfg#*x}
    rm -f "$d"/B_* "$d"/rss.*
    (cd "$d" && OMP_NUM_THREADS=$threads mpiexec --oversubscribe --bind-to none -n "$ranks" \
       sh -c 'exec /usr/bin/time -f %M -o "rss.$OMPI_COMM_WORLD_RANK" "$0" cliffs --quiet ./B ./ 0 ic params.txt' \
       "$scarp" >/dev/null)
    wall=$(grep -o "[0-9.]* s in the time loop" "$d/B_log.txt" | cut -d' ' -f1)
    rss=$(cat "$d"/rss.* | tr '\n' ' ' | sed 's/ $//')
    halo=$(grep "^MPI: rank" "$d/B_log.txt" | sed 's/^MPI: //; s/,/;/g' || true)
    echo "ranks ${ranks} x threads ${threads},$r,$wall,$rss,$halo"
  done
done
