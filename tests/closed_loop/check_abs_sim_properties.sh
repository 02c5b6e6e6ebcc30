#!/usr/bin/env bash
# abs-sim --properties: every property's verdict in the properties file and in
# the record (under "properties", the record's other keys unchanged), the
# reference run of P5/P8 (--reference-run) or a given reference distance, and
# the option rules (exit 2).
set -u
sim=$1; dir=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check NAME PYTHON-EXPRESSION (p: properties file, r: record, plain: record of a plain run)
  if "$py" - "$tmp" "$2" <<'PYEOF'
import json, sys
d, expr = sys.argv[1], sys.argv[2]
p = json.load(open(f"{d}/p.json")); r = json.load(open(f"{d}/r.json"))
plain = json.load(open(f"{d}/plain.json"))
sys.exit(0 if eval(expr) else 1)
PYEOF
  then echo "ok   $1"; else echo "FAIL $1: $2"; "$py" -m json.tool "$tmp/p.json" | head -40; fail=1; fi
}

gap=$dir/hazards/gap_10ms_dry.toml        # one 10 ms gap in every frame: P8 needs the fault-free distance
ground=$dir/hazards/ground_lost_dry.toml  # ground speed lost: P5 needs it
"$sim" "$gap" --quiet --json "$tmp/plain.json" || { echo "FAIL plain run"; exit 1; }
# runsim WHAT ARGS...: abs-sim with ARGS; it must exit 0 (the aircraft stopped; a violated
# property is in the files, not in the status), else the check fails
runsim() {
  local what=$1; shift
  rm -f "$tmp/r.json" "$tmp/p.json"
  "$sim" "$@"; local rc=$?
  if [ "$rc" -ne 0 ]; then echo "FAIL $what: abs-sim exit $rc, want 0"; fail=1; fi
}

runsim "--reference-run" "$gap" --quiet --json "$tmp/r.json" --properties "$tmp/p.json" --reference-run
check "ten ids P1-P10 with verdict, measured, bound, reason" \
  'sorted(p["properties"], key=lambda k: int(k[1:])) == ["P%d" % i for i in range(1, 11)] and all(set(v) >= {"verdict","measured","bound","reason","unit","name"} for v in p["properties"].values())'
check "the record carries the same verdicts" 'r["properties"] == p["properties"]'
check "the record's other keys are those of a plain run, same values" \
  '{k: v for k, v in r.items() if k not in ("properties", "reference_distance_m")} == plain'
check "reference run: P8 judged and held, reference = the fault-free distance" \
  'p["reference_run"] and p["properties"]["P8"]["verdict"] == "holds" and abs(p["reference_distance_m"] - r["reference_distance_m"]) < 1e-6 and 1.0 <= p["properties"]["P8"]["measured"] <= 1.003'
check "P1, P3, P4, P6 hold on the gap run; P2, P5 not judged" \
  'all(p["properties"][k]["verdict"] == "holds" for k in ("P1","P3","P4","P6")) and all(p["properties"][k]["verdict"] == "not_judged" for k in ("P2","P5")) and p["violated"] == []'

runsim "no reference" "$gap" --quiet --json "$tmp/r.json" --properties "$tmp/p.json"
check "no reference: P8 not judged, reference null" \
  'p["properties"]["P8"]["verdict"] == "not_judged" and "not given" in p["properties"]["P8"]["reason"] and p["reference_distance_m"] is None and not p["reference_run"]'

runsim "--reference-distance 400" "$gap" --quiet --json "$tmp/r.json" --properties "$tmp/p.json" --reference-distance 400
check "a given reference 400 m: P8 violated and listed" \
  'p["properties"]["P8"]["verdict"] == "violated" and p["violated"] == ["P8"] and p["reference_distance_m"] == 400 and not p["reference_run"] and p["properties"]["P8"]["measured"] > 1.2'

runsim "ground speed lost" "$ground" --quiet --json "$tmp/r.json" --properties "$tmp/p.json" --reference-run
# P5 measured as distance / reference, and holding: the wheel-based estimate stops within the
# bound (1.097 x the fault-free stop against 1.15 on 2026-12-21)
check "ground speed lost on dry: P5 judged against the reference run, and holds" \
  'p["reference_run"] and p["properties"]["P5"]["verdict"] == "holds" and abs(p["properties"]["P5"]["measured"] - r["distance_m"] / p["reference_distance_m"]) < 1e-6 and 1.0 < p["properties"]["P5"]["measured"] <= p["properties"]["P5"]["bound"]'

runsim "no fault" "$dir/dry.toml" --quiet --json "$tmp/r.json" --properties "$tmp/p.json" --reference-run
check "no fault: no reference run is needed nor made" 'not p["reference_run"] and p["reference_distance_m"] is None'

for bad in "--reference-run" "--reference-distance 400" \
           "--properties $tmp/q.json --reference-distance -1" "--properties $tmp/q.json --reference-distance x" \
           "--properties $tmp/q.json --reference-run --reference-distance 400" "--properties"; do
  # shellcheck disable=SC2086
  "$sim" "$gap" --quiet $bad >/dev/null 2>"$tmp/err"; rc=$?
  if [ "$rc" -eq 2 ] && [ -s "$tmp/err" ]; then echo "ok   refused ($bad): $(head -1 "$tmp/err")"
  else echo "FAIL $bad: exit $rc, want 2 with a message"; fail=1; fi
done
"$sim" "$gap" --quiet --properties /nonexistent-dir/p.json >/dev/null 2>"$tmp/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "/nonexistent-dir/p.json" "$tmp/err" && echo "ok   unwritable properties file: exit 2" || { echo "FAIL unwritable: $rc"; fail=1; }
exit $fail
