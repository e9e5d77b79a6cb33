# Study configuration of the pbdvr workflow (workflow/README.md lists every key). This is the
# template: `pbdvr workflow init DIR --sessions ...` writes one like it into DIR with `pbdvr`
# set to the binary that ran it and a comment on the sessions it found. To use this one:
#   snakemake -s workflow/Snakefile -d STUDY --configfile workflow/config.yaml -j 2
# with STUDY/manifest.csv (path,subject,condition,session,kind).
pbdvr: "pbdvr"
manifest: manifest.csv
results: results
# Groups for learn / grasp / fixtures: any manifest columns, plus `study` (everything).
group_by: [subject, condition]
# Extra options per stage (a --config TOML of the stage, or flags), "" for none.
learn_flags: "--cluster.threshold 0.05 --hmm.states 5"
grasp_flags: ""
fixtures_flags: ""
# Parameter sweep of `learn` on the study group: one folder per combination and a
# comparison table. Keys are learn options; {} switches the sweep off.
sweep:
  hmm.states: [5, 10]
  cluster.threshold: [0.03, 0.05]
sweep_flags: ""
figures: true
# Per-rule threads, memory (MB) and time (min) for cluster runs (profiles/slurm).
resources:
  default: {threads: 1, mem_mb: 400, runtime: 10}
  learn: {threads: 2, mem_mb: 800, runtime: 30}
