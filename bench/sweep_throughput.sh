#!/usr/bin/env bash
# Sweep throughput (issue 18): `concord sweep`, which runs every case in one
# process, against GNU parallel running one `concord simulate` process per
# case over the same cases (`concord sweep --export-cases` writes them), at
# 1 and 2 processes. At 2: two shards of `concord sweep` in one folder, and
# `mpirun -np 2 concord-mpi sweep` (dynamic hand-out), against parallel -j2.
# Prints the wall times and the ratio parallel / concord (> 1: concord is
# faster). On demand, never in ctest:
#   bench/sweep_throughput.sh [BUILD_DIR] [MANIFEST] [REPEATS]
set -euo pipefail
build=$(realpath "${1:-build}")
manifest=$(realpath "${2:-problems/data/sweeps/ch6_safety_campaign_small.yaml}")
repeats=${3:-3}
if ! command -v parallel >/dev/null; then
  echo "GNU parallel is needed: apt-get install -y parallel" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/concord" sweep "$manifest" --out "$work/export" --export-cases >/dev/null
sed -i "s#^concord #$build/concord #" "$work/export/commands.txt"
cases=$(wc -l <"$work/export/commands.txt")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

now() { date +%s.%N; }
elapsed() { echo "$(now) - $1" | bc -l; }
best() { printf '%s\n' "$@" | sort -g | head -1; }

run_sweep1() { rm -rf "$work/s1"; "$build/concord" sweep "$manifest" --out "$work/s1" >/dev/null; }
run_sweep2() {
  rm -rf "$work/s2"
  "$build/concord" sweep "$manifest" --out "$work/s2" --shard 1/2 >/dev/null &
  "$build/concord" sweep "$manifest" --out "$work/s2" --shard 2/2 >/dev/null || true
  wait
  "$build/concord" sweep "$manifest" --out "$work/s2" >/dev/null  # the table
}
run_mpi2() {
  rm -rf "$work/m2"
  mpirun -np 2 --oversubscribe --mca btl self,vader "$build/concord-mpi" sweep "$manifest" --out "$work/m2" >/dev/null
}
run_parallel() {
  rm -rf "$work/export/runs"
  mkdir -p "$work/export/runs"
  (cd "$work/export" && parallel -j "$1" --halt never <commands.txt >/dev/null 2>&1 || true)
}

declare -A t
for name in sweep1 par1 sweep2 mpi2 par2; do t[$name]=""; done
for ((r = 0; r < repeats; ++r)); do
  s=$(now); run_sweep1; t[sweep1]+=" $(elapsed "$s")"
  s=$(now); run_parallel 1; t[par1]+=" $(elapsed "$s")"
  s=$(now); run_sweep2; t[sweep2]+=" $(elapsed "$s")"
  if [ -x "$build/concord-mpi" ]; then s=$(now); run_mpi2; t[mpi2]+=" $(elapsed "$s")"; fi
  s=$(now); run_parallel 2; t[par2]+=" $(elapsed "$s")"
done
cmp "$work/s1/results.csv" "$work/s2/results.csv"
[ -x "$build/concord-mpi" ] && cmp "$work/s1/results.csv" "$work/m2/results.csv"

b() { best ${t[$1]}; }
printf 'sweep throughput: %s, %d cases, best of %d\n' "$(basename "$manifest")" "$cases" "$repeats"
printf '%-42s %9s %9s\n' "runner" "wall s" "cases/s"
for name in sweep1 par1 sweep2 mpi2 par2; do
  [ -z "${t[$name]}" ] && continue
  case $name in
    sweep1) label="concord sweep, 1 process" ;;
    par1) label="parallel -j1 concord simulate" ;;
    sweep2) label="concord sweep, 2 shards" ;;
    mpi2) label="mpirun -np 2 concord-mpi sweep" ;;
    par2) label="parallel -j2 concord simulate" ;;
  esac
  printf '%-42s %9.2f %9.1f\n' "$label" "$(b $name)" "$(echo "$cases / $(b $name)" | bc -l)"
done
printf 'ratio parallel/concord at 1 process: %.2f\n' "$(echo "$(b par1) / $(b sweep1)" | bc -l)"
printf 'ratio parallel/concord at 2 processes (shards): %.2f\n' "$(echo "$(b par2) / $(b sweep2)" | bc -l)"
[ -n "${t[mpi2]}" ] && printf 'ratio parallel/concord at 2 processes (MPI): %.2f\n' "$(echo "$(b par2) / $(b mpi2)" | bc -l)"
