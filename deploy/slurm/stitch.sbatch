#!/usr/bin/env bash
# Stitches every frame's bands once the array is done (submit.sh queues it
# with --dependency=afterok). Same settings as bake-array.sbatch; STITCH is
# the stitch binary (default `stitch` on PATH).
#SBATCH --job-name=patina-stitch
#SBATCH --output=patina-stitch-%j.log
set -euo pipefail
: "${OUT:?set OUT}" "${TILES:=4}" "${FRAMES:=}"
dir=$(dirname "$OUT") base=$(basename "$OUT") stem=${base%.*} ext=${base##*.}
stitch_frame() { # $1: the frame suffix (".0007") or empty
  local bands=()
  for ((i = 1; i <= TILES; i++)); do bands+=("$dir/$stem.tile${i}of$TILES$1.$ext"); done
  "${STITCH:-stitch}" -o "$dir/$stem$1.$ext" "${bands[@]}"
}
if [[ -z $FRAMES ]]; then
  stitch_frame ""
else
  for ((f = ${FRAMES%..*}; f <= ${FRAMES#*..}; f++)); do stitch_frame "$(printf '.%04d' "$f")"; done
fi
