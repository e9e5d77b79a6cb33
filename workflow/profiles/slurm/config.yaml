# Snakemake 7.21 profile: every job of the workflow becomes one Slurm job.
#   snakemake --profile /path/to/pbdvr/workflow/profiles/slurm      (inside a study folder)
# Uses the generic cluster submission (sbatch), not 7.21's `--slurm` executor: that one polls
# job states with `sacct` only, which needs slurmdbd on every cluster; squeue/scontrol (and
# sacct when present) in status.py work everywhere. Per-rule threads, memory and time come
# from the study's config.yaml (`resources:`), as rule threads, mem_mb and runtime (minutes).
cluster: >-
  sbatch --parsable --job-name=pbdvr.{rule} --cpus-per-task={threads}
  --mem={resources.mem_mb}M --time={resources.runtime}
  --output=logs/slurm/{rule}.%j.log
# Short jobs are packed: one Slurm job runs the per-session jobs of 10 sessions, or the jobs of
# 8 groups (the rules' `group:` in the Snakefile); the study-wide jobs run alone.
group-components: ["session=10", "group=8"]
# The most cores (and, below, memory) one packed job asks for: Snakemake fits the packed jobs
# into it, running them side by side or one after another. Raise it on larger nodes.
cores: 2
resources: ["mem_mb=4000"]
cluster-status: status.py
cluster-cancel: scancel
jobs: 16
latency-wait: 30
max-jobs-per-second: 20
max-status-checks-per-second: 10
rerun-incomplete: true
printshellcmds: true
