#!/usr/bin/env bash
# End-to-end test of the batch workflow (workflow/Snakefile) on a 20-session synthetic cohort:
#   1. locally with -j 2: every output present;
#   2. a second dry run plans nothing;
#   3. after touching one session, the dry run plans exactly that session's jobs, its groups'
#      jobs, the sweep and the study tables; running them brings the study up to date again;
#   4. through a real single-node Slurm (scripts/slurm-local.sh, in its own loopback-only
#      network namespace): sacct shows every job COMPLETED and every output is byte-identical
#      to the local run's.
# Needs build/bin/pbdvr (or PBDVR=...), snakemake, and for step 4 root and the Slurm packages
# (scripts/install-deps.sh); SKIP_SLURM=1 skips step 4. Leaves no daemon and no file behind.
set -Eeuo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
PBDVR=${PBDVR:-$ROOT/build/bin/pbdvr}
WORK=$(mktemp -d /tmp/pbdvr-workflow-test.XXXXXX)
export PBDVR_SLURM_DIR=$WORK/slurm
# Snakemake 7 writes caches and locks under HOME / XDG folders: give it writable ones.
export HOME=$WORK/home XDG_CACHE_HOME=$WORK/cache XDG_CONFIG_HOME=$WORK/config
mkdir -p "$HOME" "$XDG_CACHE_HOME" "$XDG_CONFIG_HOME"
exec < /dev/null
cleanup() {
  local status=$?
  [ "${SKIP_SLURM:-0}" = 1 ] || scripts/slurm-local.sh stop > /dev/null 2>&1 || true
  rm -rf "$WORK"
  exit $status
}
trap cleanup EXIT
# A signal ends the script through its EXIT trap too (bash skips EXIT traps on signals).
trap 'exit 143' TERM
trap 'exit 130' INT
start=$(date +%s)
step() { echo "== workflow test [$(($(date +%s) - start))s] $*"; }
fail() {
  echo "workflow test FAILED: $*" >&2
  exit 1
}

[ -x "$PBDVR" ] || fail "$PBDVR not built"
command -v snakemake > /dev/null || fail "snakemake not installed (scripts/install-deps.sh)"

step "cohort: 5 subjects x 4 sessions"
"$PBDVR" synth cohort --subjects 5 --sessions-per-subject 4 --seed 1 -o "$WORK/cohort" > /dev/null
[ "$(tail -n +2 "$WORK/cohort/manifest.csv" | wc -l)" = 20 ] || fail "manifest has not 20 rows"

# A small sweep keeps the test short: 2 combinations.
study() {  # DIR
  "$PBDVR" workflow init "$1" --sessions "$WORK/cohort" > /dev/null
  sed -i -e 's/^  hmm.states: .*/  hmm.states: [4, 5]/' -e '/^  cluster.threshold:/d' "$1/config.yaml"
}
snake() {  # DIR ARGS...: snakemake in DIR, quiet unless it fails
  local dir=$1
  shift
  (cd "$dir" && snakemake "$@") > "$WORK/snake.log" 2>&1 || {
    tail -n 40 "$WORK/snake.log"
    fail "snakemake $* in $dir"
  }
}
planned() {  # DIR: the outputs a dry run would make, sorted
  (cd "$1" && snakemake -n -j 2 2>&1) | sed -n 's/^ *output: //p' | tr ',' '\n' |
    sed 's/^ *//' | grep -v '^$' | sort
}

step "local run (-j 2)"
study "$WORK/local"
snake "$WORK/local" -j 2
R=$WORK/local/results
while IFS=, read -r path subject condition session kind; do
  [ "$path" = path ] && continue
  sid=$(basename "$path" .db)
  [ -s "$R/sessions/$sid/info.json" ] || fail "missing info.json of $sid"
  case $kind in
    routes) out=demos.csv ;;
    grasps) out=postures.csv ;;
    fixtures) out=trials.csv ;;
  esac
  [ -s "$R/sessions/$sid/$out" ] || fail "missing $out of $sid"
done < "$WORK/local/manifest.csv"
for s in 01 02 03 04 05; do
  for f in learn/summary.json grasp_eval/rates.csv fixtures/summary.csv; do
    [ -s "$R/groups/subject/s$s/$f" ] || fail "missing groups/subject/s$s/$f"
  done
