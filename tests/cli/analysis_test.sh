#!/usr/bin/env bash
# `ehsctl linearize` and `ehsctl frf` as a user runs them: the files, the numbers (the paper's
# loop at rest: -1 /s, -1.08e6 /s and the relay's layer; frf's plant within 1 dB and 5 deg of
# linearize's Bode), and every malformed request refused with exit 2 and nothing written.
set -u
ehsctl=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
chirp="$src/scenarios/small_chirp.toml"

# refused WHAT PATTERN COMMAND ARGS...: exit 2, stderr matches PATTERN, no output directory.
refused() {
  local what=$1 pattern=$2; shift 2
  local out="$work/refused"
  rm -rf "$out"
  "$ehsctl" "$@" --out "$out" >/dev/null 2>"$work/err"; local rc=$?
  check "$what: exit 2 (got $rc)" test "$rc" -eq 2
  check "$what: says '$pattern'" grep -q -- "$pattern" "$work/err"
  check "$what: writes nothing" test ! -e "$out"
  [ "$rc" -eq 2 ] && grep -q -- "$pattern" "$work/err" || cat "$work/err"
}

refused "linearize without a point" "at is required" linearize
refused "linearize --at nonsense" "allowed: t=T" linearize --at x=3
refused "linearize --at y with v != 0" "an equilibrium has v = 0" linearize --at y=0.02,v=0.1
refused "linearize --at y beyond the stroke" "plant.stroke_m" linearize --at y=0.5,v=0
refused "linearize --at t beyond the horizon" "simulation.duration_s" linearize --at t=100
refused "linearize with a bad scenario" "mass_kg" linearize --at t=1 --set plant.mass_kg=-1
refused "frf on a sinusoid" 'reference.type = "sinusoid"' frf
refused "frf names the allowed references" "allowed: chirp, multisine" frf
refused "frf with an unknown window" "allowed are hann, rectangular" frf "$chirp" --window hamming
refused "frf with too many segments" "fewer than 8 per segment" frf "$chirp" --segments 5000
refused "frf at a frequency above Nyquist" "below the Nyquist" frf "$chirp" --at-frequency 900
refused "frf at a frequency outside the sweep" "outside the valid band" frf "$chirp" --at-frequency 200
refused "frf with a bad coherence" "min-coherence" frf "$chirp" --min-coherence 2
refused "frf of the default chirp: no coherent bin, and why" "spool sat at its limits in .* lower the reference's amplitude" \
  frf --set 'reference.type="chirp"'


# linearize at the paper's operating point: the printed eigenvalues.
"$ehsctl" linearize --at y=0.028,v=0 >"$work/lin.txt" 2>&1
check "linearize prints the slow pole -0.99932 /s" grep -q -- "-0.99932 " "$work/lin.txt"
check "linearize prints the r layer's pole -1.078e6 /s" grep -q -- "-1.07809e+06" "$work/lin.txt"
check "linearize prints the relay layer's pole ~ -7e13 /s" grep -q -- "-6.981.*e+13" "$work/lin.txt"
check "linearize says how the relay is treated" grep -q "boundary-layer form" "$work/lin.txt"
check "and quotes the scenario's own eps_z" grep -q "rho_z^2/eps_z = 1e+06 per Pa (eps_z = 1e-06)" "$work/lin.txt"
check "it marks the layers' poles as the layers'" grep -q -- "-6.981.*e+13 .* layer$" "$work/lin.txt"
check "and says the bandwidth is a layer's" grep -q "170684 Hz (a boundary layer's pole sets it" "$work/lin.txt"

# With --out: the files, a MAT-file matio can read, JSON with A, B, C, D.
"$ehsctl" linearize "$chirp" --at y=0.028,v=0 --out "$work/lin" >/dev/null 2>"$work/err"
check "linearize --out exit 0" test $? -eq 0
for f in linearization.json linearization.mat bode.csv bode.png bode.svg loop.csv loop_bode.png loop_bode.svg \
  nyquist.png nyquist.svg; do
  check "linearize wrote $f" test -s "$work/lin/$f"
