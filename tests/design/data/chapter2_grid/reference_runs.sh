#!/bin/sh
# Reference verdicts for the Chapter 2 grid (README.md): CSDP 6.2 (Debian
# coinor-csdp) and SDPA 7.3.16 (Debian sdpa) on every .dat-s file here.
#   sh reference_runs.sh > references.tsv
# CSDP's primal is SDPA's dual: CSDP's "dual infeasible" (exit 2) is the SDPA
# primal's infeasibility, and its dual objective is cᵀy. CSDP's "Partial
# Success" (exit 3: reduced accuracy) is kept apart as "partial": on (2.19)
# at (0.8, 1), proven infeasible (tests/design/theorem_2_1_test.cc), CSDP
# ends with it. SDPA's pdFEAS (feasible pair, gap above its tolerance) is
# counted as optimal.
set -u
tmp=$(mktemp -d)
printf '# file\tcsdp\tcsdp_objective\tsdpa\tsdpa_objective\t(csdp exit, sdpa phase)\n'
printf 'file\tcsdp\tcsdp_objective\tsdpa\tsdpa_objective\tnote\n'
for f in *.dat-s; do
  out=$(csdp "$f" 2>&1); code=$?
  cobj=$(printf '%s\n' "$out" | sed -n 's/^Dual objective value: *//p' | head -1)
  case $code in
    0) cv=optimal ;;
    3) cv=partial ;;
    2) cv=infeasible; cobj=- ;;
    *) cv=csdp_exit_$code; cobj=- ;;
  esac
  [ -n "$cobj" ] || cobj=-
  sdpa -ds "$f" -o "$tmp/out" > /dev/null 2>&1
  phase=$(sed -n "s/^phase.value *= *//p" "$tmp/out" | head -1 | tr -d " ")
  sobj=$(sed -n 's/^objValPrimal *= *//p' "$tmp/out" | head -1)
  case $phase in
    pdOPT|pdFEAS) sv=optimal ;;
    pINF_dFEAS|dUNBD|pINF) sv=infeasible; sobj=- ;;
    *) sv=sdpa_$phase; sobj=- ;;
  esac
  [ -n "$sobj" ] || sobj=-
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$f" "$cv" "$cobj" "$sv" "$sobj" "csdp $code, sdpa $phase"
done
rm -rf "$tmp"
