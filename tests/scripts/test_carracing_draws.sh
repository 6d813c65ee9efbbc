#!/usr/bin/env bash
# scripts/carracing-draws.sh with a stand-in for ppo-eval whose score depends on the members: every
# pair and triple is scored once with all its members, a second call scores none again, the summary
# counts the draws that pass, a draw scored on other tracks is refused, and bad runs or sizes are
# refused before anything runs.
#   tests/scripts/test_carracing_draws.sh path/to/scripts
set -euo pipefail
scripts=${1:?usage: test_carracing_draws.sh path/to/scripts}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# The stand-in: a draw scores 855 + 10 per member with std 50 (pairs fail, triples pass), 100 less
# with the run named weak in it; it logs how it was called.
cat > "$work/eval" <<'SH'
#!/usr/bin/env bash
echo "$*" >> "$CALLS"
members=0 out= seed= weak=0
while [ $# -gt 0 ]; do
  case $1 in
    --checkpoint) members=1; [[ $2 == *weak* ]] && weak=1; shift ;;
    --ensemble) shift; while [ $# -gt 0 ] && [[ $1 != --* ]]; do members=$((members + 1)); [[ $1 == *weak* ]] && weak=1; shift; done; continue ;;
    --out) out=$2; shift ;;
    --seed) seed=$2; shift ;;
  esac
  shift
done
case $out in *"${FAIL_DRAW:-none}.json") echo "ppo-eval: broken" >&2; exit 1 ;; esac
mean=$((855 + 10 * members - 100 * weak))
printf '{"episodes": 4, "first_seed": %s, "mean": %s, "std": 50, "lap_finished_rate": 0.25, "returns": [%s, %s, 700, 900], "distribution": {"iqm": %s}}\n' \
  "$seed" "$mean" "$mean" "$mean" "$mean" > "$out"
SH
chmod +x "$work/eval"
export PPO_EVAL="$work/eval" EPISODES=4 CALLS="$work/calls"
for r in a b c weak; do mkdir -p "$work/runs/$r"; touch "$work/runs/$r/model.bin"; done
mkdir -p "$work/runs/empty"
R=$work/runs

refused() {  # WHAT PATTERN ARGS...: the call fails, names the problem, and runs nothing
  local what=$1 pattern=$2
  shift 2
  : > "$CALLS"
  if "$scripts/carracing-draws.sh" "$@" > /dev/null 2> "$work/err"; then fail "$what: accepted"; fi
  grep -q -- "$pattern" "$work/err" || fail "$what: the message does not say '$pattern': $(cat "$work/err")"
  [ ! -s "$CALLS" ] || fail "$what: something ran"
}
refused "one run" "at least two runs" "$work/o" "$R/a"
refused "a run without weights" "$R/empty has no model.bin" "$work/o" "$R/a" "$R/empty"
refused "two runs of one name" "two runs are named a" "$work/o" "$R/a" "a=$R/b"
refused "a bad name" "not 'x/y'" "$work/o" "$R/a" "x/y=$R/b"
SIZES="2 5" refused "a size above the runs" "SIZES must hold sizes from 2" "$work/o" "$R/a" "$R/b" "$R/c"
JOBS=0 refused "no jobs" "JOBS must be a positive integer" "$work/o" "$R/a" "$R/b" "$R/c"

: > "$CALLS"
"$scripts/carracing-draws.sh" "$work/o" "$R/a" "$R/b" "$R/c" "w=$R/weak" > "$work/out"
[ "$(wc -l < "$CALLS")" = 10 ] || fail "four runs: $(wc -l < "$CALLS") draws scored, not 6 pairs + 4 triples"
grep -q -- "--checkpoint $R/a --ensemble $R/b $R/c --episodes 4 --seed 2000000000 --threads 1 --out $work/o/k3/a+b+c.json" "$CALLS" \
  || fail "the triple a+b+c was not scored with its members: $(cat "$CALLS")"
[ -f "$work/o/k2/c+w.json" ] || fail "a named run's draw is not filed under its name"
grep -q "^carracing-draws: 10 of 10 draws scored (.* ETA 0 min)$" "$work/out" || fail "no progress line: $(cat "$work/out")"
[ "$(grep -c ',1$' "$work/o/draws.csv")" = 1 ] || fail "passing draws: $(cat "$work/o/draws.csv")"
grep -q "^3,a+b+c,885.0,50.0,885.0,0.25,1,1$" "$work/o/draws.csv" || fail "the row of a+b+c: $(cat "$work/o/draws.csv")"
grep -q "^| 2 | 6 | 0 | 0.00 ± 0.00 | 825.0 ± 50.0 | 775.0 | 875.0 | 825.0 |$" "$work/o/draws.md" || fail "the pairs' summary: $(cat "$work/o/draws.md")"
grep -q "^| 3 | 4 | 1 | 0.25 ± 0.75 | 810.0 ± 75.0 | 785.0 | 885.0 | 810.0 |$" "$work/o/draws.md" || fail "the triples' summary: $(cat "$work/o/draws.md")"

: > "$CALLS"
"$scripts/carracing-draws.sh" "$work/o" "$R/a" "$R/b" "$R/c" "w=$R/weak" > "$work/out"
[ ! -s "$CALLS" ] || fail "a second call scored again: $(cat "$CALLS")"
grep -q "0 of 10 draws scored now" "$work/out" || fail "the second call does not say nothing was left"

# A draw whose ppo-eval fails: the call fails and names it, the others are kept, and the same call
# afterwards scores only that one.
rm "$work/o/k2/b+c.json"
if FAIL_DRAW=b+c "$scripts/carracing-draws.sh" "$work/o" "$R/a" "$R/b" "$R/c" "w=$R/weak" > /dev/null 2> "$work/err"; then
  fail "a failed draw: exit 0"
fi
grep -q "k2/b+c.json failed; see" "$work/err" || fail "the failed draw is not named: $(cat "$work/err")"
: > "$CALLS"
"$scripts/carracing-draws.sh" "$work/o" "$R/a" "$R/b" "$R/c" "w=$R/weak" > "$work/out"
[ "$(wc -l < "$CALLS")" = 1 ] && grep -q "k2/b+c.json" "$CALLS" || fail "after a failure: $(cat "$CALLS")"

SEED=3000000000 "$scripts/carracing-draws.sh" "$work/o" "$R/a" "$R/b" "$R/c" "w=$R/weak" > /dev/null 2> "$work/err" \
  && fail "draws scored on other tracks: accepted"
grep -q "remove it to re-score the draw" "$work/err" || fail "a stale draw is not named: $(cat "$work/err")"
echo "carracing-draws: all checks passed"
