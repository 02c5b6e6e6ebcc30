#!/bin/sh
# The BCU processes must never see the truth: abs-bcu and abs-replay-bcu link
# the firmware, the Linux shim and the BCU parameter file's reader, never the
# plant model nor the rig's view of the world. Fails when a BCU binary defines
# a symbol of
#   plant     the plant's model, its oracle or the plant-side harness (bus
#             nodes, scorer, fault injector);
#   scenario  the scenario loader or the plant's configuration types (the
#             aircraft, the runway's tyres, the pilot's demand): a BCU is
#             configured from what is flashed (docs/bcu-params.md).
# Each pattern must match the plant process, so the check cannot pass by
# matching nothing.
# usage: check_bcu_no_plant.sh NM PLANT_BINARY BCU_BINARY...
set -u
nm=$1; plant=$2; shift 2
plant_pattern='abs_plant::(Plant::|oracle_|TyreModel::(mu|dmu|peak|numeric_peak|max_slope)\()|abs_hil::(PlantNodes|Scorer|FaultInjector|InProcessLink)::|abs_hil::run_closed_loop'
scenario_pattern='abs_hil::(load_scenario|reference_scenario|bcu_config_from_scenario|bcu_params_from_scenario)\(|abs_plant::(PlantConfig|AircraftParams|RunwaySegment|PilotConfig|TyreModel)\b|abs_plant::(pilot_demand|segment_at|reference_plant_config)\('
status=0
for what in plant scenario; do
  eval "pattern=\$${what}_pattern"
  n=$("$nm" -C --defined-only "$plant" | grep -cE "$pattern")
  if [ "$n" -eq 0 ]; then
    echo "check_bcu_no_plant: the $what pattern matches nothing in $plant: the check itself is broken" >&2
    exit 1
  fi
  echo "reference: $plant defines $n $what symbols"
  for b in "$@"; do
    hits=$("$nm" -C --defined-only "$b" | grep -E "$pattern")
    if [ -n "$hits" ]; then
      echo "check_bcu_no_plant: $b links the $what:" >&2
      echo "$hits" | head -20 >&2
      status=1
    else
      echo "ok: $b defines no $what symbol"
    fi
  done
done
exit $status
