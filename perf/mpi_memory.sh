#!/usr/bin/env bash
# Peak memory per MPI rank (docs/mpi.md, perf/RESULTS.md "MPI"): the basin case of perf/mpi_scaling.sh run once on
# each number of ranks given (one thread per rank), each rank's peak RSS from /usr/bin/time, and the bytes per
# owned node (the largest rank's RSS over the largest block's owned nodes, from the log's block summary).
#   perf/mpi_memory.sh [N] [STEPS] [RANKS...]   (default: the 2048 x 2048 basin, 40 steps, 1 2 4 ranks)
# SCARP selects the binary; MODE=run runs the same case in native mode (`scarp run` of the case that
# `scarp convert-cliffs` writes from it: the same grid, its hump as a CF bottom deformation), MODE=cliffs (the
# default) `scarp cliffs`. Prints CSV: ranks,layout,max_rss_kb_per_rank,owned_nodes_largest,bytes_per_owned_node
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-2048} steps=${2:-40}
shift $(( $# > 2 ? 2 : $# ))
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(1 2 4)
scarp=${SCARP:-$here/build/scarp}
work=${WORK:-/tmp/scarp-mpi-memory}
d=$work/basin$n-$steps
mkdir -p "$d"
[ -f "$d/params.txt" ] || /usr/bin/python3 "$here/perf/basin_case.py" "$d" --n "$n" --steps "$steps" >/dev/null
mode=${MODE:-cliffs}
if [ "$mode" = run ]; then
  [ -f "$d/basin.toml" ] || (cd "$d" && "$scarp" convert-cliffs -o basin.toml ./B ./ 0 ic params.txt >/dev/null)
  command=(run --quiet basin.toml --out B-run) log=B-run/log.txt
else
  command=(cliffs --quiet ./B ./ 0 ic params.txt) log=B_log.txt
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
echo "ranks,layout,max_rss_kb_per_rank,owned_nodes_largest,bytes_per_owned_node"
for ranks in "${counts[@]}"; do
  rm -rf "$d"/B_* "$d"/B-run "$d"/rss.*
  (cd "$d" && mpiexec --oversubscribe --bind-to none -n "$ranks" \
     sh -c 'exec /usr/bin/time -f %M -o "rss.$OMPI_COMM_WORLD_RANK" "$0" "$@"' "$scarp" "${command[@]}" >/dev/null)
  rss=$(cat "$d"/rss.* | tr '\n' ' ' | sed 's/ $//')
  max=$(cat "$d"/rss.* | sort -n | tail -1)
  # "MPI: PXxPY blocks over N ranks, owned nodes per rank MIN .. MAX (...)"; one process owns every node.
  line=$(grep "^ *MPI: .* blocks over" "$d/$log" || true)
  layout=$(echo "$line" | sed -n 's/^ *MPI: \([0-9]*x[0-9]*\) blocks.*/\1/p')
  owned=$(echo "$line" | sed -n 's/.*\.\. \([0-9]*\) .*/\1/p')
  [ -n "$owned" ] || { layout=1x1; owned=$((n * n)); }
  echo "$ranks,${layout},$rss,$owned,$(( max * 1024 / owned ))"
done
