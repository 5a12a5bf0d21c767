#!/usr/bin/env bash
# Regenerates what docs/reproduction.md shows: the paper study with its figures (copied to
# docs/figures/), Theorem 1's numbers, and the sensitivity sweeps (results/sensitivity/).
#   bash scripts/reproduction.sh       (about 2 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ehsctl=./build/release/ehsctl
$ehsctl reproduce --out results/paper
mkdir -p docs/figures
cp results/paper/fig[1-7].png docs/figures/
$ehsctl bounds | tee results/paper/bounds.txt
out=results/sensitivity
$ehsctl sweep --cases paper --set simulation.integrator=rk4 --vary controller.xi=1e-10,1e-9,1e-8,1e-7,1e-6,1e-5,1e-4,1e-3 --out $out/xi
$ehsctl sweep --cases paper --set simulation.integrator=rk4 --vary simulation.dt_s=1e-6,2e-6,5e-6,1e-5,2e-5,5e-5,1e-4 --out $out/dt
$ehsctl sweep --cases paper --set simulation.mode=sampled --vary simulation.sample_time_s=1e-5,5e-5,1e-4,2e-4,5e-4,1e-3 --out $out/sample_time
$ehsctl sweep --cases paper --set simulation.integrator=rk4 --vary valve.law=signed,unsigned --out $out/valve_law
$ehsctl sweep --cases paper --set simulation.integrator=rk4 --vary controller.valve_law=signed,unsigned --out $out/controller_valve_law
$ehsctl sweep --cases paper --set simulation.integrator=rk4 --vary controller.sigma_input_scale_per_pa=1e-6,1e-5,1e-4,1e-3 --out $out/sigma_scale
$ehsctl sweep --cases paper --set simulation.integrator=rk4 --vary controller.xi=1e-10,1e-8,1e-6,1e-4 --vary controller.sigma_input_scale_per_pa=1e-6,1e-5,1e-4,1e-3 --out $out/xi_sigma_scale
# The paper's window errors under Simulink's ode45 defaults (about 1 min).
if [ -x ./build/release/bench/ehs_simulink_ode45 ]; then
  ./build/release/bench/ehs_simulink_ode45 | tee $out/simulink_ode45.md
fi
echo "docs/figures/, results/sensitivity/*/sweep.md and results/sensitivity/simulink_ode45.md are up to date; docs/reproduction.md quotes them."
