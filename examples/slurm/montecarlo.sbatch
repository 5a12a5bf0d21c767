#!/bin/bash
# A Monte Carlo study of 10^6 runs on a Slurm cluster: MPI ranks across nodes, threads within
# each rank. Submit with `sbatch examples/slurm/montecarlo.sbatch`; resubmit the same script
# after a time limit or a node failure, and it continues from its checkpoint (docs/scaling.md).
#SBATCH --job-name=ehsctl-montecarlo
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1          # one rank per node ...
#SBATCH --cpus-per-task=32           # ... with a thread per core
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120            # SIGTERM two minutes before the limit: ehsctl checkpoints and stops
#SBATCH --output=ehsctl-montecarlo-%j.log
set -euo pipefail

EHSCTL=${EHSCTL:-$HOME/ehsctl/build/release/ehsctl}
OUT=${OUT:-$SCRATCH/ehsctl/mc-1e6}    # on a file system every node sees
U=()
for p in mass_kg damping_n_s_m bulk_modulus_pa leakage_m3_s_pa discharge_coeff half_volume_m3 supply_pressure_pa; do
  U+=(--set "uncertainty.$p=\"uniform 20%\"")
done
ARGS=(scenarios/paper.toml "${U[@]}" --runs 1000000 --seed 2026 --threads "$SLURM_CPUS_PER_TASK" --no-figures -q)

# A first submission starts the batch; a later one resumes it.
if [ -f "$OUT/.ehsctl-partial/checkpoint.json" ]; then
  ARGS+=(--resume "$OUT")
else
  ARGS+=(--out "$OUT")
fi
srun --cpu-bind=none "$EHSCTL" montecarlo "${ARGS[@]}"