done
check "linearization.json holds A, B, C, D and the eigenvalues" python3 - "$work/lin/linearization.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
cl = d["closed_loop"]
assert len(cl["A"]) == 4 and len(cl["B"][0]) == 4 and len(cl["C"][0]) == 4
ev = sorted(e["re"] for e in d["closed_loop_eigenvalues"])
assert abs(ev[2] + 0.99932) < 1e-4 and abs(ev[1] / -1.078e6 - 1) < 1e-3, ev
pl = sorted(e["re"] for e in d["plant_eigenvalues"])
assert abs(pl[0] / -3111.89 - 1) < 1e-4 and abs(pl[1] / -1644.43 - 1) < 1e-4, pl
PY
"$ehsctl" linearize --at t=2 --no-figures --out "$work/lin_t" >/dev/null 2>&1
check "linearize --at t=2: the pressure loop's pair near -8.3e3 /s" grep -q -- '"re": -83[0-9][0-9]\.' "$work/lin_t/linearization.json"
check "--no-figures writes no figure" test ! -e "$work/lin_t/bode.png"
"$ehsctl" linearize "$src/scenarios/rig_servo_valve.toml" --at y=0.028,v=0 >"$work/rig.txt" 2>&1
check "linearize takes the rig's plant (8 plant states: the voids too)" grep -q "plant (u -> y), 8 states" "$work/rig.txt"
check "and calls its loop at rest unstable, with a disk margin of 0" grep -q "closed loop UNSTABLE" "$work/rig.txt"
check "its eigenvalue table marks the unstable pair" grep -q "unstable: 2 eigenvalue(s) in the right half-plane" "$work/rig.txt"
check "the unstable loop's disk margin is 0" grep -q "disk margin alpha = 0:" "$work/rig.txt"

# The loop's margins: the PID at rest (LoopMargins.* checks them against a hand-written L).
"$ehsctl" linearize --at y=0.028,v=0 --set 'controller.type="pid"' >"$work/pid.txt" 2>&1
check "linearize prints the PID's gain and phase margins" \
  grep -q "gain margin 30.48 dB at 353.3 Hz, phase margin 66.71 deg at 22.57 Hz" "$work/pid.txt"
check "and its closed loop stable" grep -q "closed loop stable" "$work/pid.txt"
check "the paper's law at rest: no crossover, and why" grep -q "stays above 1 over the whole band" "$work/lin.txt"

# frf on the small chirp, and its agreement with linearize.
"$ehsctl" frf "$chirp" --out "$work/frf" >/dev/null 2>"$work/err"
check "frf exit 0" test $? -eq 0
for f in frf.csv summary.json frf.png frf.svg; do
  check "frf wrote $f" test -s "$work/frf/$f"
done
check "frf agrees with linearize within 1 dB and 5 deg (coherence >= 0.99, 0.5-40 Hz)" \
  python3 - "$work/frf/frf.csv" "$work/lin/bode.csv" "$work/frf/summary.json" <<'PY'
import csv, json, math, sys
frf = list(csv.DictReader(open(sys.argv[1])))
bode = list(csv.DictReader(open(sys.argv[2])))
s = json.load(open(sys.argv[3]))
assert s["segments"] == 8 and s["window"] == "hann" and s["resolution_hz"] > 0
lf = [math.log10(float(r["f_hz"])) for r in bode]
def model(col, f):  # linear in log f between the Bode's points
    x = math.log10(f)
    i = max(k for k in range(len(lf)) if lf[k] <= x)
    t = (x - lf[i]) / (lf[i + 1] - lf[i])
    return (1 - t) * float(bode[i][col]) + t * float(bode[i + 1][col])
n = 0
worst = (0.0, 0.0)
for r in frf:
    f = float(r["f_hz"])
    if r["plant_valid"] != "1" or not 0.5 <= f <= 40: continue
    ddb = float(r["plant_magnitude_db"]) - model("plant_magnitude_db", f)
    ddeg = float(r["plant_phase_deg"]) - model("plant_phase_deg", f)
    ddeg = (ddeg + 180) % 360 - 180
    worst = (max(worst[0], abs(ddb)), max(worst[1], abs(ddeg)))
    n += 1
print("plant bins", n, "worst dB, deg", worst)
assert n > 40 and worst[0] < 1.0 and worst[1] < 5.0
PY
finish "cli.analysis"
