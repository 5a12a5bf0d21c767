#!/usr/bin/env bash
# libehs exports only ehs_ functions, each FMU binary only fmi2 ones; libehs has a versioned
# SONAME; and (with the static runtime) an FMU binary needs only the C library and libm.
#   exports_test.sh LIBEHS.so CONTROLLER.so PLANT.so REFERENCE.so STATIC_RUNTIME(ON|OFF)
set -uo pipefail
source "$(dirname "$0")/../cli/lib.sh"
lib=$1; controller=$2; plant=$3; reference=$4; static_runtime=$5

exported() { nm -D --defined-only "$1" | awk '$2 ~ /^[TDBRVWiu]$/ {print $3}'; }
only() {  # only FILE PREFIX: every exported symbol starts with PREFIX, and there are some
  local names; names=$(exported "$1")
  [[ -n $names ]] || { echo "  no exported symbols in $1"; return 1; }
  local others; others=$(grep -v "^$2" <<<"$names")
  [[ -z $others ]] || { echo "  $1 also exports:"; head -5 <<<"$others"; return 1; }
}
check "libehs.so exports only ehs_ symbols" only "$lib" ehs_
check "libehs.so exports the whole API (ehs_controller_update, ehs_plant_step, ehs_version)" \
  bash -c "nm -D --defined-only '$lib' | grep -q ' ehs_controller_update$' && nm -D --defined-only '$lib' | grep -q ' ehs_plant_step$' && nm -D --defined-only '$lib' | grep -q ' ehs_version$'"
check "libehs.so has the SONAME libehs.so.0" bash -c "readelf -d '$lib' | grep -q 'SONAME.*\[libehs.so.0\]'"
for so in "$controller" "$plant" "$reference"; do
  check "$(basename "$so") exports only fmi2 symbols" only "$so" fmi2
  check "$(basename "$so") exports fmi2DoStep and fmi2Instantiate" \
    bash -c "nm -D --defined-only '$so' | grep -q ' fmi2DoStep$' && nm -D --defined-only '$so' | grep -q ' fmi2Instantiate$'"
  if [[ $static_runtime == ON ]]; then
    needed=$(readelf -d "$so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | sort | tr '\n' ' ')
    # The C library, libm and the dynamic loader: present on every Linux of the platform.
    check "$(basename "$so") needs only the C library and libm (needs: $needed)" \
      bash -c "[[ '$needed' == 'ld-linux-x86-64.so.2 libc.so.6 libm.so.6 ' || '$needed' == 'libc.so.6 libm.so.6 ' ]]"
  fi
done
finish exports
