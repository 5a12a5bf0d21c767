#!/usr/bin/env bash
# The standard install route, offline (pyproject.toml, python/build_backend.py): in a scratch
# directory, a virtual environment with the system's site-packages (Debian's numpy), then
# `pip install --no-build-isolation SOURCE` with EHS_BUILD_DIR=BUILD_DIR, so the backend only
# runs the incremental build of this (already built) tree. Then, from outside the source tree,
# `import ehsctl` comes from the environment, not from the build tree, and gives the program's
# numbers on a short run; and `pip wheel` makes a wheel holding the module.
#   bash tests/python/install_test.sh SOURCE_DIR BUILD_DIR PYTHON3 EHSCTL [sanitized]
# Exit 77 (skipped) without venv or pip, and for a sanitizer build ("sanitized"): its module
# imports only with the sanitizer runtime in LD_PRELOAD, which pip and an installed module
# do not get.
set -euo pipefail
src=$(cd "${1:?usage: install_test.sh SOURCE_DIR BUILD_DIR PYTHON3 EHSCTL [sanitized]}" && pwd)
build=$(cd "${2:?}" && pwd)
py=${3:?}
cli=${4:?}
if [ "${5:-}" = sanitized ]; then
  echo "skipped: a sanitizer build; its module imports only with the sanitizer runtime in LD_PRELOAD," \
       "so it is neither packaged nor installed (the release build runs this test)"
  exit 77
fi
if ! "$py" -m venv --help >/dev/null 2>&1; then
  echo "skipped: $py has no venv module (Debian: python3-venv)"; exit 77
fi
if ! "$py" -m pip --version >/dev/null 2>&1; then
  echo "skipped: $py has no pip (Debian: python3-pip)"; exit 77
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

# Nothing from the network, nothing from the user's pip configuration, no stray module path.
unset PYTHONPATH PIP_FIND_LINKS PIP_INDEX_URL PIP_EXTRA_INDEX_URL VIRTUAL_ENV
export PIP_NO_INDEX=1 PIP_CONFIG_FILE=/dev/null PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1
export PYTHONDONTWRITEBYTECODE=1 EHS_BUILD_DIR="$build" CMAKE_BUILD_PARALLEL_LEVEL=2
step() { echo "== $*"; }

step "venv"
if ! out=$("$py" -m venv --system-site-packages "$tmp/venv" 2>&1); then
  echo "$out"
  echo "skipped: $py -m venv cannot create an environment with pip (Debian: python3-venv)"; exit 77
fi
vpy=$tmp/venv/bin/python

step "pip install --no-build-isolation $src"
timeout 600 "$vpy" -m pip install --no-index --no-build-isolation "$src" >"$tmp/install.log" 2>&1 \
  || { cat "$tmp/install.log"; echo "FAIL: pip install"; exit 1; }
tail -n 1 "$tmp/install.log"

step "import ehsctl from the environment"
where=$("$vpy" -c 'import ehsctl, os; print(os.path.realpath(ehsctl.__file__))')
echo "ehsctl.__file__ = $where"
case "$where" in
  "$tmp/venv/"*) ;;
  *) echo "FAIL: ehsctl imported from $where, not from the environment"; exit 1 ;;
esac
"$vpy" -m pip show ehsctl | grep -E '^(Name|Version|Requires):'
version=$(sed -n 's/^project(ehsctl VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
got=$("$vpy" -c 'import importlib.metadata as m; print(m.version("ehsctl"))')
[ "$got" = "$version" ] || { echo "FAIL: installed version $got, CMakeLists.txt says $version"; exit 1; }

step "the same numbers as the program (paper scenario, 2 s)"
"$cli" run --set simulation.duration_s=2 --out "$tmp/cli" >/dev/null
"$vpy" - "$tmp/cli/summary.json" <<'PY'
import json, sys
import ehsctl
cli = json.load(open(sys.argv[1]))["cases"][0]["metrics"]
py = ehsctl.run(overrides={"simulation.duration_s": 2}).metrics
bad = 0
for key in ("max_abs_error_m", "rms_error_m", "iae_m_s"):
    if key not in cli:
        continue
    same = py[key] == cli[key]
    bad += not same
    print(f"{key}: module {py[key]!r}, program {cli[key]!r}: {'equal' if same else 'DIFFERENT'}")
sys.exit(1 if bad else 0)
PY

step "fmu() finds the FMU binaries the environment got beside the module"
"$vpy" - "$tmp/fmus" <<'PY'
import os, sys, zipfile
import ehsctl
out = ehsctl.fmu(out_dir=sys.argv[1], model="plant")
path = out["ehs_plant"]["path"]
here = os.path.dirname(os.path.realpath(ehsctl.__file__))
assert os.path.isfile(os.path.join(here, "ehsctl_fmu", "ehs_plant.so")), os.listdir(here)
with zipfile.ZipFile(path) as z:
    so = z.read("binaries/linux64/ehs_plant.so")
assert so == open(os.path.join(here, "ehsctl_fmu", "ehs_plant.so"), "rb").read()
print(f"{path}: {len(so)} bytes of binary, from {here}/ehsctl_fmu")
PY

step "pip wheel --no-build-isolation --no-deps $src"
timeout 600 "$vpy" -m pip wheel --no-index --no-build-isolation --no-deps "$src" -w "$tmp/dist" \
  >"$tmp/wheel.log" 2>&1 || { cat "$tmp/wheel.log"; echo "FAIL: pip wheel"; exit 1; }
wheel=$(ls "$tmp"/dist/ehsctl-"$version"-*.whl)
echo "$(basename "$wheel")"
suffix=$("$vpy" -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
"$vpy" - "$wheel" "ehsctl$suffix" "$version" <<'PY'
import sys, zipfile
wheel, module, version = sys.argv[1:]
names = zipfile.ZipFile(wheel).namelist()
for n in names:
    print("  " + n)
need = [module, f"ehsctl-{version}.dist-info/METADATA", f"ehsctl-{version}.dist-info/WHEEL",
        "ehsctl_fmu/ehs_controller.so", "ehsctl_fmu/ehs_plant.so", "ehsctl_fmu/ehs_reference.so"]
missing = [n for n in need if n not in names]
meta = zipfile.ZipFile(wheel).read(f"ehsctl-{version}.dist-info/METADATA").decode()
if "Requires-Dist: numpy" not in meta:
    missing.append("Requires-Dist: numpy in METADATA")
if missing:
    sys.exit(f"FAIL: the wheel lacks {missing}")
PY
echo "ok"
