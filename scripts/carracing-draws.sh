#!/usr/bin/env bash
# What a blind draw of an ensemble recipe scores: drives every pair and every triple (or the sizes
# in SIZES) of the runs given as one (ppo-eval --ensemble, the mean rule) on the same tracks, and
# summarises, per size, how many pass the bar (mean >= 880, std <= 60) and the mean of their means.
# The draws share members, so they estimate what one draw scores, not how independent trials vary.
# Writes, under OUT_DIR:
#   k<K>/<name>+<name>[+...].json   each draw's ppo-eval --out (kept and reused if present, so an
#                                   interrupted call continues where it stopped)
#   draws.csv                       a row per draw: size, members, mean, std, iqm, laps, under_750, passes
#   draws.md                        per size: draws, passing, mean of means (each with its jackknife
#                                   standard error over the runs), lowest and highest mean
# A run is DIR (named by its folder) or NAME=DIR. PPO_EVAL, JOBS (2 at a time), EPISODES (100) and
# SEED (ppo-eval's first track, 2e9: the held-out tracks) may be set in the environment.
#   scripts/carracing-draws.sh OUT_DIR RUN RUN [RUN ...]
set -euo pipefail
usage="usage: scripts/carracing-draws.sh OUT_DIR RUN RUN [RUN ...]   (RUN: DIR or NAME=DIR)"
me=carracing-draws
out=${1:?$usage}
shift
[ $# -ge 2 ] || { echo "$me: give at least two runs ($usage)" >&2; exit 2; }
names=() dirs=()
declare -A seen=()
for arg in "$@"; do
  if [[ "$arg" == *=* ]]; then name=${arg%%=*} dir=${arg#*=}; else dir=$arg name=$(basename "$arg"); fi
  [[ "$name" =~ ^[A-Za-z0-9._-]+$ ]] || { echo "$me: a run's name may hold letters, digits, '.', '_' and '-', not '$name' (give NAME=DIR)" >&2; exit 2; }
  [ -f "$dir/model.bin" ] || { echo "$me: $dir has no model.bin (train it first, or give another run)" >&2; exit 2; }
  [ -z "${seen[$name]:-}" ] || { echo "$me: two runs are named $name; give them names as NAME=DIR" >&2; exit 2; }
  seen[$name]=1 names+=("$name") dirs+=("$dir")
done
n=${#names[@]}
sizes=${SIZES:-2 3}
for k in $sizes; do
  [[ "$k" =~ ^[0-9]+$ ]] && [ "$k" -ge 2 ] && [ "$k" -le "$n" ] \
    || { echo "$me: SIZES must hold sizes from 2 to the number of runs ($n), not '$k'" >&2; exit 2; }
done
jobs_max=${JOBS:-2}
[[ "$jobs_max" =~ ^[1-9][0-9]*$ ]] || { echo "$me: JOBS must be a positive integer, not '$jobs_max'" >&2; exit 2; }
evaluate=${PPO_EVAL:-build/ppo/ppo-eval}
[ -x "$evaluate" ] || { echo "$me: $evaluate is not built (scripts/build.sh build), or set PPO_EVAL" >&2; exit 2; }
episodes=${EPISODES:-100}
seed=${SEED:-2000000000}

# Every K-combination of 0..n-1, one per line, in lexicographic order.
combinations() {
  python3 -c 'import itertools, sys
for c in itertools.combinations(range(int(sys.argv[1])), int(sys.argv[2])): print(*c)' "$n" "$1"
}
score() {  # FILE INDEX...: one draw, the first index driving with the others as one
  local file=$1 first=$2
  shift 2
  local members=()
  for i in "$@"; do members+=("${dirs[$i]}"); done
  "$evaluate" --checkpoint "${dirs[$first]}" --ensemble "${members[@]}" --episodes "$episodes" \
    --seed "$seed" --threads 1 --out "$file" > "$file.log" 2>&1 \
    && rm -f "$file.log" || echo "$me: ppo-eval for $file failed; see $file.log" >&2
}
# Every draw's file and members first, so the progress lines know how many are left.
expected=() pending=() members_of=()
for k in $sizes; do
  mkdir -p "$out/k$k"
  while read -r -a idx; do
    label=${names[${idx[0]}]}
    for i in "${idx[@]:1}"; do label+="+${names[$i]}"; done
    expected+=("$out/k$k/$label.json")
    [ -f "$out/k$k/$label.json" ] && continue
    pending+=("$out/k$k/$label.json") members_of+=("${idx[*]}")
  done < <(combinations "$k")
done
todo=${#pending[@]} total=${#expected[@]}
start=$SECONDS last_done=0
progress() {  # a line each time draws have ended: how many are done, and when the rest will be
  local done=0 file
  for file in "${pending[@]}"; do [ -f "$file" ] && done=$((done + 1)); done
  [ "$done" -gt "$last_done" ] || return 0
  last_done=$done
  local spent=$((SECONDS - start))
  echo "$me: $done of $todo draws scored ($((spent / done)) s each with $jobs_max at a time, ETA $(( spent * (todo - done) / done / 60 )) min)"
}
for j in "${!pending[@]}"; do
  # shellcheck disable=SC2086  # the members' indices, split on purpose
  score "${pending[$j]}" ${members_of[$j]} &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || true; progress; done
done
while [ -n "$(jobs -rp)" ]; do wait -n || true; progress; done
wait
progress  # the draws that ended after the last check
# A draw is done when its file is there (ppo-eval writes it atomically at the end).
for file in "${expected[@]}"; do
  [ -f "$file" ] || { echo "$me: not every draw was scored; rerun the same command to score the rest" >&2; exit 1; }
done
echo "$me: $todo of $total draws scored now, the rest were there"
# The summary reads this call's draws only, so other runs' draws under OUT_DIR do not mix in.
python3 - "$(dirname "$0")" "$out" "$episodes" "$seed" "$sizes" "${expected[@]}" <<'PY'
import csv, io, json, os, sys
sys.path.insert(0, sys.argv[1])
from draws_stats import jackknife, passes
out, episodes, seed, sizes, paths = sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5].split(), sys.argv[6:]
rows = []
for k in sizes:
    for path in [p for p in paths if os.path.basename(os.path.dirname(p)) == f"k{k}"]:
        e = json.load(open(path))
        if e["episodes"] != episodes or e["first_seed"] != seed:
            sys.exit(f"carracing-draws: {path} scored {e['episodes']} tracks from {e['first_seed']}, "
                     f"not {episodes} from {seed}; remove it to re-score the draw")
        under = sum(r < 750 for r in e["returns"])
        rows.append({"size": int(k), "members": os.path.basename(path)[:-5], "mean": e["mean"],
                     "std": e["std"], "iqm": e["distribution"]["iqm"], "laps": e["lap_finished_rate"],
                     "under_750": under, "passes": int(passes(e["mean"], e["std"]))})
def write_atomic(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)
with io.StringIO() as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({**r, **{c: f"{r[c]:.1f}" for c in ("mean", "std", "iqm")}, "laps": f"{r['laps']:.2f}"})
    write_atomic(f"{out}/draws.csv", f.getvalue())
members = lambda r: r["members"].split("+")
def se(x, digits):
    return "" if x is None else f" ± {x:.{digits}f}"
mean_of = lambda d: sum(r["mean"] for r in d) / len(d)
share_of = lambda d: sum(r["passes"] for r in d) / len(d)
lines = [f"Every draw on {episodes} tracks from {seed} (mean rule; passes: mean >= 880, std <= 60). "
         "± is the jackknife standard error over the runs (none when a run is in every draw).", "",
         "| size | draws | pass | share passing | mean of means | lowest | highest | mean IQM |",
         "|---|---|---|---|---|---|---|---|"]
for k in sizes:
    d = [r for r in rows if r["size"] == int(k)]
    means = [r["mean"] for r in d]
    m, m_se = jackknife(d, members, mean_of)
    p, p_se = jackknife(d, members, share_of)
    lines.append(f"| {k} | {len(d)} | {sum(r['passes'] for r in d)} | {p:.2f}{se(p_se, 2)} | {m:.1f}{se(m_se, 1)} | "
                 f"{min(means):.1f} | {max(means):.1f} | {sum(r['iqm'] for r in d) / len(d):.1f} |")
write_atomic(f"{out}/draws.md", "\n".join(lines) + "\n")
print("\n".join(lines))
PY
