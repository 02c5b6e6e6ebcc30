#!/bin/sh
# The target C (firmware/src, hal/c28x, hal/app) under clang with the project's
# warnings as errors, plus -Wshorten-64-to-32: gcc's -Wconversion does not see a
# 64-bit constant shortened into a uint32_t (the `1UL << n` of c28x_ecan.c was
# one, 2026-12-21). Syntax only, every file; a deliberately bad file must fail,
# so the check cannot pass by compiling nothing.
# usage: check_clang_warnings.sh CLANG SOURCE_DIR WORK_DIR
set -u
cc=$1; src=$2; work=$3
mkdir -p "$work"
flags="-std=c99 -Werror -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshorten-64-to-32 -fsyntax-only"
inc="-I$src/firmware/include -I$src/hal/include -I$src/hal/c28x -I$src/hal/c28x/regmodel -I$src/hal/app -I$src/hal/app/include"
printf '#include <stdint.h>\nuint32_t f(unsigned n) { uint32_t b = 1UL << n; return b; }\n' > "$work/bad.c"
# shellcheck disable=SC2086
if "$cc" $flags "$work/bad.c" 2>/dev/null; then
  echo "check_clang_warnings: the check itself is broken: a 64-to-32 shortening compiled" >&2; exit 1
fi
status=0; n=0
for f in "$src"/firmware/src/*.c "$src"/hal/c28x/*.c "$src"/hal/app/*.c; do
  n=$((n + 1))
  # shellcheck disable=SC2086
  "$cc" $flags $inc "$f" || { echo "check_clang_warnings: FAIL: $f" >&2; status=1; }
done
[ "$status" -eq 0 ] && echo "check_clang_warnings: $n files clean under $("$cc" --version | head -1)"
exit $status
