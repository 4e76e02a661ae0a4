#!/bin/bash
# perf/side_by_side.sh — scarp vs the original Cliffs, side by side on one machine, alternating runs
# (perf/RESULTS.md, "Side by side with the original Cliffs").
#
#   perf/side_by_side.sh WORK REPS CASES PROGRAM...
#     WORK     scratch directory (cases are written there)
#     REPS     alternating rounds (each round runs every program once per case)
#     CASES    comma-separated: ok30 (BP9 root grid OK30, Cliffs' parameters, 1800 steps; ok30:STEPS the same
#              with STEPS steps), basinN[:STEPS]
#              (perf/basin_case.py: N x N basin with beach, island and friction)
#     PROGRAM  label=command, e.g. cliffs=.cliffs-reference/cliffs  scarp=build/scarp
#              "scarp1=env OMP_NUM_THREADS=1 build/scarp"  "ocl=build/scarp --backend opencl" (a scarp
#              command gets "cliffs --quiet" after the program); OMP_NUM_THREADS is taken from the environment
# Prints one CSV line per run: case,program,round,wall_s,max_rss_kb; compare with the medians.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
work=$1; reps=$2; cases=$3; shift 3
mkdir -p "$work"
prepare() {  # case -> directory with the inputs; echoes "dir title bprefix aprefix params"
  local c=$1 d
  case $c in
    ok30|ok30:*)  # ok30:STEPS: Cliffs' parameter file with the step count (line 11) replaced
      local g=$here/data/bp09_okushiri/cliffs_grids params=$here/data/bp09_okushiri/cliffs_grids/paramsOK30s.txt
      d=$work/$c; mkdir -p "$d"
      cp -n "$here/data/bp09_okushiri/bottomdefBP9_h.nc" "$d/" 2>/dev/null || true
      if [[ $c == ok30:* ]]; then
        mkdir -p "$d/params"
        for f in "$g"/*.nc; do ln -sf "$f" "$d/params/"; done
        sed "11s/^[0-9]*/${c#ok30:}/" "$g/paramsOK30s.txt" > "$d/params/paramsOK30s.txt"
        params=$d/params/paramsOK30s.txt
      fi
      echo "$d OK30 0 bottomdefBP9 $params" ;;
    basin*)
      local spec=${c#basin} n steps
      n=${spec%%:*}; steps=60; [[ $spec == *:* ]] && steps=${spec##*:}
      d=$work/$c; mkdir -p "$d"
      [ -f "$d/params.txt" ] || /usr/bin/python3 "$here/perf/basin_case.py" "$d" --n "$n" --steps "$steps"
      echo "$d B 0 ic $d/params.txt" ;;
  esac
}
echo "case,program,round,wall_s,max_rss_kb"
IFS=, read -ra list <<< "$cases"
for ((r = 1; r <= reps; ++r)); do
  for c in "${list[@]}"; do
    read -r dir title bp ap params < <(prepare "$c")
    for prog in "$@"; do
      label=${prog%%=*}; cmd=${prog#*=}
      run=$dir/run_$label; rm -rf "$run"; mkdir -p "$run"
      for f in "$dir"/*.nc; do ln -s "$f" "$run/"; done
      if [[ $cmd == *scarp* ]]; then  # "[env ...] PATH/scarp [options]" -> "... PATH/scarp cliffs --quiet [options]"
        cmd=$(echo "$cmd" | sed -E 's#(^|[ ])([^ ]*scarp)( |$)#\1\2 cliffs --quiet\3#')
      fi
      out=$( { /usr/bin/time -f "%e %M" $cmd "$run/$title" "$run/" "$bp" "$ap" "$params" >/dev/null 2>"$run/stderr"; } 2>&1; tail -1 "$run/stderr")
      echo "$c,$label,$r,$(echo "$out" | tail -1 | tr ' ' ',')"
    done
  done
done
