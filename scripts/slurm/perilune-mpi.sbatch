#!/bin/bash
# One Perilune campaign over several nodes with MPI (docs/campaigns.md, "MPI"): rank 0 writes
# the results file, one worker rank per node flies batches on all of that node's CPUs.
# Submit: sbatch scripts/slurm/perilune-mpi.sbatch CAMPAIGN.toml OUT.h5
# Resume an interrupted or timed-out job: the same command with --resume (add it below).
#SBATCH --job-name=perilune
#SBATCH --nodes=4
#SBATCH --ntasks=5
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=perilune-%j.log
set -euo pipefail
campaign=${1:?campaign file}; out=${2:?results file}
# Rank 0 mostly waits for messages; it shares a node with a worker.
srun --cpu-bind=none perilune run "$campaign" --out "$out" --threads "${SLURM_CPUS_PER_TASK}" --progress log
