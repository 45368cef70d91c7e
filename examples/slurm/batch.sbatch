#!/bin/bash
# A Slurm job array labelling a dataset with `boxgrasp batch`: 100 tasks, each one shard of the
# manifest, all writing into one shared folder. boxgrasp reads its shard from Slurm itself
# ($SLURM_ARRAY_TASK_ID less $SLURM_ARRAY_TASK_MIN, of $SLURM_ARRAY_TASK_COUNT). Resubmitting
# the same script resumes: complete objects are skipped, failed ones tried again.
#
#   sbatch examples/slurm/batch.sbatch
#   sbatch --dependency=afterany:JOBID --wrap 'boxgrasp merge dataset'   # once the array ends
#
#SBATCH --job-name=boxgrasp-batch
#SBATCH --array=0-99
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=04:00:00
#SBATCH --output=logs/%x-%A_%a.out

set -euo pipefail

# Exit code 4: some objects failed (each in dataset/objects/ID/error.json); the others are
# written, so the task's work is not lost.
boxgrasp batch manifest.txt --out dataset \
    --hand softhand-paper --boxes 5 --per-box 40 --seed 0 \
    --success-criterion all \
    --threads "${SLURM_CPUS_PER_TASK:-2}" \
    --progress json
