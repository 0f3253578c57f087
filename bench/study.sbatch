#!/bin/bash
# A study shared over a Slurm job array, run from the repository's root (README, "The study"):
#   sbatch --array=1-N bench/study.sbatch [STUDY [DIR]]    (defaults bench/study.txt, results)
# Task K of the array (indices 1 to N) runs share K/N into DIR, a folder every node sees; once
# all are done, `reconbench merge DIR` joins them. A share that is preempted and requeued goes
# on where it stopped (bench skips the jobs already done).
#SBATCH --array=1-8
#SBATCH --cpus-per-task=4
#SBATCH --requeue
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit it as a job array: sbatch --array=1-N bench/study.sbatch}"
exec build/reconbench bench "${1:-bench/study.txt}" -o "${2:-results}" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT"
