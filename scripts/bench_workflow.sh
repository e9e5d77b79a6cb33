#!/usr/bin/env bash
# Scale benchmark of the batch workflow (not a test): a synthetic cohort of S sessions
# (`pbdvr synth cohort`, 4 sessions per subject) reprocessed from scratch by workflow/Snakefile
# with C concurrent jobs, locally (`snakemake -j C`) and through the local Slurm
# (scripts/slurm-local.sh, `--profile workflow/profiles/slurm -j C`). Reports wall time,
# sessions per minute and the peak resident memory of each rule's jobs (the largest over its
# jobs, measured around the pbdvr process by workflow/scripts/measure.py), so that one can see
# that memory per job does not grow with the study size. The parameter sweep is off.
#   SIZES="20 200 1000" CORES="1 2" MODES="local slurm" scripts/bench_workflow.sh [OUT.md]
# Markdown goes to stdout (and OUT.md); the machine and its load are printed with it.
set -Eeuo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
PBDVR=${PBDVR:-$ROOT/build/bin/pbdvr}
SIZES=${SIZES:-20 200 1000}
CORES=${CORES:-1 2}
MODES=${MODES:-local slurm}
OUT=${1:-}
WORK=$(mktemp -d /tmp/pbdvr-workflow-bench.XXXXXX)
export PBDVR_SLURM_DIR=$WORK/slurm
export HOME=$WORK/home XDG_CACHE_HOME=$WORK/cache XDG_CONFIG_HOME=$WORK/config
mkdir -p "$HOME" "$XDG_CACHE_HOME" "$XDG_CONFIG_HOME"
exec < /dev/null
slurm_up=0
cleanup() {
  [ "$slurm_up" = 0 ] || scripts/slurm-local.sh stop > /dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap cleanup EXIT
# A signal ends the script through its EXIT trap too (bash skips EXIT traps on signals).
trap 'exit 143' TERM
trap 'exit 130' INT
[ -x "$PBDVR" ] || { echo "bench_workflow: $PBDVR not built" >&2; exit 1; }

case " $MODES " in *" slurm "*)
  scripts/slurm-local.sh start
  slurm_up=1
  ;;
esac

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
rows=()
for size in $SIZES; do
  subjects=$(((size + 3) / 4))
  cohort=$WORK/cohort-$size
  "$PBDVR" synth cohort --subjects "$subjects" --sessions-per-subject 4 --seed 1 -o "$cohort" \
    > /dev/null
  sessions=$(($(wc -l < "$cohort/manifest.csv") - 1))
  for mode in $MODES; do
    for cores in $CORES; do
      dir=$WORK/study-$size-$mode-$cores
      "$PBDVR" workflow init "$dir" --sessions "$cohort" > /dev/null
      sed -i -e '/^sweep:/,/^figures:/{/^sweep:/s/.*/sweep: {}/;/^  /d}' "$dir/config.yaml"
      log=$dir/memory.tsv
      if [ "$mode" = local ]; then
        run=(snakemake -j "$cores")
      else
        run=("$ROOT/scripts/slurm-local.sh" exec snakemake --profile "$ROOT/workflow/profiles/slurm"
          -j "$cores")
      fi
      l0=$(cut -d' ' -f1 /proc/loadavg)
      t0=$(date +%s.%N)
      (cd "$dir" && "${run[@]}" --config measure="$log") > "$dir/snake.log" 2>&1 || {
        tail -n 30 "$dir/snake.log" >&2
        echo "bench_workflow: $size sessions, $mode, $cores cores failed" >&2
        exit 1
      }
      t1=$(date +%s.%N)
      l1=$(cut -d' ' -f1 /proc/loadavg)
      jobs=$(wc -l < "$log")
      peaks=$(sort -t$'\t' -k1,1 -k2,2n "$log" |
        awk -F'\t' '{peak[$1] = $2 > peak[$1] ? $2 : peak[$1]} END {
          n = asorti(peak, r); for (i = 1; i <= n; i++) printf "%s%s %.0f", (i > 1 ? ", " : ""), r[i], peak[r[i]] / 1024}')
      max=$(awk -F'\t' '$2 > m {m = $2} END {printf "%.0f", m / 1024}' "$log")
      rows+=("$(awk -v s="$sessions" -v m="$mode" -v c="$cores" -v j="$jobs" -v a="$t0" -v b="$t1" \
        -v mx="$max" -v p="$peaks" -v l="$l0 / $l1" 'BEGIN {w = b - a; printf "| %d | %s | %d | %d | %.0f | %.1f | %s | %s | %s |", s, m, c, j, w, s / (w / 60), l, mx, p}')")
      echo "${rows[-1]}" >&2
      rm -rf "$dir/results" "$dir/.snakemake"
    done
  done
  rm -rf "$cohort"
done

{
  echo "Workflow benchmark, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GB", $2 / 1048576}' /proc/meminfo), load before: $load_before"
  echo
  echo "| sessions | mode | jobs at once | jobs | wall s | sessions/min | load 1-min before / after | peak MB (any job) | peak MB per rule |"
  echo "| ---: | --- | ---: | ---: | ---: | ---: | --- | ---: | --- |"
  printf '%s\n' "${rows[@]}"
  echo
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee ${OUT:+"$OUT"}
