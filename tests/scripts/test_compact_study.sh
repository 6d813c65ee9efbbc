#!/usr/bin/env bash
# scripts/compact-study.sh on a made-up study folder: logs gzipped, checkpoints of finished runs
# dropped, and weights deleted only when the caller says which (a typo or a forgotten flag must not
# cost a run its model.bin).
#   tests/scripts/test_compact_study.sh path/to/compact-study.sh
set -euo pipefail
compact=${1:?usage: test_compact_study.sh path/to/compact-study.sh}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
make_study() {
  rm -rf "$work/s"
  mkdir -p "$work/s/runs/"{a-s1,a-s2,b-s1}
  for r in a-s1 a-s2; do
    touch "$work/s/runs/$r/"{result.json,model.bin,checkpoint.bin,updates.jsonl}
    echo "update,step" > "$work/s/runs/$r/updates.csv"
  done
  touch "$work/s/runs/b-s1/"{model.bin,checkpoint.bin}  # unfinished: no result.json
  echo "update,step" > "$work/s/runs/b-s1/updates.csv"
}
has() { [ -e "$work/s/runs/$1" ] || fail "$1 is gone"; }
hasnt() { [ ! -e "$work/s/runs/$1" ] || fail "$1 is still there"; }

make_study
if "$compact" "$work/s" 2> "$work/err"; then fail "no weight flag: accepted"; fi
grep -q "a-s1 a-s2" "$work/err" || fail "the refusal does not name the runs holding weights"
has a-s1/model.bin; has a-s1/updates.csv; has a-s2/checkpoint.bin  # refused before touching anything

if "$compact" "$work/s" --keep-weights a-s3 2> /dev/null; then fail "an unknown run to keep: accepted"; fi
has a-s2/model.bin
if "$compact" "$work/s" --drop-weights a-s1 2> /dev/null; then fail "--drop-weights with run names: accepted"; fi
has a-s2/model.bin

"$compact" "$work/s" --keep-weights a-s1 > /dev/null
has a-s1/model.bin; hasnt a-s2/model.bin
has a-s1/updates.csv.gz; hasnt a-s1/updates.csv; hasnt a-s1/updates.jsonl; hasnt a-s1/checkpoint.bin
has b-s1/model.bin; has b-s1/checkpoint.bin; has b-s1/updates.csv  # unfinished: left to resume

"$compact" "$work/s" --hand-over --drop-weights > /dev/null
hasnt a-s1/model.bin
has b-s1/checkpoint.bin; hasnt b-s1/model.bin; has b-s1/updates.csv.gz

"$compact" "$work/s" > /dev/null || fail "no weights left to ask about, yet refused"
echo "compact-study: all checks passed"
