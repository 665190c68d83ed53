#!/bin/bash
# eawdenoise-array.sbatch: denoise a frame sequence as a Slurm job array, one shard per task.
#
#   sbatch --array=0-9 farm/slurm/eawdenoise-array.sbatch 'shot/f_####.exr' 'den/f_####.exr' \
#       --frames 1-240 [other eawdenoise options]
#
# Every task runs `eawdenoise --shard auto`, which takes its shard from SLURM_ARRAY_TASK_ID,
# SLURM_ARRAY_TASK_COUNT and SLURM_ARRAY_TASK_MIN (any --array=A-B or A-B:S works), so the tasks
# together do every frame once. --skip-existing makes a requeued or resubmitted task resume:
# outputs are written atomically, so an existing one is complete. At the time limit Slurm sends
# SIGTERM; eawdenoise then stops after the frame it is writing, leaving no temporary file.
# Set EAWDENOISE to the binary if it is not on PATH.
#SBATCH --job-name=eawdenoise
#SBATCH --cpus-per-task=4
#SBATCH --output=eawdenoise-%A_%a.log
#SBATCH --requeue
set -eu
if [ $# -lt 2 ]; then
    echo "usage: sbatch --array=0-N $0 INPUT_PATTERN OUTPUT_PATTERN [eawdenoise options]" >&2
    exit 2
fi
in=$1 out=$2
shift 2
threads=()
if [ -n "${SLURM_CPUS_PER_TASK:-}" ]; then threads=(-j "$SLURM_CPUS_PER_TASK"); fi
exec "${EAWDENOISE:-eawdenoise}" "$in" -o "$out" --shard auto --skip-existing "${threads[@]}" "$@"
