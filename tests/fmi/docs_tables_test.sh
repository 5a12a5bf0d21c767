#!/usr/bin/env bash
# docs/embedding.md shows the FMUs' variables exactly as `ehsctl fmu --variables` prints them.
#   docs_tables_test.sh EHSCTL SOURCE_DIR
set -uo pipefail
source "$(dirname "$0")/../cli/lib.sh"
bin=$1; root=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$bin" fmu "$root/scenarios/paper.toml" --variables > "$tmp/tables.md"
sed -n '/^#### ehs_controller.fmu/,$p' "$root/docs/embedding.md" > "$tmp/doc.md"
check "docs/embedding.md's variable tables equal ehsctl fmu --variables (scripts/fmu_tables.sh)" cmp -s "$tmp/tables.md" "$tmp/doc.md"
check "every FMU has its table" bash -c "[[ \$(grep -c '^#### ehs_' '$tmp/tables.md') == 3 ]]"
finish docs_tables
