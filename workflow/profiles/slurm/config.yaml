# snakemake --profile workflow/profiles/slurm : every simulation job through sbatch
# (Snakemake 7 generic cluster support). The aggregation rules are localrules and run
# on the submitting host. A group job holds one packing with all its runs and their
# analysis (rule group "simulate"): one sbatch job per (phi, seed), or per (phi, chunk of
# seeds) when runs are batched.
#
# What a node can give: Snakemake 7.21 asks for the summed threads (and memory) of the
# group's jobs that could run side by side, and SLURM keeps a job that asks for more CPUs
# than its largest node has PENDING forever (Reason=PartitionConfig). `cores` bounds that
# sum: Snakemake packs each group into layers no wider than `cores` CPUs, so a group job
# never asks for more. 2 fits every node (the one-node test cluster has 2 CPUs); on a
# cluster with bigger nodes, `--cores N` (N <= the CPUs of its largest node) lets a group
# use N. submit.py refuses, with one line, a job no node can run; status.py cancels, with
# one line, a job that pends for a reason waiting cannot cure (docs/workflow.md, Profiles).
# The Snakemake 8 equivalent is in docs/workflow.md (--executor slurm).
cores: 2
cluster: >-
  submit.py
  --cpus {threads}
  --mem {resources.mem_mb}
  --time {resources.runtime}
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
