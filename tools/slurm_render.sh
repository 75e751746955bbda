#!/usr/bin/env bash
# One pivol image as a Slurm job array: each task renders its own sample range of every pixel
# (`pivol render --samples A:B`), and a job that runs when all tasks have succeeded merges the
# parts into the image one run would give (`pivol merge`, bit for bit).
#
#   tools/slurm_render.sh SCENE.json OUT.exr SPP TASKS [extra pivol render options...]
#
# submits both jobs (sbatch) and prints their ids. Run on a login node from the repository root
# (or set PIVOL to the binary). Each task uses the cores Slurm gives it (--cpus-per-task, default
# below); set SBATCH_* variables or edit the #SBATCH lines for your partition and time limit.
# Parts go to OUT.parts/; a task that fails leaves the merge unrun (afterok) and its part can
# be rerun alone with `sbatch --array=I tools/slurm_render.sh ...` as printed below.
#SBATCH --job-name=pivol
#SBATCH --cpus-per-task=16
#SBATCH --time=04:00:00
set -euo pipefail
PIVOL=${PIVOL:-build/bin/pivol}

if [ -n "${PIVOL_SLURM_TASK:-}" ]; then  # inside one array task
    scene=$1 out=$2 spp=$3 tasks=$4
    shift 4
    i=$SLURM_ARRAY_TASK_ID
    first=$((spp * i / tasks)) end=$((spp * (i + 1) / tasks))
    threads=()
    [ -n "${SLURM_CPUS_PER_TASK:-}" ] && threads=(-t "$SLURM_CPUS_PER_TASK")
    exec "$PIVOL" render "$scene" --samples "$first:$end" "${threads[@]}" -q --no-png -o "$out.parts/part_$i.exr" "$@"
fi
if [ -n "${PIVOL_SLURM_MERGE:-}" ]; then  # the merge job
    out=$1
    exec "$PIVOL" merge "$out".parts/part_*.exr -o "$out"
fi

[ $# -ge 4 ] || { sed -n '2,13p' "$0" >&2; exit 2; }
scene=$1 out=$2 spp=$3 tasks=$4
[ "$tasks" -ge 1 ] && [ "$spp" -ge "$tasks" ] || { echo "need 1 <= TASKS <= SPP" >&2; exit 2; }
mkdir -p "$out.parts"
array=$(sbatch --parsable --export=ALL,PIVOL_SLURM_TASK=1 --array=0-$((tasks - 1)) \
    --output="$out.parts/task_%a.log" "$0" "$@")
merge=$(sbatch --parsable --export=ALL,PIVOL_SLURM_MERGE=1 --dependency=afterok:"$array" --cpus-per-task=1 \
    --output="$out.parts/merge.log" "$0" "$out")
echo "array job $array ($tasks tasks), merge job $merge -> $out"
echo "rerun one failed task: sbatch --export=ALL,PIVOL_SLURM_TASK=1 --array=I $0 $*"
