#!/usr/bin/env bash
# Shrinks a study's finished runs for committing, keeping what `study report` rebuilds from:
# eval.csv, result.json, study.yaml, config.yaml, run.json, log.txt, resumes.jsonl, and the
# per-update and per-episode logs gzipped (updates.csv.gz, episodes.csv.gz; the report reads them
# as they are). Drops updates.jsonl (the same numbers as updates.csv), the per-run curve.png (the
# study's plots draw every run) and model.bin, except for the runs named with --keep-weights.
# Unfinished runs (no result.json) are left alone, so they still resume.
#   scripts/compact-study.sh results/STUDY [--keep-weights RUN_ID ...]
set -euo pipefail
dir=${1:?usage: scripts/compact-study.sh results/STUDY [--keep-weights RUN_ID ...]}
shift
keep=()
if [ "${1:-}" = --keep-weights ]; then shift; keep=("$@"); fi
n=0
for run in "$dir"/runs/*/; do
  run=${run%/}
  [ -f "$run/result.json" ] || continue
  for f in updates.csv episodes.csv; do
    [ -f "$run/$f" ] && gzip -9 -f "$run/$f"
  done
  rm -f "$run/updates.jsonl" "$run/curve.png" "$run/checkpoint.bin"
  id=$(basename "$run")
  if ! printf '%s\n' "${keep[@]}" | grep -qx "$id"; then rm -f "$run/model.bin"; fi
  n=$((n + 1))
done
echo "compact-study: $n finished runs of $dir compacted"
