#!/usr/bin/env bash
# The structure, drawn from the includes: ehs/core is layered one way, and free of I/O.
#   base (util, math, validation, parameters, state_info)
#   model, reference -> base;  control -> model, reference;  analysis -> control;  sim -> all
# and nothing in ehs/core includes ehs/io, a formatting, file or terminal library, or a
# stream. A file that breaks this is printed with the offending include.
set -uo pipefail
cd "$(dirname "$0")/../.."
status=0
allowed() {  # layer -> the layers it may include
  case $1 in
    util|math|validation|parameters|state_info) echo "util math validation parameters state_info" ;;
    model) echo "util math validation parameters state_info model" ;;
    reference) echo "util math validation parameters state_info reference" ;;
    control) echo "util math validation parameters state_info model reference control" ;;
    analysis) echo "util math validation parameters state_info model reference control analysis" ;;
    sim) echo "util math validation parameters state_info model reference control analysis sim" ;;
    *) echo "" ;;
  esac
}
layer_of() {  # ehs/core/X/... or ehs/core/X.hpp -> X
  local rest=${1#ehs/core/}
  rest=${rest%%/*}
  echo "${rest%.*}"
}
checked=0
while IFS= read -r f; do
  checked=$((checked + 1))
  from=$(layer_of "$f")
  ok=$(allowed "$from")
  if [[ -z $ok ]]; then
    echo "FAIL - $f: ehs/core/$from is not a known layer (add it to tests/structure/layers_test.sh)"
    status=1
    continue
  fi
  while IFS= read -r inc; do
    if [[ $inc != ehs/core/* ]]; then
      echo "FAIL - $f includes \"$inc\": ehs/core includes only ehs/core"
      status=1
      continue
    fi
    to=$(layer_of "$inc")
    if [[ " $ok " != *" $to "* ]]; then
      echo "FAIL - $f ($from) includes \"$inc\" ($to): against the layering"
      status=1
    fi
  done < <(grep -ho '#include "[^"]*"' "$f" | sed 's/#include "//; s/"$//')
  if grep -nE '#include <(iostream|fstream|cstdio|filesystem|sstream|fmt/|nlohmann/|toml|CLI/)' "$f"; then
    echo "FAIL - $f: ehs/core does no I/O and uses no formatting or file library"
    status=1
  fi
done < <(find ehs/core -name '*.hpp' -o -name '*.cpp' | sort)
# And the other way: a library of ehsctl never reaches into the program.
if grep -rn '#include "\(apps\|python\)/' ehs; then
  echo "FAIL - ehs/ includes the program or the Python module"
  status=1
fi
[[ $status == 0 ]] && echo "ok   - $checked files of ehs/core keep the layering and do no I/O"
exit $status
