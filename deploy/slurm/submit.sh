#!/usr/bin/env bash
# Submits a Patina bake to Slurm: the job array sized from `bake --plan`,
# then the stitch as a job that waits for the whole array.
#   PRESET=presets/led-countdown.toml OUT=maps/led.png FRAMES=1..48 TILES=4 deploy/slurm/submit.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
: "${PRESET:?set PRESET}" "${OUT:?set OUT}" "${TILES:=4}" "${FRAMES:=}"
frames=()
[[ -n $FRAMES ]] && frames=(--frames "$FRAMES")
tasks=$("${BAKE:-bake}" "$PRESET" -o "$OUT" "${frames[@]}" --tiles "$TILES" --plan | head -1 | tr -dc 0-9)
array=$(sbatch --parsable --export=ALL --array="0-$((tasks - 1))" "$here/bake-array.sbatch")
sbatch --parsable --export=ALL --dependency="afterok:${array%%;*}" "$here/stitch.sbatch"
echo "submitted $tasks bake tasks (job $array) and their stitch"
