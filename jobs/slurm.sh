#!/usr/bin/env bash
# A painterly sequence as a Slurm job array: array task K renders frames
# FIRST + K*CHUNK .. FIRST + (K+1)*CHUNK (the last one stops at END). A frame's bytes do not depend
# on which task renders it, so the tasks together write the frames one process would.
#
#   FRAMES=0..48 CHUNK=8 OUT=frames/ sbatch --array=0-5 jobs/slurm.sh --scene scenes/knot.toml
#
# Arguments after the script are passed to `painterly animate` (scene, model, size, ...).
# PAINTERLY names the program (default: painterly on PATH). Without Slurm, set
# SLURM_ARRAY_TASK_ID yourself: tests/farm.rs runs every task index that way.
#SBATCH --job-name=painterly
#SBATCH --cpus-per-task=2
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?run as a Slurm array job (sbatch --array=0-N) or set it}"
frames=${FRAMES:?FRAMES=START..END, the whole sequence}
chunk=${CHUNK:?CHUNK=frames per array task}
out=${OUT:?OUT=the frames folder}
start=${frames%..*}
end=${frames#*..}
first=$((start + SLURM_ARRAY_TASK_ID * chunk))
last=$((first + chunk < end ? first + chunk : end))
if [ "$first" -ge "$end" ]; then
    echo "array task $SLURM_ARRAY_TASK_ID starts past the sequence ($frames): nothing to render"
    exit 0
fi
exec "${PAINTERLY:-painterly}" animate --frames "$first..$last" --out "$out" "$@"
