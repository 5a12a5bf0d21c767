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
finish fmu_cli
