#!/usr/bin/env bash
# Which experiment identifies which of the rig's parameters: each of excite's experiments on
# scenarios/rig_servo_valve.toml (a second-order spool, two chambers, Stribeck friction, end
# stops), 1 µm of noise on y and 0.05 bar on p_A and p_B, no spool sensor (x_v dropped), fitted
# for the same ten parameters from the truth; the table is each 95 % interval's half-width in
# % of the estimate (a blank: the fit did not converge). The start is the truth because the
# question is what the log holds, not where the search ends (docs/identification.md, local
# minima).
#   bash bench/experiment_design.sh [build/release/ehsctl]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ehsctl=$(realpath "${1:-$root/build/release/ehsctl}")
rig=$root/scenarios/rig_servo_valve.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

keys=plant.mass_kg,plant.damping_n_s_m,plant.bulk_modulus_pa,plant.internal_leakage_m3_s_pa,valve.discharge_coeff
keys=$keys,valve.natural_frequency_hz,valve.damping_ratio,friction.static_force_n,friction.coulomb_force_n
keys=$keys,friction.stribeck_velocity_m_s
start=(--set initial_state.y_m=0.04)
noise=(--noise-y 1e-6 --noise-p 5e3)

# name | excite's arguments
experiments=(
  "multisine|--signal multisine --amplitude 3e-3 --f-min 1 --f-max 60 --duration 4"
  "prbs|--signal prbs --amplitude 2e-3 --f-max 30 --duration 4"
  "steps|--signal steps --amplitude 5e-4 --f-max 10 --duration 4"
  "friction|--signal friction --amplitude 4e-3 --duration 4"
  "closed loop|--closed-loop --amplitude 5e-3 --f-min 0.25 --f-max 5 --duration 4"
)
names=()
for e in "${experiments[@]}"; do
  name=${e%%|*}
  args=${e#*|}
  tag=${name// /_}
  # shellcheck disable=SC2086
  "$ehsctl" excite "$rig" "${start[@]}" $args "${noise[@]}" --out "u_$tag.csv" --log "full_$tag.csv" >"excite_$tag.txt" 2>&1
  python3 - "full_$tag.csv" "log_$tag.csv" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, c in enumerate(rows[0]) if c != "x_v"]
with open(sys.argv[2], "w") as out:
    for r in rows:
        out.write(",".join(r[i] for i in keep) + "\n")
EOF
  t0=$(date +%s.%N)
  "$ehsctl" identify "log_$tag.csv" --scenario "$rig" "${start[@]}" --estimate "$keys" --substep 1e-5 --segment 0.5 \
    --threads 2 --out "fit_$tag" >"identify_$tag.txt" 2>&1 || true
  t1=$(date +%s.%N)
  echo "$name: $(tail -n +2 "excite_$tag.txt" | head -1 | sed 's/^ *//'); identify $(grep -o '[a-z]* after [0-9]* iterations' "identify_$tag.txt" || echo failed), $(python3 -c "print(f'{$t1 - $t0:.1f}')") s" >&2
  names+=("$tag")
done

python3 - "$keys" "${names[@]}" <<'EOF'
import json, sys
keys = sys.argv[1].split(",")
names = sys.argv[2:]
fits = {}
for n in names:
    try:
        d = json.load(open(f"fit_{n}/summary.json"))
    except (OSError, ValueError):
        d = {"status": "failed", "estimates": []}
    fits[n] = d
print("| parameter | " + " | ".join(n.replace("_", " ") for n in names) + " |")
print("|---|" + "---|" * len(names))
for k in keys:
    cells = []
    for n in names:
        d = fits[n]
        e = next((e for e in d["estimates"] if e["key"] == k), None)
        if d["status"] != "converged" or e is None or e.get("ci95") is None:
            cells.append("")
            continue
        lo, hi = e["ci95"]
        cells.append(f"{50 * (hi - lo) / abs(e['estimate']):.2g}")
    print(f"| `{k}` | " + " | ".join(cells) + " |")
print("| status | " + " | ".join(fits[n]["status"] for n in names) + " |")
EOF
