#!/bin/sh
# The BCU processes must never see the truth: abs-bcu and abs-replay-bcu link
# the firmware, the Linux shim and the scenario reader, never the plant model
# (issue 11). Fails when a BCU binary defines a symbol of the plant's model,
# its oracle or the plant-side harness (bus nodes, scorer, fault injector).
# The same pattern must match the plant process, so the check cannot pass by
# matching nothing.
# usage: check_bcu_no_plant.sh NM PLANT_BINARY BCU_BINARY...
set -u
nm=$1; plant=$2; shift 2
pattern='abs_plant::(Plant::|oracle_|TyreModel::(mu|dmu|peak|numeric_peak|max_slope)\()|abs_hil::(PlantNodes|Scorer|FaultInjector|InProcessLink)::|abs_hil::run_closed_loop'
n=$("$nm" -C --defined-only "$plant" | grep -cE "$pattern")
if [ "$n" -eq 0 ]; then
  echo "check_bcu_no_plant: the pattern matches nothing in $plant: the check itself is broken" >&2
  exit 1
fi
echo "reference: $plant defines $n plant symbols"
status=0
for b in "$@"; do
  hits=$("$nm" -C --defined-only "$b" | grep -E "$pattern")
  if [ -n "$hits" ]; then
    echo "check_bcu_no_plant: $b links the plant:" >&2
    echo "$hits" | head -20 >&2
    status=1
  else
    echo "ok: $b defines no plant symbol"
  fi
done
exit $status
