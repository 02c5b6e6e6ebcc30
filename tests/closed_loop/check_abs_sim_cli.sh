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
  echo "ok   $name: $err"
done
# a good file with an unknown option is a usage error, not a crash
"$sim" "$dir/dry.toml" --no-such-option >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL unknown option: exit $rc"; fail=1; }
exit $fail