done
for c in experienced novice; do
  [ -s "$R/groups/condition/$c/learn/summary.json" ] || fail "missing condition $c learn"
done
for t in subjects conditions; do
  for e in csv md tex; do [ -s "$R/tables/$t.$e" ] || fail "missing tables/$t.$e"; done
done
[ "$(tail -n +2 "$R/tables/subjects.csv" | wc -l)" = 5 ] || fail "subjects.csv has not 5 rows"
[ -s "$R/figures/study.png" ] || fail "missing figures/study.png"
[ "$(tail -n +2 "$R/sweep/comparison/comparison.csv" | wc -l)" = 2 ] || fail "sweep table rows"

step "second run plans nothing"
[ -z "$(planned "$WORK/local")" ] || fail "dry run after a full run plans: $(planned "$WORK/local")"
(cd "$WORK/local" && snakemake -n -j 2 2>&1) | grep -q "Nothing to be done" || fail "not a no-op"

step "touch one session: only its jobs, its groups, the sweep and the study tables"
touch "$WORK/cohort/sessions/s01_1_routes.db"
sid=s01_1_routes
{
  echo "$R/sessions/$sid/info.json" "$R/sessions/$sid/demos.csv"
  echo "$R/groups/subject/s01/learn" "$R/groups/condition/experienced/learn"
  echo "$R/sweep/hmm.states=4/learn" "$R/sweep/hmm.states=5/learn" "$R/sweep/comparison"
  echo "$R/tables" "$R/figures/study.png"
} | tr ' ' '\n' | sed "s|^$WORK/local/||" | grep -v '^$' | sort > "$WORK/expected"
planned "$WORK/local" > "$WORK/planned"
diff "$WORK/expected" "$WORK/planned" || fail "the dry run after touching $sid plans other jobs"
snake "$WORK/local" -j 2
[ -z "$(planned "$WORK/local")" ] || fail "not up to date after the rerun"

if [ "${SKIP_SLURM:-0}" = 1 ]; then
  step "Slurm part skipped (SKIP_SLURM=1)"
  exit 0
fi

step "local Slurm: start"
scripts/slurm-local.sh start
study "$WORK/slurm-study"
step "the same workflow through Slurm (profile workflow/profiles/slurm)"
# Snakemake 7.21 looks at its cluster jobs' states every 10 s, or every 1 s when CI=true (its
# executors' sleep()): its wait, not the jobs, was most of this step (66 s for 10 jobs of 1-3 s
# in a chain of five levels). The outputs and the job list checked below do not depend on it.
(cd "$WORK/slurm-study" &&
  CI=true "$ROOT/scripts/slurm-local.sh" exec snakemake --profile "$ROOT/workflow/profiles/slurm" -j 4) \
  > "$WORK/snake.log" 2>&1 || {
  tail -n 40 "$WORK/snake.log"
  fail "snakemake through Slurm"
}
scripts/slurm-local.sh exec sacct -n -X -P -o JobID,JobName,State > "$WORK/sacct.txt"
jobs=$(grep -c 'pbdvr\.' "$WORK/sacct.txt" || true)
done_jobs=$(grep -c '|COMPLETED$' "$WORK/sacct.txt" || true)
echo "sacct: $jobs pbdvr jobs, $done_jobs COMPLETED"
# The profile packs the 20 sessions' and the groups' jobs: about a dozen Slurm jobs.
[ "$jobs" -ge 8 ] || fail "sacct lists only $jobs jobs"
[ "$jobs" = "$done_jobs" ] || fail "not every Slurm job completed: $(grep -v COMPLETED "$WORK/sacct.txt")"
# The touched session makes the local run's second pass part of its history, not of its
# outputs: the outputs themselves must be the same bytes.
diff -r "$WORK/local/results" "$WORK/slurm-study/results" > "$WORK/diff.txt" ||
  fail "Slurm outputs differ from the local ones: $(head -n 20 "$WORK/diff.txt")"
step "Slurm outputs byte-identical to the local run ($jobs jobs)"
scripts/slurm-local.sh stop
step "workflow test passed"
