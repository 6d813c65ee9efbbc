#!/usr/bin/env bash
# scripts/carracing-ensemble.sh (and carracing-pair.sh) with stand-ins for ppo-train and ppo-eval
# that log how they were called: fresh runs start, checkpointed ones resume, finished ones are not
# trained again, a failed run stops the script before any scoring, and the ensemble is scored with
# every member. Bad seeds are refused before anything runs.
#   tests/scripts/test_carracing_ensemble.sh path/to/scripts
set -euo pipefail
scripts=${1:?usage: test_carracing_ensemble.sh path/to/scripts}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# The stand-in ppo-train: --out DIR (fresh) or --resume DIR; a seed listed in FAIL_SEEDS exits 1.
cat > "$work/train" <<'SH'
#!/usr/bin/env bash
dir= seed= mode=fresh config=
while [ $# -gt 0 ]; do
  case $1 in --out) dir=$2; shift ;; --resume) dir=$2; mode=resume; shift ;; --seed) seed=$2; shift ;;
    --config) config=$2; shift ;; esac
  shift
done
echo "$mode $(basename "$dir")" >> "$CALLS"
[ -z "$config" ] || echo "config $config" >> "$CALLS"
case " ${FAIL_SEEDS:-} " in *" ${dir##*seed} "*) echo "step 1024 ..."; exit 1 ;; esac
echo "step 2000000 ..."
touch "$dir/model.bin"
echo "ppo-train: done: 2000000 agent steps"
SH
cat > "$work/eval" <<'SH'
#!/usr/bin/env bash
echo "eval $*" >> "$CALLS"
SH
chmod +x "$work/train" "$work/eval"
export PPO_TRAIN="$work/train" PPO_EVAL="$work/eval" ENSEMBLE_POLL_S=0.05 CALLS="$work/calls"
run() { : > "$CALLS"; "$scripts/carracing-ensemble.sh" "$@"; }

for bad in "7" "7 x" "7 8 7" "7 -1"; do
  # shellcheck disable=SC2086
  if run "$work/bad" $bad > /dev/null 2> "$work/err"; then fail "seeds '$bad': accepted"; fi
  [ ! -s "$CALLS" ] || fail "seeds '$bad': something ran"
done
grep -q "seed 7 is given twice" <("$scripts/carracing-ensemble.sh" "$work/bad" 7 8 7 2>&1) || fail "a repeated seed is not named"
if PPO_EVAL=/nonexistent run "$work/bad" 7 8 2> "$work/err"; then fail "a missing ppo-eval: accepted"; fi
grep -q "/nonexistent is not built" "$work/err" || fail "the missing binary is not named"

# Seed 8 was cut short (a checkpoint), seed 9 finished earlier, seed 7 is fresh.
mkdir -p "$work/t/seed8" "$work/t/seed9"
touch "$work/t/seed8/checkpoint.bin" "$work/t/seed9/model.bin"
echo "ppo-train: done: 2000000 agent steps" > "$work/t/seed9/log.txt"
run "$work/t" 7 8 9 > "$work/out"
grep -qx "fresh seed7" "$CALLS" || fail "the fresh seed did not start"
grep -qx "config carracing_cnn" "$CALLS" || fail "the fresh seed was not given the default recipe"
grep -qx "resume seed8" "$CALLS" || fail "the checkpointed seed did not resume"
! grep -q "seed9" <(grep -v '^eval' "$CALLS") || fail "the finished seed was trained again"
grep -q "seed9 is finished" "$work/out" || fail "the finished seed is not reported"
grep -q "^seed 7: step 2000000" "$work/out" || fail "no progress line for seed 7"
grep -qx "eval --checkpoint $work/t/seed7 --ensemble $work/t/seed8 $work/t/seed9 --episodes 100 --threads 1 --out $work/t/triple_eval100.json --worst-video $work/t/triple_worst.gif" "$CALLS" \
  || fail "the triple was not scored with every member: $(grep '^eval' "$CALLS")"

# A run that fails: no scoring, and the message names the seed and the way on.
if FAIL_SEEDS=12 run "$work/f" 11 12 2> "$work/err" > /dev/null; then fail "a failed run: exit 0"; fi
grep -q "seed 12 did not finish" "$work/err" || fail "the failed seed is not named"
! grep -q '^eval' "$CALLS" || fail "an ensemble with a failed member was scored"

# RECIPE names the members' recipe; a name that is not one is refused before anything runs.
RECIPE=carracing_cnn_skips run "$work/r" 5 6 > /dev/null
[ "$(grep -c '^config carracing_cnn_skips$' "$CALLS")" = 2 ] || fail "RECIPE was not given to both runs: $(cat "$CALLS")"
if RECIPE="../x" run "$work/bad" 5 6 2> "$work/err"; then fail "a bad RECIPE: accepted"; fi
[ ! -s "$CALLS" ] || fail "a bad RECIPE: something ran"
grep -q "RECIPE must name a recipe" "$work/err" || fail "the bad RECIPE is not named"

# The pair script: the same with two seeds (1 and 2 unless given) and the pair's file names.
: > "$CALLS"
"$scripts/carracing-pair.sh" "$work/p" > /dev/null
grep -q "^eval --checkpoint $work/p/seed1 --ensemble $work/p/seed2 .*--out $work/p/pair_eval100.json --worst-video $work/p/pair_worst.gif" "$CALLS" \
  || fail "the pair was not scored as a pair: $(grep '^eval' "$CALLS")"
echo "carracing-ensemble: all checks passed"
