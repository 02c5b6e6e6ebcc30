#!/usr/bin/env bash
# arm-m4f cross build (ctest arm_m4f_build, label dsp):
#   check_arm_m4f.sh <source dir> <build dir>
# Configures and builds the arm-m4f preset in <build dir>, fails if the linked
# image uses any double-precision helper routine, prints text/data/bss and the
# BCU step's stack frame (-fstack-usage).
set -euo pipefail
src=$1
bld=$2

if ! command -v arm-none-eabi-gcc >/dev/null; then
  echo "arm_m4f_build: arm-none-eabi-gcc not found (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi)" >&2
  exit 1
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! cmake -S "$src" -B "$bld" --preset arm-m4f >"$log" 2>&1; then
  cat "$log"; echo "arm_m4f_build: configure failed" >&2; exit 1
fi
if ! cmake --build "$bld" >"$log" 2>&1; then
  cat "$log"; echo "arm_m4f_build: build failed (firmware flags include -Wdouble-promotion -Werror)" >&2; exit 1
fi

elf="$bld/hal/arm_m4f/abs_bcu_m4f.elf"
map="$bld/hal/arm_m4f/abs_bcu_m4f.map"
[ -f "$elf" ] && [ -f "$map" ] || { echo "arm_m4f_build: $elf or its map missing" >&2; exit 1; }

# Soft-float double routines of libgcc (AEABI and GNU names).
helpers='__aeabi_d[a-z0-9]+|__aeabi_[fuil]+2d|__aeabi_l2d|__(add|sub|mul|div|neg)df3|__extendsfdf2|__truncdfsf2|__fix(uns)?dfsi|__fix(uns)?dfdi|__float(un)?[sd]idf|__(eq|ne|lt|le|gt|ge|un|cmp)df2'
status=0
if arm-none-eabi-nm "$elf" | grep -E " ($helpers)\$"; then
  echo "arm_m4f_build: FAIL: double-precision helpers linked into the image (above)" >&2
  status=1
fi
# The map without its list of discarded input sections (those are not in the image).
if sed '/^Discarded input sections/,/^Memory Configuration/d' "$map" | grep -Eo "\b($helpers)\b" | sort -u | grep .; then
  echo "arm_m4f_build: FAIL: double-precision helpers named in the link map (above)" >&2
  status=1
fi
[ $status -eq 0 ] && echo "arm_m4f_build: no double-precision helper routines in $(basename "$elf") or its map"

echo "--- size (bytes)"
arm-none-eabi-size "$elf"

echo "--- stack usage (-fstack-usage, own frame in bytes)"
su_bcu=$(find "$bld/firmware" -name 'bcu.c.su' | sed -n '1p')
[ -n "$su_bcu" ] || { echo "arm_m4f_build: bcu.c.su not found" >&2; exit 1; }
grep -E ':abs_bcu_step\b' "$su_bcu" || { echo "arm_m4f_build: abs_bcu_step missing from $su_bcu" >&2; exit 1; }
echo "largest firmware frames:"
find "$bld/firmware" -name '*.su' -exec cat {} + | sort -t$'\t' -k2,2nr | sed -n '1,8p'
total=$(find "$bld/firmware" -name '*.su' -exec cat {} + | awk -F'\t' '{s+=$2} END {print s}')
echo "sum of all firmware frames (crude upper bound of any call chain): $total"
if grep -E 'dynamic' <(find "$bld/firmware" -name '*.su' -exec cat {} +); then
  echo "arm_m4f_build: FAIL: a firmware function has a dynamic stack frame" >&2
  status=1
fi
exit $status
