#!/bin/sh
# Proves the restricted rules at link level: every symbol that the objects of the given static
# libraries leave undefined must be either
#   * defined (globally) by some object of the same libraries, or
#   * on the WHITELIST below: libm functions, the three mem* functions the compiler itself
#     emits for struct copies and fills, and _GLOBAL_OFFSET_TABLE_, which no library provides:
#     the linker makes it in every link of position-independent code (host builds with the
#     Python module compile everything -fPIC, see the top-level CMakeLists.txt).
# Anything else (malloc/free, operator new/delete, exception and RTTI runtime, guard variables
# of thread-safe statics, stdio, clocks, threads, abort, __assert_fail, __stack_chk_fail ...)
# is an offender: the script lists them with the object that needs them and exits 1.
#
# usage: check_symbols.sh [--allow-sanitizer-runtime] NM LIBRARY.a [LIBRARY.a ...]
#   NM is the binutils nm of the target (CMake's ${CMAKE_NM}, the cross nm in cross builds).
#   --allow-sanitizer-runtime: the build is instrumented (-fsanitize=...), so references to the
#   sanitizer runtime (__asan_*, __ubsan_*, __sanitizer_*, __lsan_*) are expected and allowed;
#   everything else is checked as usual.
# exit: 0 clean, 1 offenders found, 2 usage or tool error (ctest reports both as failures).
set -eu
export LC_ALL=C  # one collation for sort and comm

WHITELIST='
acos acosf asin asinf atan atanf atan2 atan2f cbrt cbrtf ceil ceilf copysign copysignf
cos cosf cosh coshf exp expf exp2 exp2f expm1 expm1f fabs fabsf floor floorf fma fmaf
fmax fmaxf fmin fminf fmod fmodf hypot hypotf log logf log10 log10f log1p log1pf log2 log2f
lround lroundf nearbyint nearbyintf nextafter nextafterf pow powf remainder remainderf
rint rintf round roundf sin sinf sincos sincosf sinh sinhf sqrt sqrtf tan tanf tanh tanhf
trunc truncf
memcpy memmove memset
_GLOBAL_OFFSET_TABLE_
'

allow_sanitizer=0
if [ "${1:-}" = "--allow-sanitizer-runtime" ]; then
  allow_sanitizer=1
  shift
fi
if [ "$#" -lt 2 ]; then
  echo "usage: $0 [--allow-sanitizer-runtime] NM LIBRARY.a [LIBRARY.a ...]" >&2
  exit 2
fi
nm_tool=$1
shift
for lib in "$@"; do
  if [ ! -f "$lib" ]; then
    echo "check_symbols: no such library: $lib" >&2
    exit 2
  fi
done

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM

# POSIX output with file names: "lib.a[object.o]: symbol TYPE [value size]".
if ! "$nm_tool" -P -A --defined-only "$@" >"$work/defined.raw" 2>"$work/nm.err"; then
  echo "check_symbols: $nm_tool failed:" >&2
  cat "$work/nm.err" >&2
  exit 2
fi
if ! "$nm_tool" -P -A -u "$@" >"$work/undefined.raw" 2>"$work/nm.err"; then
  echo "check_symbols: $nm_tool failed:" >&2
  cat "$work/nm.err" >&2
  exit 2
fi

# Only global definitions can satisfy another object's reference (upper-case types, plus
# u for unique globals); local ones (t, d, r, b ...) cannot.
awk '$3 ~ /^[A-TV-Zu]$/ { print $2 }' "$work/defined.raw" | sort -u >"$work/defined"
if [ ! -s "$work/defined" ]; then
  echo "check_symbols: no global symbol defined in $* — nothing was checked" >&2
  exit 2
fi
printf '%s\n' $WHITELIST | sort -u >"$work/whitelist"
cat "$work/defined" "$work/whitelist" | sort -u >"$work/allowed"

# "object symbol" for every undefined reference (U, and weak w/v references too: they still
# need a definition at run time to do anything).
awk '{ obj = $1; sub(/:$/, "", obj); print $2, obj }' "$work/undefined.raw" | sort -u >"$work/needed"
awk '{ print $1 }' "$work/needed" | sort -u >"$work/needed_symbols"
comm -23 "$work/needed_symbols" "$work/allowed" >"$work/offending_symbols"
if [ "$allow_sanitizer" -eq 1 ]; then
  grep -Ev '^__(asan|ubsan|sanitizer|lsan)_' "$work/offending_symbols" >"$work/offending_rest" || true
  mv "$work/offending_rest" "$work/offending_symbols"
fi

objects=$(awk '{ obj = $1; sub(/:$/, "", obj); print obj }' "$work/defined.raw" | sort -u | wc -l)
references=$(wc -l <"$work/needed")
if [ ! -s "$work/offending_symbols" ]; then
  echo "check_symbols: OK: $objects objects, $references undefined references, all defined in the libraries or whitelisted"
  exit 0
fi

demangle() {
  if command -v c++filt >/dev/null 2>&1; then c++filt; else cat; fi
}
count=$(wc -l <"$work/offending_symbols")
echo "check_symbols: $count undefined symbol(s) outside the whitelist and the libraries themselves:"
while read -r symbol; do
  pretty=$(printf '%s\n' "$symbol" | demangle)
  users=$(awk -v s="$symbol" '$1 == s { print $2 }' "$work/needed" | tr '\n' ' ')
  echo "  offender: $symbol ($pretty) needed by: $users"
done <"$work/offending_symbols"
exit 1
