# snakemake --profile workflow/profiles/slurm : every simulation job through sbatch
# (Snakemake 7 generic cluster support). The aggregation rules are localrules and run
# on the submitting host. A group job holds one packing with all its runs and their
# analysis (rule group "simulate"): one sbatch job per (phi, seed). Do not add
# `group-components: simulate=K`: Snakemake 7.21 sums the threads and memory of
# the K components that could run in parallel (K * runs per packing CPUs), and a job
# asking for more CPUs than a node has pends forever (Reason=PartitionConfig).
# The Snakemake 8 equivalent is in docs/workflow.md (--executor slurm).
cluster: >-
  mkdir -p .snakemake/slurm-logs &&
  sbatch --parsable
  --job-name=jammap
  --cpus-per-task={threads}
  --mem={resources.mem_mb}
  --time={resources.runtime}
  --output=.snakemake/slurm-logs/%j.log
cluster-status: status.py
cluster-cancel: scancel
jobs: 50
default-resources:
  - mem_mb=500
  - runtime=10
max-status-checks-per-second: 2
latency-wait: 30
rerun-incomplete: true
show-failed-logs: true
local-cores: 1
