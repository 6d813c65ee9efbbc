#!/usr/bin/env bash
# Shrinks a study's finished runs for committing, keeping what `study report` rebuilds from:
# eval.csv, result.json, study.yaml, config.yaml, run.json, log.txt, resumes.jsonl, and the
# per-update and per-episode logs gzipped (updates.csv.gz, episodes.csv.gz; the report reads them
# as they are). Drops updates.jsonl (the same numbers as updates.csv), the per-run curve.png (the
# study's plots draw every run) and, when asked, model.bin.
# Unfinished runs (no result.json) are left alone, so they still resume; with --hand-over they are
# compacted too, for handing a paused study to another machine: their logs gzipped (updates.jsonl
# included), checkpoint.bin kept, model.bin and curve.png dropped (a resume rewrites both). Only a
# ppo-train or dqn-train that restores gzipped logs on resuming (from commit c89841e) can continue
# such a run.
# Deleting weights cannot be undone, so a finished run's model.bin goes only when asked: with
# --keep-weights the runs not named lose theirs, with --drop-weights all do; with neither, the
# script refuses while any finished run still has its model.bin.
#   scripts/compact-study.sh results/STUDY [--hand-over] [--drop-weights | --keep-weights RUN_ID ...]
set -euo pipefail
usage="usage: scripts/compact-study.sh results/STUDY [--hand-over] [--drop-weights | --keep-weights RUN_ID ...]"
dir=${1:?$usage}
shift
hand_over=0
if [ "${1:-}" = --hand-over ]; then hand_over=1; shift; fi
keep=()
weights=ask
if [ "${1:-}" = --drop-weights ] && [ $# -eq 1 ]; then weights=chosen
elif [ "${1:-}" = --keep-weights ]; then shift; keep=("$@"); weights=chosen
elif [ $# -gt 0 ]; then echo "$usage" >&2; exit 2; fi
[ -d "$dir/runs" ] || { echo "compact-study: no runs/ under '$dir'" >&2; exit 2; }
for id in "${keep[@]}"; do  # a mistyped name would cost every other run its weights
  [ -d "$dir/runs/$id" ] || { echo "compact-study: --keep-weights names '$id', which is not a run under $dir/runs" >&2; exit 2; }
done
if [ "$weights" = ask ]; then
  holding=()
  for run in "$dir"/runs/*/; do
    [ -f "$run/result.json" ] && [ -f "$run/model.bin" ] && holding+=("$(basename "$run")")
  done
  if [ ${#holding[@]} -gt 0 ]; then
    echo "compact-study: finished runs still hold their weights: ${holding[*]}" >&2
    echo "  name the ones to keep with --keep-weights RUN_ID ... (the others are deleted), or pass --drop-weights" >&2
    exit 2
  fi
fi
n=0
m=0
for run in "$dir"/runs/*/; do
  run=${run%/}
  finished=0
  [ -f "$run/result.json" ] && finished=1
  [ "$finished" = 1 ] || [ "$hand_over" = 1 ] || continue
  logs=(updates.csv episodes.csv)
  [ "$finished" = 1 ] || logs+=(updates.jsonl)  # a resumed run appends to it; a finished one drops it
  for f in "${logs[@]}"; do
    [ -f "$run/$f" ] && gzip -9 -f "$run/$f"
  done
  rm -f "$run/curve.png"
  if [ "$finished" = 0 ]; then
    rm -f "$run/model.bin"  # the checkpoint holds the weights; the resume rewrites model.bin
    m=$((m + 1))
    continue
  fi
  rm -f "$run/updates.jsonl" "$run/checkpoint.bin"
  id=$(basename "$run")
  if ! printf '%s\n' "${keep[@]}" | grep -qx "$id"; then rm -f "$run/model.bin"; fi
  n=$((n + 1))
done
echo "compact-study: $n finished runs of $dir compacted$([ "$hand_over" = 1 ] && echo ", $m unfinished ones for hand-over")"
