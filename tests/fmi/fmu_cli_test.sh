#!/usr/bin/env bash
# ehsctl fmu as a user runs it: the three FMUs of a scenario, its controller's gains as
# parameters, and bad input refused with exit 2 and nothing written.
#   fmu_cli_test.sh EHSCTL SOURCE_DIR
set -uo pipefail
source "$(dirname "$0")/../cli/lib.sh"
bin=$1; root=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
xml() { unzip -p "$1" modelDescription.xml; }

check "a pid scenario's three FMUs" "$bin" fmu "$root/scenarios/fast_sine.toml" --set controller.type=pid --out "$tmp/pid" -q
check "its controller FMU's parameters are the [pid] gains" bash -c "unzip -p '$tmp/pid/ehs_controller.fmu' modelDescription.xml | grep -q 'name=\"pid.k_p\"'"
check "and not the paper's law's" bash -c "! unzip -p '$tmp/pid/ehs_controller.fmu' modelDescription.xml | grep -q 'name=\"controller.k_e\"'"
check "the scenario rides along as resources/scenario.toml" bash -c "unzip -p '$tmp/pid/ehs_plant.fmu' resources/scenario.toml | grep -q '^type = \"pid\"'"
check "the binary is at binaries/linux64/ehs_plant.so" bash -c "unzip -l '$tmp/pid/ehs_plant.fmu' | grep -q 'binaries/linux64/ehs_plant.so'"
check "a start value is the scenario's" bash -c "$bin fmu --set plant.mass_kg=4.5 --out '$tmp/heavy' -q && unzip -p '$tmp/heavy/ehs_plant.fmu' modelDescription.xml | grep -A1 'name=\"plant.mass_kg\"' | grep -q 'start=\"4.5\"'"
check "--model picks one" bash -c "$bin fmu --model reference --out '$tmp/one' -q && [[ \$(ls '$tmp/one' | wc -l) == 1 ]]"

refused() {  # refused DIR ARGS...: exit 2, a message, and DIR not created
  local dir=$1; shift
  "$bin" fmu "$@" --out "$dir" 2>"$tmp/err" >/dev/null
  local rc=$?
  [[ $rc == 2 && -s $tmp/err && ! -e $dir ]] || { echo "  exit $rc; $(cat "$tmp/err")"; return 1; }
}
check "an invalid scenario: exit 2, nothing written" refused "$tmp/bad1" --set plant.mass_kg=-1
check "a folder without the binaries: exit 2, nothing written" refused "$tmp/bad2" --binaries "$tmp"
check "an unknown --model: exit 2" refused "$tmp/bad3" --model pid

# --binaries DIR: each file must be an ELF shared object for binaries/linux64 (regression: a
# text file, an object file or another machine's library was packed with exit 0).
fmu_bins="$(dirname "$bin")/lib/ehsctl/fmu"
patch_bytes() {  # patch_bytes FILE OFFSET BYTES(printf escapes)
  printf "$3" | dd of="$1" bs=1 seek="$2" conv=notrunc status=none
}
bad_binary() {  # bad_binary NAME WHAT SETUP...: DIR with ehs_plant.so made by SETUP, refused naming it and WHAT
  local name=$1 what=$2; shift 2
  local dir="$tmp/bins_$name"
  mkdir -p "$dir" && cp "$fmu_bins"/*.so "$dir/"
  "$@" "$dir/ehs_plant.so"
  refused "$tmp/out_$name" --binaries "$dir" || return 1
  grep -qF "$dir/ehs_plant.so is $what" "$tmp/err" || { echo "  $(cat "$tmp/err")"; return 1; }
}
text_file() { echo "not a library" >"$1"; }
empty_file() { : >"$1"; }
object_file() { patch_bytes "$1" 16 '\x01\x00'; }
arm_library() { patch_bytes "$1" 18 '\xb7\x00'; }
library_32bit() { patch_bytes "$1" 4 '\x01'; }
big_endian() { patch_bytes "$1" 5 '\x02'; }
executable() { cp "$bin" "$1"; }
check "a text file as ehs_plant.so: exit 2, named, nothing written" bad_binary text 'not an ELF file (it starts with "not ")' text_file
check "an empty file: refused" bad_binary empty "an empty file, not an ELF shared object" empty_file
check "an object file: refused" bad_binary object "an ELF relocatable object (.o), not a shared object" object_file
check "an AArch64 library: refused" bad_binary arm "an ELF shared object for AArch64, not x86-64" arm_library
check "a 32-bit ELF file: refused" bad_binary elf32 "a 32-bit ELF file, not 64-bit" library_32bit
check "a big-endian ELF file: refused" bad_binary msb "a big-endian ELF file" big_endian
check "an executable (ehsctl itself): refused" bad_binary exe "" executable
check "and its message says it is not a shared object" grep -q "not a shared object" "$tmp/err"
check "the real binaries from another folder are taken" bash -c "mkdir -p '$tmp/good' && cp '$fmu_bins'/*.so '$tmp/good/' && $bin fmu --binaries '$tmp/good' --out '$tmp/good_out' -q && [[ \$(ls '$tmp/good_out' | wc -l) == 3 ]]"
finish fmu_cli
