#!/usr/bin/env bash
# Installs the Debian packages ehsctl needs, when any is missing. Safe to run repeatedly.
#   bash scripts/install-deps.sh          everything: the build, the tests, the benchmarks, the chip
#   bash scripts/install-deps.sh --main   what the main command (scripts/run.sh) needs: the
#                                         program's build and its figures
set -euo pipefail

# The main job's: configuring the release tree with EHS_BUILD_FULL=OFF, building the program
# ehsctl and drawing the paper's figures. (Ceres, NLopt, FFTW, Eigen, libzip and GoogleTest are
# for ehsctl-full and the tests.)
main_packages=(
  cmake g++ make pkg-config libboost-dev libfmt-dev nlohmann-json3-dev libcli11-dev libtomlplusplus-dev
  libmatio-dev gnuplot-nox
)

packages=(
  cmake g++ make pkg-config # toolchain
  libboost-dev              # Boost.Odeint (header-only)
  libfmt-dev                # formatting
  nlohmann-json3-dev        # summary.json
  libcli11-dev              # the command line
  libtomlplusplus-dev       # scenario files
  libzip-dev                # writing FMUs (ehsctl fmu)
  libmatio-dev              # MAT-file output (--format mat)
  gnuplot-nox               # figures (pngcairo and svg terminals)
  libgtest-dev              # tests
  libbenchmark-dev          # bench/
  libceres-dev              # ehs/fit: identification (Ceres Solver, with Eigen)
  libsundials-dev           # bench/: CVODE and ARKODE beside ehsctl's integrators
  libnlopt-cxx-dev          # ehsctl tune: global and local optimisers
  libfftw3-dev              # ehsctl frf: spectral estimates (ehs/freq)
  libeigen3-dev             # ehsctl linearize: eigenvalues and Bode (ehs/freq; header-only)
  libopenmpi-dev openmpi-bin   # montecarlo across ranks (mpirun); optional at build time
  python3                   # the output-contract check in the tests
  python3-dev python3-numpy pybind11-dev python3-pybind11   # the Python module (python/)
  python3-matplotlib        # examples/paper.py
  python3-pytest            # tests/python
  python3-venv python3-pip python3-setuptools python3-wheel   # pip install . (pyproject.toml), offline
  python3-pandas python3-tqdm jupyter-nbconvert python3-ipykernel python3-nbformat   # the notebook
  unzip                     # tests/fmi: looking inside the FMUs
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev   # embedded/: the laws cross-built for Cortex-M
  qemu-system-arm           # embedded/: the emulated M7 and M4F the tests run them on
)

case "${1:-}" in
  --main) packages=("${main_packages[@]}") ;;
  "") ;;
  *) echo "usage: bash scripts/install-deps.sh [--main]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "ehsctl: installing Debian packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "ehsctl: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
$sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
# env inside sudo: sudo's env_reset would drop a variable set before it.
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
