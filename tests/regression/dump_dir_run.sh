#!/bin/sh
# `--dump-dir` / `--dump-steps` and `scarp dump-diff` work in `scarp run` as in `scarp cliffs`: the default case
# (cases/bp01.toml, the slope beach converted from Cliffs' example) dumps the same fields after every pass of its
# first two steps as the Cliffs run of the same inputs, bit for bit.
# Usage: dump_dir_run.sh SCARP PROJECT_DIR WORK_DIR
set -e
scarp=$1; project=$2; work=$3
rm -rf "$work" && mkdir -p "$work/cliffs"
"$scarp" run --quiet --dump-dir "$work/run" --dump-steps 1:2 --out "$work/run-output" "$project/cases/bp01.toml" >/dev/null
cd "$project/data/bp01_analytic_beach/cliffs_inputs"
"$scarp" cliffs --quiet --dump-dir "$work/cliffs-dump" --dump-steps 1:2 "$work/cliffs/slp" ./ 0 solitary.0185 \
  ./slpbeach_params.txt >/dev/null
test "$(ls "$work/run" | wc -l)" -eq 10  # 2 steps x (x-sweep: front, update, shore, edge, max)
"$scarp" dump-diff "$work/run" "$work/cliffs-dump"
