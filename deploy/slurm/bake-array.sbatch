#!/usr/bin/env bash
# One task of a Patina bake on a Slurm job array: band and frame picked by
# the array index (0-based), as `bake --plan` lists them. Submit with
# submit.sh, which sizes the array from the plan and queues the stitch.
#
# Settings (environment): PRESET, OUT (e.g. maps/led.png), FRAMES (A..B or
# empty), TILES (bands per frame), SIZE (WxH), EXTRA (more bake flags), BAKE
# (the bake binary, default `bake` on PATH).
#SBATCH --job-name=patina-bake
#SBATCH --cpus-per-task=2
#SBATCH --output=patina-bake-%A_%a.log
set -euo pipefail
: "${PRESET:?set PRESET}" "${OUT:?set OUT}" "${TILES:=4}" "${SIZE:=2048x1024}" "${FRAMES:=}" "${EXTRA:=}"
frames=()
[[ -n $FRAMES ]] && frames=(--frames "$FRAMES")
# shellcheck disable=SC2086 # EXTRA holds several flags
exec "${BAKE:-bake}" "$PRESET" -o "$OUT" --size "$SIZE" "${frames[@]}" --tiles "$TILES" \
  --task-env SLURM_ARRAY_TASK_ID $EXTRA
