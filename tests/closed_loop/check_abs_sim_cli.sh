#!/usr/bin/env bash
# abs-sim on every broken scenario: exit status 2 and one line naming the file.
set -u
sim=$1; dir=$2
fail=0
for f in "$dir"/bad/*.toml "$dir/does-not-exist.toml"; do
  err=$("$sim" "$f" --quiet 2>&1 >/dev/null); rc=$?
  name=$(basename "$f")
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [ "$rc" -ne 2 ]; then echo "FAIL $name: exit $rc, want 2 ($err)"; fail=1; continue; fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $name: $lines lines of error, want 1: $err"; fail=1; continue; fi
  case "$err" in *"$name"*) ;; *) echo "FAIL $name: message does not name the file: $err"; fail=1; continue;; esac
  # [pilot] profile files: the key and the rule broken
  rule=""
  case "$name" in
    pilot_profile_with_demand.toml)     rule="pilot.profile: not allowed together with pilot.demand_pa" ;;
    pilot_profile_with_apply_time.toml) rule="pilot.profile: not allowed together with pilot.apply_time_s" ;;
    pilot_profile_empty.toml)           rule="pilot.profile: needs at least one" ;;
    pilot_profile_not_increasing.toml)  rule="pilot.profile[2]: times must strictly increase" ;;
    pilot_profile_negative_time.toml)   rule="pilot.profile[0]: t_s -0.5 s out of range" ;;
    pilot_profile_over_pmax.toml)       rule="pilot.profile[1]: demand_pa 12000000 Pa out of range, allowed [0, 10000000]" ;;
    pilot_profile_negative_demand.toml) rule="pilot.profile[0]: demand_pa -100000 Pa out of range" ;;
    pilot_profile_bad_point.toml)       rule="pilot.profile[0]: expected a point [t_s, demand_pa] of two numbers" ;;
    pilot_profile_not_number.toml)      rule="pilot.profile[0]: demand_pa: expected a number" ;;
    pilot_profile_wrong_type.toml)      rule="pilot.profile: expected an array of [t_s, demand_pa] points" ;;
    pilot_*) echo "FAIL $name: no expected rule in $0"; fail=1; continue ;;
  esac
  if [ -n "$rule" ]; then
    case "$err" in *"$rule"*) ;; *) echo "FAIL $name: message does not say \"$rule\": $err"; fail=1; continue;; esac
  fi
  echo "ok   $name: $err"
done
# a good file with an unknown option is a usage error, not a crash
"$sim" "$dir/dry.toml" --no-such-option >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL unknown option: exit $rc"; fail=1; }
exit $fail
